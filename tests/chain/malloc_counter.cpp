// Transitional: see malloc_counter.hpp. Nothing is defined here any more (the counting
// allocation functions are in tests/support/counting_allocator.cpp).
#include "chain/malloc_counter.hpp"
