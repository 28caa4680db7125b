#pragma once
/// \file
/// Diagnostics of the physics engine, for tests and benchmarks.
///
/// Bullet allocates through its own allocator (malloc underneath), which a counting global
/// operator new does not see. physics_allocations() counts every allocation Bullet makes
/// in this process through that allocator (a relaxed atomic counter; the hook is installed
/// on the first call of any function here or of an EstopScene constructor, before the
/// scene's first Bullet allocation).

#include <cstdint>

namespace quatasc::sim {

/// Allocations Bullet has made through btAlignedAlloc / btAlloc since the hook was installed.
std::uint64_t physics_allocations();

}  // namespace quatasc::sim
