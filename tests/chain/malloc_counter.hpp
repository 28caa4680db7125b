#pragma once
/// \file
/// Counts calls to malloc/calloc/realloc/memalign (glibc interposition) on this thread.
///
/// Why next to support/counting_allocator.hpp: Eigen's dynamic matrices allocate through
/// std::malloc, not operator new, so a counting operator new alone does not see them.
/// Linking malloc_counter.cpp into a test replaces the C allocation functions of that
/// executable (they forward to glibc's __libc_* functions). operator new of the support
/// library ends in malloc too, so this counter sees both kinds.

#include <cstddef>

namespace quatasc::test {

class MallocCounter {
 public:
  MallocCounter();
  ~MallocCounter();
  MallocCounter(const MallocCounter&) = delete;
  MallocCounter& operator=(const MallocCounter&) = delete;
  /// Allocation calls since construction.
  std::size_t count() const;

 private:
  std::size_t start_;
};

}  // namespace quatasc::test
