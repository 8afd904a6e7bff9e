// types_test.cc: Skew and AllFinite behave as documented.
#include "firmware/core/types.h"

#include <gtest/gtest.h>
#include <limits>

namespace {

TEST(Types, SkewIsTheCrossProduct) {
  const fw::Vec3 a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_NEAR((fw::Skew(a) * b - a.cross(b)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((fw::Skew(a) + fw::Skew(a).transpose()).norm(), 0.0, 0.0);
}

TEST(Types, AllFiniteRejectsNanAndInf) {
  fw::Vec6 v = fw::Vec6::Ones();
  EXPECT_TRUE(fw::AllFinite(v));
  v[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fw::AllFinite(v));
  v[3] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(fw::AllFinite(v));
}

TEST(Types, RowVectorAliasIsRowMajor) {
  fw::Mat<1, 4> r = fw::Mat<1, 4>::Zero();
  EXPECT_TRUE((fw::Mat<1, 4>::IsRowMajor));
  EXPECT_EQ(r.cols(), 4);
}

}  // namespace
