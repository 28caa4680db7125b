// The allocation counter (support/counting_allocator.hpp) against each way a heap
// allocation happens in this project: Eigen's dynamic matrices (std::malloc), the C
// allocation family, operator new (plain, array, aligned), allocations made inside shared
// libraries (libc, libstdc++, yaml-cpp) and inside a quatasc static library; and that
// it counts nothing else (fixed-size Eigen, other threads, the counter itself).

#include "support/counting_allocator.hpp"

#include <quatasc/qp/problem.hpp>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <malloc.h>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

namespace quatasc::test {
namespace {

// Keeps the optimiser from eliding a malloc/free pair whose memory is never read.
void escape(const void* p) { asm volatile("" : : "r"(p) : "memory"); }

TEST(AllocationCounter, ReportsItsMechanism) {
#if defined(__SANITIZE_ADDRESS__)
  EXPECT_STREQ(AllocationCounter::mechanism(), "AddressSanitizer hooks");
#else
  EXPECT_STREQ(AllocationCounter::mechanism(), "malloc interposition");
#endif
}

TEST(AllocationCounter, SeesAnEigenDynamicMatrix) {
  // Eigen allocates with std::malloc (aligned_malloc), never operator new: the case a
  // counting operator new alone misses.
  std::size_t n = 0;
  double trace = 0.0;
  {
    AllocationCounter counter;
    Eigen::MatrixXd M = Eigen::MatrixXd::Identity(7, 7);
    escape(M.data());
    trace = M.trace();
    n = counter.count();
  }
  EXPECT_EQ(n, 1u);
  EXPECT_EQ(trace, 7.0);
}

TEST(AllocationCounter, SeesEigenTemporariesOfAnExpression) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Constant(6, 6, 0.5);
  const Eigen::VectorXd x = Eigen::VectorXd::Ones(6);
  std::size_t n = 0;
  Eigen::VectorXd y(6);
  {
    AllocationCounter counter;
    const Eigen::MatrixXd AtA = A.transpose() * A;  // the result is a new dynamic matrix
    y.noalias() = AtA * x;
    n = counter.count();
  }
  EXPECT_GE(n, 1u);
  EXPECT_DOUBLE_EQ(y[0], 6 * 6 * 0.25);
}

TEST(AllocationCounter, SeesAnEigenAllocationInsideAQuatascLibrary) {
  std::size_t n = 0;
  {
    AllocationCounter counter;
    qp::Problem problem(qp::Dimensions{6, 2, 3});  // Problem::resize in quatasc_qp
    escape(problem.H.data());
    n = counter.count();
    EXPECT_EQ(problem.H.rows(), 6);
  }
  EXPECT_GE(n, 5u);  // H, g, A_eq, b_eq, C, l_c, u_c, l, u: each its own block
}

TEST(AllocationCounter, CountsEachCFunctionOnce) {
  const auto once = [](const char* what, auto&& allocate) {
    std::size_t n = 0;
    void* p = nullptr;
    {
      AllocationCounter counter;
      p = allocate();
      escape(p);
      n = counter.count();
    }
    EXPECT_NE(p, nullptr) << what;
    EXPECT_EQ(n, 1u) << what;
    std::free(p);
  };
  once("malloc", [] { return std::malloc(100); });
  once("calloc", [] { return std::calloc(10, 10); });
  once("aligned_alloc", [] { return std::aligned_alloc(64, 128); });
  once("memalign", [] { return memalign(64, 100); });
  once("valloc", [] { return valloc(100); });
  once("posix_memalign", [] {
    void* p = nullptr;
    return posix_memalign(&p, 64, 100) == 0 ? p : nullptr;
  });
  void* block = std::malloc(16);
  escape(block);
  once("realloc", [&] { return std::realloc(block, 4096); });
}

TEST(AllocationCounter, CountsOperatorNewOnceNotAgainForItsMalloc) {
  std::size_t plain = 0, array = 0, aligned = 0, nothrow = 0;
  {
    AllocationCounter counter;
    auto p = std::make_unique<double>(1.0);
    escape(p.get());
    plain = counter.count();
  }
  {
    AllocationCounter counter;
    auto p = std::make_unique<double[]>(50);
    escape(p.get());
    array = counter.count();
  }
  {
    struct alignas(128) Wide {
      double v[4];
    };
    AllocationCounter counter;
    auto p = std::make_unique<Wide>();
    escape(p.get());
    aligned = counter.count();
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p.get()) % 128, 0u);
  }
  {
    AllocationCounter counter;
    int* p = new (std::nothrow) int(3);
    escape(p);
    nothrow = counter.count();
    delete p;
  }
  EXPECT_EQ(plain, 1u);
  EXPECT_EQ(array, 1u);
  EXPECT_EQ(aligned, 1u);
  EXPECT_EQ(nothrow, 1u);
}

