#pragma once
/// \file
/// Counts calls of malloc/calloc/realloc made by the current thread while a MallocCounter
/// is alive. Needed besides support/counting_allocator.hpp because Eigen's dynamic
/// matrices allocate through std::malloc (Eigen/src/Core/util/Memory.h), never through
/// operator new. Linking malloc_counter.cpp replaces those functions in the test
/// executable (they forward to glibc's __libc_* entry points).

#include <cstddef>

namespace quatasc::test {

class MallocCounter {
 public:
  MallocCounter();
  ~MallocCounter();
  MallocCounter(const MallocCounter&) = delete;
  MallocCounter& operator=(const MallocCounter&) = delete;
  /// malloc + calloc + realloc calls since construction.
  std::size_t count() const;

 private:
  std::size_t start_;
};

}  // namespace quatasc::test
