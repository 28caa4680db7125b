#pragma once
/// \file
/// A counting global operator new for the "no allocation in the loop" tests. Linking a
/// test that calls any function here replaces the global allocation functions of that
/// test executable; counting is on only inside an AllocationCounter's lifetime.

#include <cstddef>

namespace quatasc::test {

/// Counts heap allocations made by the current thread while alive.
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  /// Allocations since construction.
  std::size_t count() const;

 private:
  std::size_t start_;
};

}  // namespace quatasc::test
