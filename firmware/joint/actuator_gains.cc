// actuator_gains.cc: Eq. 3.47-3.54 gain conversions and the Eq. 3.52 split.
#include "firmware/joint/actuator_gains.h"

#include <cmath>

namespace fw::joint {

Status ActuatorToJointGains(const ActuatorGains& a, double dl_dq, JointGains* out) {
  *out = JointGains{};
  if (!std::isfinite(a.kld) || !std::isfinite(a.fld) || !std::isfinite(a.kfp) || !std::isfinite(dl_dq) ||
      std::fabs(dl_dq) < 1e-9) {
    return Status::kInvalidInput;
  }
  out->kqd = dl_dq * a.kld;
  out->fqd = dl_dq * a.fld;
  out->ktaup = a.kfp / dl_dq;
  return Status::kOk;
}

namespace {
bool Invert2(const Mat2& j, Mat2* inv) {
  const double det = j(0, 0) * j(1, 1) - j(0, 1) * j(1, 0);
  if (!j.allFinite() || !(std::fabs(det) >= 1e-12)) return false;
  *inv << j(1, 1) / det, -j(0, 1) / det, -j(1, 0) / det, j(0, 0) / det;
  return true;
}
}  // namespace

Status CoupledVelocityGain(const Mat2& jac, const Mat2& k_ld, Mat2* k_qd) {
  k_qd->setZero();
  Mat2 inv;
  if (!k_ld.allFinite() || !Invert2(jac, &inv)) return Status::kInvalidInput;
  *k_qd = inv * k_ld * jac;
  return Status::kOk;
}

Status CoupledTorqueGain(const Mat2& jac, const Mat2& k_fp, Mat2* k_taup) {
  k_taup->setZero();
  Mat2 inv;
  if (!k_fp.allFinite() || !Invert2(jac, &inv)) return Status::kInvalidInput;
  *k_taup = inv * k_fp * inv.transpose();
  return Status::kOk;
}

void SplitCoupledGain(const Mat2& k, const Vec2& e, Vec2* diag, Vec2* cross) {
  *diag = Vec2(k(0, 0), k(1, 1));
  *cross = Vec2(k(0, 1) * e(1), k(1, 0) * e(0));
}

}  // namespace fw::joint
