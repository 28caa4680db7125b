// Counting hook for Bullet's allocator (see diagnostics.hpp).

#include <quatasc/sim/diagnostics.hpp>

#include "estop_scene_impl.hpp"

#include <LinearMath/btAlignedAllocator.h>

#include <atomic>
#include <cstdlib>

namespace quatasc::sim {
namespace {

std::atomic<std::uint64_t> g_count{0};

void* counting_alloc(std::size_t size) {
  g_count.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size);
}
void counting_free(void* p) { std::free(p); }

}  // namespace

namespace detail {
// Bullet's defaults are malloc/free too, so blocks allocated before the hook are freed
// correctly after it.
void install_physics_allocation_hook() {
  static const bool installed = [] {
    btAlignedAllocSetCustom(counting_alloc, counting_free);
    return true;
  }();
  (void)installed;
}
}  // namespace detail

std::uint64_t physics_allocations() {
  detail::install_physics_allocation_hook();
  return g_count.load(std::memory_order_relaxed);
}

}  // namespace quatasc::sim
