// types.h: fixed-size Eigen aliases shared by every firmware component (no dynamic sizes here).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fw {

using Scalar = double;

template <int N>
using Vec = Eigen::Matrix<double, N, 1>;
template <int Rows, int Cols>
using Mat = Eigen::Matrix<double, Rows, Cols,
                          (Rows == 1 && Cols != 1) ? Eigen::RowMajor : Eigen::ColMajor>;

using Vec2 = Vec<2>;
using Vec3 = Vec<3>;
using Vec4 = Vec<4>;
using Vec6 = Vec<6>;
using Mat2 = Mat<2, 2>;
using Mat3 = Mat<3, 3>;
using Mat4 = Mat<4, 4>;
using Mat6 = Mat<6, 6>;
using Quat = Eigen::Quaterniond;   // Hamilton convention, stored x,y,z,w by Eigen; w() is scalar.
using Iso3 = Eigen::Isometry3d;

// Skew-symmetric cross-product matrix: Skew(a) * b == a.cross(b).
inline Mat3 Skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(),
       a.z(), 0.0, -a.x(),
       -a.y(), a.x(), 0.0;
  return s;
}

// True when every coefficient is a finite number (no NaN, no Inf).
template <typename Derived>
inline bool AllFinite(const Eigen::DenseBase<Derived>& m) {
  return m.allFinite();
}

}  // namespace fw
