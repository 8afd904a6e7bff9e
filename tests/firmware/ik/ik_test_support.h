// ik_test_support.h: robot states for the IK tests (standing posture on the ground, random
// configurations within the joint limits) and a finite-difference helper.
#pragma once

#include <random>

#include "firmware/behaviour/standing_posture.h"
#include "firmware/ik/ik_sizes.h"
#include "firmware/model/configuration.h"
#include "firmware/model/robot.h"

namespace fw::ik::test {

// The standing posture of firmware/behaviour/standing_posture.cc with the soles on z = 0.
inline ConfigVec StandingConfiguration() {
  behaviour::HoldPostureConfig hold;
  (void)behaviour::MakeStandingHoldConfig(&hold);
  ConfigVec q = model::NeutralConfiguration<RobotModel>();
  for (int j = 0; j < kNumJoints; ++j) q(7 + j) = hold.q_nominal_rad[static_cast<std::size_t>(j)];
  static RobotDynamics dyn;
  (void)dyn.ComputeKinematics(q);
  Mat3 r;
  Vec3 p;
  (void)dyn.FramePlacement(RobotModel::kSoles[0].frame, &r, &p);
  q(2) = -p.z();
  return q;
}

// A random configuration: base position in a 1 m cube, random orientation, joints uniform
// within their (finite) limits.
inline ConfigVec RandomConfiguration(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ConfigVec q = model::NeutralConfiguration<RobotModel>();
  q.head<3>() = Vec3(u(*rng), u(*rng), u(*rng));
  Quat quat(u(*rng), u(*rng), u(*rng), u(*rng));
  quat.normalize();
  q(3) = quat.w();
  q(4) = quat.x();
  q(5) = quat.y();
  q(6) = quat.z();
  for (int j = 0; j < kNumJoints; ++j) {
    const model::JointInfo& info = RobotModel::kJoints[static_cast<std::size_t>(j)];
    const double lo = std::isfinite(info.lower) ? info.lower : -3.0;
    const double hi = std::isfinite(info.upper) ? info.upper : 3.0;
    q(7 + j) = lo + 0.5 * (u(*rng) + 1.0) * (hi - lo);
  }
  return q;
}

// q (+) h e_i: the configuration moved by h along velocity coordinate i (model convention).
inline ConfigVec Perturb(const ConfigVec& q, int i, double h) {
  TangentVec v = TangentVec::Zero();
  v[i] = 1.0;
  ConfigVec out;
  (void)model::Integrate<RobotModel>(q, v, h, &out);
  return out;
}

}  // namespace fw::ik::test
