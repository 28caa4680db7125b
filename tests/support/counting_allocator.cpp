// The counting allocation functions behind AllocationCounter (see the header for the two
// mechanisms). Everything here must itself be allocation-free: the counters are plain
// thread-locals of the executable's static TLS block (initial-exec), which exists before
// main and whose access never calls malloc (a lazily allocated TLS block would recurse).

#include "support/counting_allocator.hpp"

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define QUATASC_COUNT_WITH_ASAN_HOOKS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define QUATASC_COUNT_WITH_ASAN_HOOKS 1
#endif
#endif

namespace {
thread_local std::size_t g_count __attribute__((tls_model("initial-exec"))) = 0;
thread_local int g_depth __attribute__((tls_model("initial-exec"))) = 0;
}  // namespace

#if defined(QUATASC_COUNT_WITH_ASAN_HOOKS)

// GCC ships the ASan runtime but not <sanitizer/allocator_interface.h>: declared here.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void on_allocation(const volatile void*, std::size_t) {
  if (g_depth > 0) ++g_count;
}
void on_free(const volatile void*) {}

void install_hooks_once() {
  // ASan keeps at most a few hook pairs; without ours every count would read 0, which is
  // exactly the silent pass a guard must not allow.
  static const int installed = __sanitizer_install_malloc_and_free_hooks(on_allocation, on_free);
  if (installed == 0) std::abort();
}
}  // namespace

#else  // malloc interposition

// glibc's own allocator entry points, which the replacements forward to (same heap, so
// glibc's free, malloc_usable_size and realloc of these blocks stay valid).
extern "C" {
void* __libc_malloc(std::size_t size) noexcept;
void* __libc_calloc(std::size_t n, std::size_t size) noexcept;
void* __libc_realloc(void* p, std::size_t size) noexcept;
void* __libc_memalign(std::size_t alignment, std::size_t size) noexcept;
void* __libc_valloc(std::size_t size) noexcept;
void* __libc_pvalloc(std::size_t size) noexcept;
}

namespace {
// Set while operator new runs, so that its malloc is not counted a second time.
thread_local bool g_in_operator_new __attribute__((tls_model("initial-exec"))) = false;

inline void note_c_allocation() {
  if (g_depth > 0 && !g_in_operator_new) ++g_count;
}
}  // namespace

// Weak: a test executable that defines its own malloc (and counts with it) keeps linking.
#define QUATASC_C_REPLACEMENT extern "C" __attribute__((weak))

QUATASC_C_REPLACEMENT void* malloc(std::size_t size) noexcept {
  note_c_allocation();
  return __libc_malloc(size);
}
QUATASC_C_REPLACEMENT void* calloc(std::size_t n, std::size_t size) noexcept {
  note_c_allocation();
  return __libc_calloc(n, size);
}
QUATASC_C_REPLACEMENT void* realloc(void* p, std::size_t size) noexcept {
  note_c_allocation();
  return __libc_realloc(p, size);
}
// glibc's own reallocarray calls its internal realloc, past the replacement above.
QUATASC_C_REPLACEMENT void* reallocarray(void* p, std::size_t n, std::size_t size) noexcept {
  note_c_allocation();
  std::size_t bytes = 0;
  if (__builtin_mul_overflow(n, size, &bytes)) {
    errno = ENOMEM;
    return nullptr;
  }
  return __libc_realloc(p, bytes);
}
QUATASC_C_REPLACEMENT int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  note_c_allocation();
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0 || alignment == 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
QUATASC_C_REPLACEMENT void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  note_c_allocation();
  return __libc_memalign(alignment, size);
}
QUATASC_C_REPLACEMENT void* memalign(std::size_t alignment, std::size_t size) noexcept {
  note_c_allocation();
  return __libc_memalign(alignment, size);
}
QUATASC_C_REPLACEMENT void* valloc(std::size_t size) noexcept {
  note_c_allocation();
  return __libc_valloc(size);
}
QUATASC_C_REPLACEMENT void* pvalloc(std::size_t size) noexcept {
  note_c_allocation();
  return __libc_pvalloc(size);
}

namespace {

void* counted_new(std::size_t size, std::size_t alignment) {
  if (g_depth > 0) ++g_count;
  if (size == 0) size = 1;
  if (alignment < sizeof(void*)) alignment = sizeof(void*);
  for (;;) {
    // Through the public malloc: a test's own malloc replacement (if any) sees it too.
    g_in_operator_new = true;
    void* p = nullptr;
    if (alignment <= alignof(std::max_align_t)) {
      p = std::malloc(size);
    } else if (posix_memalign(&p, alignment, size) != 0) {
      p = nullptr;
    }
    g_in_operator_new = false;
    if (p != nullptr) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

void* counted_new_nothrow(std::size_t size, std::size_t alignment) noexcept {
  try {
    return counted_new(size, alignment);
  } catch (...) {
    return nullptr;
  }
}

constexpr std::size_t kDefault = alignof(std::max_align_t);

}  // namespace

void* operator new(std::size_t size) { return counted_new(size, kDefault); }
void* operator new[](std::size_t size) { return counted_new(size, kDefault); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_new_nothrow(size, kDefault); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_new_nothrow(size, kDefault); }
void* operator new(std::size_t size, std::align_val_t a) { return counted_new(size, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return counted_new(size, static_cast<std::size_t>(a)); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_new_nothrow(size, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_new_nothrow(size, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

#endif

namespace quatasc::test {

AllocationCounter::AllocationCounter() : start_(g_count) {
#if defined(QUATASC_COUNT_WITH_ASAN_HOOKS)
  install_hooks_once();
#endif
  ++g_depth;
}

AllocationCounter::~AllocationCounter() { --g_depth; }

std::size_t AllocationCounter::count() const { return g_count - start_; }

const char* AllocationCounter::mechanism() {
#if defined(QUATASC_COUNT_WITH_ASAN_HOOKS)
  return "AddressSanitizer hooks";
#else
  return "malloc interposition";
#endif
}

}  // namespace quatasc::test
