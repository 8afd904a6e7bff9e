// fixed_vector_test.cc: FixedVector keeps its capacity, reports overflow and never allocates.
#include "firmware/core/fixed_vector.h"

#include <gtest/gtest.h>

#include "tests/support/alloc_counter.h"

namespace {

TEST(FixedVector, PushUntilFullThenReportsCapacityExceeded) {
  test_support::AllocationCounter counter;
  fw::FixedVector<int, 3> v;
  EXPECT_TRUE(v.empty());
  EXPECT_EQ(v.PushBack(1), fw::Status::kOk);
  EXPECT_EQ(v.PushBack(2), fw::Status::kOk);
  EXPECT_EQ(v.PushBack(3), fw::Status::kOk);
  EXPECT_TRUE(v.full());
  EXPECT_EQ(v.PushBack(4), fw::Status::kCapacityExceeded);
  EXPECT_EQ(v.size(), 3u);
  EXPECT_EQ(v[2], 3);
  EXPECT_EQ(counter.allocations(), 0);
}

TEST(FixedVector, SwapRemoveAndPop) {
  fw::FixedVector<int, 4> v;
  for (int i = 0; i < 4; ++i) ASSERT_EQ(v.PushBack(10 * i), fw::Status::kOk);
  v.SwapRemove(1);  // 0, 30, 20
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[1], 30);
  volatile std::size_t out_of_range = 7;  // volatile: keeps GCC 12's -Warray-bounds quiet
  v.SwapRemove(out_of_range);             // out of range: no change
  EXPECT_EQ(v.size(), 3u);
  v.PopBack();
  EXPECT_EQ(v.size(), 2u);
  int sum = 0;
  for (int x : v) sum += x;
  EXPECT_EQ(sum, 30);
  v.Clear();
  EXPECT_TRUE(v.empty());
  v.PopBack();
  EXPECT_TRUE(v.empty());
}

}  // namespace
