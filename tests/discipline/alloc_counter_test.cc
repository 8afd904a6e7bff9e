// alloc_counter_test.cc: proves the allocation counter sees C, C++, STL and Eigen allocations.
#include "tests/support/alloc_counter.h"

#include <Eigen/Core>
#include <cstdlib>
#include <gtest/gtest.h>
#include <memory>
#include <vector>

#include "firmware/core/types.h"

namespace {

using test_support::AllocationCounter;

// Keeps the compiler from eliding allocations whose results are unused.
template <typename T>
void Escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
}

TEST(AllocationCounter, CountsMalloc) {
  AllocationCounter counter;
  void* p = std::malloc(24);
  Escape(p);
  std::free(p);
  EXPECT_EQ(counter.allocations(), 1);
  EXPECT_GE(counter.bytes(), 24);
}

TEST(AllocationCounter, CountsNewAndArrayNew) {
  AllocationCounter counter;
  int* a = new int(4);
  Escape(a);
  double* b = new double[16];
  Escape(b);
  delete a;
  delete[] b;
  EXPECT_EQ(counter.allocations(), 2);
}

TEST(AllocationCounter, CountsAlignedNew) {
  struct alignas(64) Wide {
    double v[8];
  };
  AllocationCounter counter;
  auto* w = new Wide();
  Escape(w);
  delete w;
  EXPECT_EQ(counter.allocations(), 1);
}

TEST(AllocationCounter, CountsStdVectorGrowth) {
  AllocationCounter counter;
  std::vector<int> v;
  for (int i = 0; i < 100; ++i) v.push_back(i);
  Escape(v.data());
  EXPECT_GE(counter.allocations(), 2);
}

TEST(AllocationCounter, CountsEigenDynamicMatrix) {
  AllocationCounter counter;
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(10, 10);
  Escape(m.data());
  EXPECT_EQ(counter.allocations(), 1);
}

TEST(AllocationCounter, FixedSizeEigenDoesNotAllocate) {
  AllocationCounter counter;
  fw::Mat<12, 12> m = fw::Mat<12, 12>::Random();
  fw::Mat<12, 12> p = m * m.transpose();
  Escape(p.data());
  EXPECT_EQ(counter.allocations(), 0);
}

TEST(AllocationCounter, ResetStartsFromZero) {
  AllocationCounter counter;
  auto p = std::make_unique<int>(1);
  Escape(p.get());
  EXPECT_EQ(counter.allocations(), 1);
  counter.Reset();
  EXPECT_EQ(counter.allocations(), 0);
}

}  // namespace
