// actuator_gains.h: gains specified in actuator (piston) space converted to the joint-space
// servo interface (thesis Eq. 3.47-3.54), and the split of a coupled 2x2 gain into per-joint
// diagonal gains plus cross-coupling torques (Eq. 3.52).
#pragma once

#include "hal/status.h"
#include "firmware/core/types.h"

namespace fw::joint {

// Actuator-space gains of one joint (Table 3.4, last three columns).
struct ActuatorGains {
  double kld = 0.0;   // on the actuator velocity error
  double fld = 0.0;   // actuator velocity feed-forward
  double kfp = 0.0;   // on the actuator force error
};
// Their joint-space equivalents.
struct JointGains {
  double kqd = 0.0;
  double fqd = 0.0;
  double ktaup = 0.0;
};

// Single linear actuator, dl/dq = lever (m/rad): Eq. 3.47 K_qd = dl/dq K_ld (and F_qd = dl/dq
// F_ld), Eq. 3.48 K_taup = dq/dl K_Fp. kOk; kInvalidInput for non-finite input or |dl/dq| < 1e-9
// (out zero).
Status ActuatorToJointGains(const ActuatorGains& a, double dl_dq, JointGains* out);

// Coupled pair, J = dl/dq (2x2, Eq. 3.49), K_l and K_F 2x2 actuator-space gain matrices:
// Eq. 3.51 K_qd = J^-1 K_ld J; Eq. 3.54 K_taup = J^-1 K_Fp J^-T. kOk; kInvalidInput for
// non-finite input or a J whose |det| < 1e-12 (out zero).
Status CoupledVelocityGain(const Mat2& jac, const Mat2& k_ld, Mat2* k_qd);
Status CoupledTorqueGain(const Mat2& jac, const Mat2& k_fp, Mat2* k_taup);

// Eq. 3.52: the joint interface takes one gain per joint, so K = diag + off-diagonal; the
// diagonal becomes the per-joint gains and the off-diagonal part, applied to this tick's error
// vector e (the error of the other joint), becomes a torque added to F_const:
//   diag = (k_yy, k_xx), cross = (k_yx e_x, k_xy e_y), and diag .* e + cross == K e exactly.
void SplitCoupledGain(const Mat2& k, const Vec2& error, Vec2* diag, Vec2* cross);

}  // namespace fw::joint
