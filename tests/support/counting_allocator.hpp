#pragma once
/// \file
/// The one allocation counter of the test suite, for the "no allocation in the loop" tests.
///
/// It counts at the C level, because Eigen's dynamic matrices allocate through std::malloc
/// (Eigen/src/Core/util/Memory.h, aligned_malloc), never through operator new:
///
/// - Normal builds: linking a test with quatasc_test_support replaces malloc, calloc,
///   realloc, reallocarray, posix_memalign, aligned_alloc, memalign, valloc, pvalloc (they
///   forward to glibc's `__libc_*` entry points, so glibc's free stays valid) and every
///   global operator new / new[] (plain, nothrow, aligned). An operator new counts once,
///   not once more for the malloc underneath. The C replacements are weak symbols: a test
///   that defines its own malloc still links, and then its malloc wins (AllocationCounter
///   keeps counting operator new, but no longer sees direct malloc calls).
/// - Under AddressSanitizer (QUATASC_SANITIZE): ASan owns malloc and operator new (a
///   replacement crashes it), so nothing is replaced and the count comes from ASan's
///   allocation hook (__sanitizer_install_malloc_and_free_hooks), which sees every
///   allocation of either kind.
///
/// Counting is per thread and on only while an AllocationCounter of that thread is alive.

#include <cstddef>

namespace quatasc::test {

/// Counts the heap allocations (malloc family and operator new) the current thread makes
/// while it is alive. Constructing and reading one does not allocate.
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  /// Allocations since construction.
  std::size_t count() const;
  /// How this build counts: "malloc interposition" or "AddressSanitizer hooks".
  static const char* mechanism();

 private:
  std::size_t start_;
};

}  // namespace quatasc::test
