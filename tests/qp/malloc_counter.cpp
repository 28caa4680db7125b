#include "malloc_counter.hpp"

#include <cstdlib>

namespace {
thread_local int g_depth = 0;
thread_local std::size_t g_calls = 0;
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);

void* malloc(std::size_t size) {
  if (g_depth > 0) ++g_calls;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  if (g_depth > 0) ++g_calls;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  if (g_depth > 0) ++g_calls;
  return __libc_realloc(p, size);
}
}

namespace quatasc::test {
MallocCounter::MallocCounter() : start_(g_calls) { ++g_depth; }
MallocCounter::~MallocCounter() { --g_depth; }
std::size_t MallocCounter::count() const { return g_calls - start_; }
}  // namespace quatasc::test
