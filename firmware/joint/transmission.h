// transmission.h: actuator-to-joint transmissions (thesis 3.8.1): a linear actuator on one joint
// with a tabulated dl/dq(q), or two actuators coupled on a pair of joints (the Atlas ankle,
// Eq. 3.49) with a tabulated 2x2 Jacobian J(q_y, q_x) = dl/dq.
//
// The generated robot model declares no transmission (the URDF has no <transmission> elements and
// tools/model_gen emits none), so on this robot every joint is direct drive (dl/dq = 1) and the
// conversions are identities. How one would be declared: a URDF <transmission> per actuated
// joint (or per coupled pair) with a dl/dq table, which the generator would emit as a constexpr
// table of LeverTable / CoupledTable records next to kJoints; JointLevelConfig would then point
// each joint at its record. The functions are tested on synthetic transmissions.
#pragma once

#include <array>

#include "hal/status.h"
#include "firmware/core/types.h"

namespace fw::joint {

// dl/dq sampled at equally spaced joint angles q_min .. q_max (num_samples >= 2), linearly
// interpolated, clamped at the ends (thesis: "specified in a table ... linear interpolation").
struct LeverTable {
  static constexpr int kMaxSamples = 64;
  double q_min_rad = 0.0, q_max_rad = 0.0;
  int num_samples = 0;
  std::array<double, kMaxSamples> dl_dq_m_per_rad{};
};

// J(q_y, q_x) sampled on a grid, bilinear interpolation, clamped.
struct CoupledTable {
  static constexpr int kMaxSamples = 16;
  double qy_min_rad = 0.0, qy_max_rad = 0.0, qx_min_rad = 0.0, qx_max_rad = 0.0;
  int ny = 0, nx = 0;
  std::array<std::array<Mat2, kMaxSamples>, kMaxSamples> jac{};  // [iy][ix], dl/dq (m/rad)
};

// kOk; kInvalidInput for a malformed table or non-finite q (*out = 0 / zero matrix).
Status LeverRatio(const LeverTable& table, double q_rad, double* dl_dq);
Status CoupledJacobian(const CoupledTable& table, double qy_rad, double qx_rad, Mat2* jac);

}  // namespace fw::joint
