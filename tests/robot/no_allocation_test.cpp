// The *_into functions must not touch the heap (they run in the control loop).
//
// Two counters: the shared AllocationCounter (a counting operator new) and a malloc
// replacement in this executable, because Eigen's dynamic matrices call std::malloc
// directly (Eigen/src/Core/util/Memory.h, aligned_malloc) and never reach operator new.

#include "robot_test_util.hpp"
#include "support/counting_allocator.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace {
thread_local bool g_count_malloc = false;
thread_local std::size_t g_mallocs = 0;
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// AddressSanitizer owns malloc (a replacement would crash it); it calls these hooks on
// every allocation instead.
// (Declared here: GCC ships the runtime but not <sanitizer/allocator_interface.h>.)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*)(const volatile void*, std::size_t),
                                                         void (*)(const volatile void*));
namespace {
void count_hook(const volatile void*, std::size_t) {
  if (g_count_malloc) ++g_mallocs;
}
void free_hook(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(count_hook, free_hook);
}  // namespace
#else
// glibc's own allocator entry points, which the replacements forward to.
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t n, std::size_t size);
extern "C" void* __libc_realloc(void* p, std::size_t size);
extern "C" void* malloc(std::size_t size) {
  if (g_count_malloc) ++g_mallocs;
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  if (g_count_malloc) ++g_mallocs;
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  if (g_count_malloc) ++g_mallocs;
  return __libc_realloc(p, size);
}
#endif

namespace quatasc::robot {
namespace {

// 10 000 calls of each function; a tenth under AddressSanitizer, where the sanitized debug
// build takes about 70 s for 10 000 and the allocation paths are the same.
#if defined(__SANITIZE_ADDRESS__)
constexpr int kIterations = 1000;
#else
constexpr int kIterations = 10000;
#endif

struct MallocCounter {
  MallocCounter() : start(g_mallocs) { g_count_malloc = true; }
  ~MallocCounter() { g_count_malloc = false; }
  std::size_t count() const { return g_mallocs - start; }
  std::size_t start;
};

TEST(NoAllocation, MallocCounterSeesEigenAllocations) {
  // The counter itself must be able to fail: a dynamic Eigen vector is one malloc.
  MallocCounter counter;
  Eigen::VectorXd v(100);
  v.setZero();
  EXPECT_GE(counter.count(), 1u);
  EXPECT_EQ(v.sum(), 0.0);
}

void expect_no_allocation(const RobotModel& model) {
  quatasc::test::Random random(21);
  RobotData data(model);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 16; ++i) qs.push_back(random.uniform_vector(model.dof(), -2, 2));
  const Eigen::Vector3d p(0.1, 0.2, 0.3);
  double checksum = 0.0;
  std::size_t news = 0, mallocs = 0;
  {
    quatasc::test::AllocationCounter new_counter;
    MallocCounter malloc_counter;
    for (int i = 0; i < kIterations; ++i) {
      const Eigen::VectorXd& q = qs[static_cast<std::size_t>(i % 16)];
      forward_kinematics_into(model, data, q);
      jacobian_into(model, data, q);
      checksum += data.J(0, 0);
      jacobian_at_point_into(model, data, q, p);
      checksum += data.J(1, 1);
      inertia_matrix_into(model, data, q);
      checksum += data.M(0, 0) + data.X_base_tip.translation().x();
    }
    news = new_counter.count();
    mallocs = malloc_counter.count();
  }
  EXPECT_EQ(news, 0u);
  EXPECT_EQ(mallocs, 0u);
  EXPECT_TRUE(std::isfinite(checksum));
}

TEST(NoAllocation, Irb140IntoFunctions) { expect_no_allocation(test::load_irb140()); }
TEST(NoAllocation, SevenDofIntoFunctions) { expect_no_allocation(test::load_seven_dof()); }

}  // namespace
}  // namespace quatasc::robot
