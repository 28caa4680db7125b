#include "support/counting_allocator.hpp"

#include <cstdlib>
#include <new>

namespace {
// Thread-local so that allocations of other threads (GoogleTest's, none expected) do not
// count; depth > 0 enables counting.
thread_local std::size_t g_allocations = 0;
thread_local int g_depth = 0;

void* counted_alloc(std::size_t size) {
  if (g_depth > 0) ++g_allocations;
  if (size == 0) size = 1;
  if (void* p = std::malloc(size)) return p;
  throw std::bad_alloc();
}
void* counted_aligned_alloc(std::size_t size, std::size_t alignment) {
  if (g_depth > 0) ++g_allocations;
  if (size == 0) size = 1;
  void* p = nullptr;
  if (posix_memalign(&p, alignment < sizeof(void*) ? sizeof(void*) : alignment, size) == 0) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return counted_alloc(size); }
void* operator new[](std::size_t size) { return counted_alloc(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try { return counted_alloc(size); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try { return counted_alloc(size); } catch (...) { return nullptr; }
}
void* operator new(std::size_t size, std::align_val_t a) { return counted_aligned_alloc(size, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return counted_aligned_alloc(size, static_cast<std::size_t>(a)); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace quatasc::test {
AllocationCounter::AllocationCounter() : start_(g_allocations) { ++g_depth; }
AllocationCounter::~AllocationCounter() { --g_depth; }
std::size_t AllocationCounter::count() const { return g_allocations - start_; }
}  // namespace quatasc::test
