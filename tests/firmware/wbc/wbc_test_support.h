// wbc_test_support.h: a standing robot state for the whole-body QP tests (nominal posture, soles
// flat on z = 0) and helpers to read results.
#pragma once

#include <cmath>

#include "firmware/behaviour/standing_posture.h"
#include "firmware/model/robot.h"
#include "firmware/wbc/id_sizes.h"
#include "firmware/wbc/inverse_dynamics.h"

namespace fw::wbc::test {

// Standing posture of firmware/behaviour/standing_posture.cc with the soles on z = 0.
inline void StandingState(ConfigVec* q, TangentVec* v) {
  behaviour::HoldPostureConfig hold;
  (void)behaviour::MakeStandingHoldConfig(&hold);
  *q = model::NeutralConfiguration<RobotModel>();
  for (int j = 0; j < kNumJoints; ++j) (*q)(7 + j) = hold.q_nominal_rad[static_cast<std::size_t>(j)];
  static RobotDynamics dyn;
  (void)dyn.Update(*q, TangentVec::Zero());
  Mat3 r;
  Vec3 p;
  (void)dyn.FramePlacement(RobotModel::kSoles[0].frame, &r, &p);
  (*q)(2) = -p.z();
  v->setZero();
}

// Targets that hold the current state: CoM, pelvis, torso and feet where they are, joints at
// their current angles, both feet in contact.
inline IdTargets HoldTargets(const RobotDynamics& dyn, const IdParams& params, const ConfigVec& q) {
  IdTargets t;
  t.com_pos_m = dyn.CoM();
  Vec3 p;
  (void)dyn.FramePlacement(params.pelvis_frame, &t.pelvis.rot, &p);
  if (params.torso_frame >= 0) (void)dyn.FramePlacement(params.torso_frame, &t.torso.rot, &p);
  for (int c = 0; c < kNumContacts; ++c) {
    FrameTarget& f = t.foot[static_cast<std::size_t>(c)];
    (void)dyn.FramePlacement(params.contacts[static_cast<std::size_t>(c)].frame, &f.rot, &f.pos_m);
  }
  t.joint_q_ref_rad = q.tail<kNumJoints>();
  return t;
}

// Weights with every term off except the floors (the isolation tests switch one term on).
inline IdWeights NoTerms() {
  IdWeights w;
  w.qdd = w.com = w.torso = w.pelvis = w.foot = 0.0;
  w.stance_foot_factor = 1.0;
  w.cop = w.weight_distribution = w.reg_force = w.reg_torque = w.d_force = w.d_torque = 0.0;
  w.value_function = w.angular_momentum = w.unloaded_contact = 0.0;
  return w;
}

}  // namespace fw::wbc::test
