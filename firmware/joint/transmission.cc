// transmission.cc: table interpolation of transmission ratios and coupled Jacobians.
#include "firmware/joint/transmission.h"

#include <algorithm>
#include <cmath>

namespace fw::joint {
namespace {

// Index and weight of q in n equally spaced samples on [lo, hi], clamped.
void Locate(double q, double lo, double hi, int n, int* i, double* w) {
  const double s = std::clamp((q - lo) / (hi - lo) * (n - 1), 0.0, static_cast<double>(n - 1));
  *i = std::min(static_cast<int>(s), n - 2);
  *w = s - *i;
}

}  // namespace

Status LeverRatio(const LeverTable& t, double q, double* dl_dq) {
  *dl_dq = 0.0;
  if (t.num_samples < 2 || t.num_samples > LeverTable::kMaxSamples || !(t.q_max_rad > t.q_min_rad) ||
      !std::isfinite(q) || !std::isfinite(t.q_min_rad) || !std::isfinite(t.q_max_rad)) {
    return Status::kInvalidInput;
  }
  int i = 0;
  double w = 0.0;
  Locate(q, t.q_min_rad, t.q_max_rad, t.num_samples, &i, &w);
  const auto a = static_cast<std::size_t>(i);
  *dl_dq = (1.0 - w) * t.dl_dq_m_per_rad[a] + w * t.dl_dq_m_per_rad[a + 1];
  return std::isfinite(*dl_dq) ? Status::kOk : Status::kInvalidInput;
}

Status CoupledJacobian(const CoupledTable& t, double qy, double qx, Mat2* jac) {
  jac->setZero();
  if (t.ny < 2 || t.nx < 2 || t.ny > CoupledTable::kMaxSamples || t.nx > CoupledTable::kMaxSamples ||
      !(t.qy_max_rad > t.qy_min_rad) || !(t.qx_max_rad > t.qx_min_rad) || !std::isfinite(qy) || !std::isfinite(qx)) {
    return Status::kInvalidInput;
  }
  int iy = 0, ix = 0;
  double wy = 0.0, wx = 0.0;
  Locate(qy, t.qy_min_rad, t.qy_max_rad, t.ny, &iy, &wy);
  Locate(qx, t.qx_min_rad, t.qx_max_rad, t.nx, &ix, &wx);
  const auto y = static_cast<std::size_t>(iy), x = static_cast<std::size_t>(ix);
  *jac = (1.0 - wy) * ((1.0 - wx) * t.jac[y][x] + wx * t.jac[y][x + 1]) +
         wy * ((1.0 - wx) * t.jac[y + 1][x] + wx * t.jac[y + 1][x + 1]);
  return jac->allFinite() ? Status::kOk : Status::kInvalidInput;
}

}  // namespace fw::joint