TEST(AllocationCounter, SeesAllocationsMadeInsideSharedLibraries) {
  std::size_t in_libc = 0, in_libstdcxx = 0, in_yaml = 0;
  {
    AllocationCounter counter;
    char* copy = strdup("allocated by glibc's strdup through malloc");
    escape(copy);
    in_libc = counter.count();
    std::free(copy);
  }
  {
    std::ostringstream out;
    AllocationCounter counter;
    out << std::string(1000, 'x');  // the stream's buffer grows inside libstdc++.so
    in_libstdcxx = counter.count();
    EXPECT_EQ(out.str().size(), 1000u);
  }
  {
    AllocationCounter counter;
    const YAML::Node node = YAML::Load("a: [1, 2, 3]");
    in_yaml = counter.count();
    EXPECT_EQ(node["a"].size(), 3u);
  }
  EXPECT_EQ(in_libc, 1u);
  EXPECT_GE(in_libstdcxx, 1u);
  EXPECT_GE(in_yaml, 1u);
}

TEST(AllocationCounter, CountsNothingForFixedSizeEigenWork) {
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Ones();
  Eigen::VectorXd preallocated(6);
  std::size_t n = 1;
  {
    AllocationCounter counter;
    for (int k = 0; k < 100; ++k) {
      v = M * v + 0.01 * v;
      preallocated.noalias() = M * v;
    }
    Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(M);
    v = llt.solve(v);
    n = counter.count();
  }
  EXPECT_EQ(n, 0u);
  EXPECT_TRUE(v.allFinite());
  EXPECT_GT(preallocated.norm(), 1.0);
}

TEST(AllocationCounter, NestedCountersAndTheCounterItselfDoNotAllocate) {
  std::size_t outer_n = 1, inner_n = 1;
  {
    AllocationCounter outer;
    {
      AllocationCounter inner;
      inner_n = inner.count();
    }
    outer_n = outer.count();
  }
  EXPECT_EQ(inner_n, 0u);
  EXPECT_EQ(outer_n, 0u);
  // Outside any counter nothing is counted: a later counter starts from zero.
  void* p = std::malloc(32);
  escape(p);
  AllocationCounter later;
  EXPECT_EQ(later.count(), 0u);
  std::free(p);
}

TEST(AllocationCounter, CountsOnlyTheCurrentThread) {
  std::atomic<int> phase{0};
  std::thread worker([&] {
    while (phase.load() != 1) std::this_thread::yield();
    for (int i = 0; i < 100; ++i) {
      void* p = std::malloc(64);
      escape(p);
      std::free(p);
    }
    phase.store(2);
  });
  std::size_t n = 1;
  {
    AllocationCounter counter;
    phase.store(1);
    while (phase.load() != 2) std::this_thread::yield();
    n = counter.count();
  }
  worker.join();
  EXPECT_EQ(n, 0u);
}

}  // namespace
}  // namespace quatasc::test
