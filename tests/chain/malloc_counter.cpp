#include "malloc_counter.hpp"

#include <cstddef>

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
// Zero-initialised thread-locals of the executable live in static TLS: reading them never
// allocates (which would recurse).
thread_local std::size_t g_calls = 0;
thread_local int g_depth = 0;
inline void note() {
  if (g_depth > 0) ++g_calls;
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  note();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  note();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  note();
  return __libc_realloc(p, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
}

namespace quatasc::test {
MallocCounter::MallocCounter() : start_(g_calls) { ++g_depth; }
MallocCounter::~MallocCounter() { --g_depth; }
std::size_t MallocCounter::count() const { return g_calls - start_; }
}  // namespace quatasc::test
