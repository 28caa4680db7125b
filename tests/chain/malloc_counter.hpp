#pragma once
/// \file
/// Transitional alias: the malloc-level counter that lived here is now the shared
/// support/counting_allocator.hpp (AllocationCounter counts malloc and operator new, and
/// works under QUATASC_SANITIZE). Kept only while tests/task still includes this header and
/// lists ../chain/malloc_counter.cpp; delete both files once it uses the support counter.

#include "support/counting_allocator.hpp"

namespace quatasc::test {
using MallocCounter = AllocationCounter;
}  // namespace quatasc::test
