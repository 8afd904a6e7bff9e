// ik_params.h: weights (thesis Table 3.2), gains (3.6.5), limits (3.6.4), self-collision
// (3.6.2) and contact adaptation (3.6.1) parameters of the velocity-level QP inverse kinematics.
//
// Every cost term is w^2/2 |A qd - b|^2 (thesis Eq. 3.7: w multiplies A and b), so a weight is in
// the inverse unit of its residual (m/s, rad/s). A weight of 0 removes the term.
#pragma once

#include <array>

#include "firmware/core/fixed_vector.h"
#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/ik/capsule_geometry.h"
#include "firmware/ik/ik_sizes.h"

namespace fw::ik {

struct IkWeights {
  // ---- thesis Table 3.2 ----
  double joint = 0.5;              // w_qd: Eq. 3.39 (joint velocity tracking / regularisation)
  double com = 10.0;               // w_comd: CoM velocity (Eq. 3.37 with J_com)
  double torso = 3.0;              // w_utorsow: upper torso angular velocity
  double pelvis = 3.0;             // w_pelvisw: pelvis angular velocity
  double foot = 100.0;             // w_footd: foot (contact anchor) linear and angular velocity
  double velocity_change = 5e-3;   // w_dqd: Eq. 3.40
  // ---- not in Table 3.2 (chosen here, see firmware/ik/README.md) ----
  // Hand pose tracking (Eq. 3.37-3.38 on the palm frames): as the CoM's, above the torso's and
  // the joints', so the hands reach to about 1 mm against the posture terms (the reach tests);
  // balance does not rest on this weight but on the CoM support limit (IkParams::com_limit_*).
  double hand_linear = 10.0;
  double hand_angular = 3.0;
  // Identity floor on qd keeping G positive definite whatever the other weights (tests switch
  // every other term off).
  double floor = 1e-3;
};

struct IkGains {
  // Eq. 3.38 position gains K_p (1/s), thesis 3.6.5: 5 for CoM and upper torso orientation, 10
  // for the feet, 2 for joints. Pelvis orientation and hands are not given there: 5, as the
  // torso.
  double com_kp = 5.0;
  double torso_kp = 5.0;
  double pelvis_kp = 5.0;
  double foot_kp = 10.0;
  double joint_kp = 2.0;
  double hand_kp_linear = 5.0;
  double hand_kp_angular = 5.0;
  // The hands' feedback K_p (x_d* - x_ik) of Eq. 3.38 is saturated at these speeds (m/s per
  // world axis, rad/s in norm; the feed-forward xd_d* is not): a far or unreachable target does
  // not drive the arm through a singularity at high speed (without it a target 2 m out made the
  // arm chatter at its velocity limits in the tests).
  double hand_max_speed_mps = 0.3;
  double hand_max_angular_speed_radps = 1.0;
};

// Eq. 3.42: a box on the position of a frame's origin (world axes, m); +-inf: no bound.
struct CartesianLimit {
  int frame = -1;
  Vec3 lower_m = Vec3::Constant(-kInfinity);
  Vec3 upper_m = Vec3::Constant(kInfinity);
};
using CartesianLimits = FixedVector<CartesianLimit, static_cast<std::size_t>(kMaxCartesianLimits)>;

struct IkParams {
  IkWeights weights;
  IkGains gains;
  double dt_s = 1e-3;  // control period: integration step and the dt of Eq. 3.35, 3.41, 3.42

  // Frames (model frame indices).
  std::array<int, 2> sole_frames{{-1, -1}};  // contact anchors, 0 = left
  std::array<int, 2> hand_frames{{-1, -1}};  // hand targets (palms), 0 = left
  int pelvis_frame = 0;
  int torso_frame = -1;                      // -1: no torso term

  // Eq. 3.41 joint position limits (rad) and joint velocity limits (rad/s).
  JointVec q_min_rad = JointVec::Zero();
  JointVec q_max_rad = JointVec::Zero();
  JointVec qd_max_radps = JointVec::Zero();

  // Eq. 3.42.
  CartesianLimits cartesian_limits;
  // Eq. 3.42 on the CoM: its horizontal position relative to the midpoint of the two contact
  // anchors (world axes, m) stays within [com_limit_lower_m, com_limit_upper_m], so no hand
  // target, reachable or not, moves the IK's CoM off the support. The default box keeps 8 cm
  // (x) and 12 cm (y) to the edges of the Atlas double support region (feet 26 x 13.4 cm, soles
  // 22 cm apart). enable_com_limit = false drops the rows.
  bool enable_com_limit = true;
  Vec2 com_limit_lower_m = Vec2(-0.05, -0.06);
  Vec2 com_limit_upper_m = Vec2(0.05, 0.06);
  // A frame outside its box (or a pair inside its margin) is asked back at no more than this
  // speed, m/s, so a start outside the feasible set stays a feasible QP (Eq. 3.42 and 3.36
  // alone would demand the whole correction in one tick).
  double max_recovery_speed_mps = 0.2;

  // Eq. 3.34-3.36 as a velocity damper: for every pair closer than collision_influence_m the
  // row d_dot >= -collision_gain_per_s (d - margin) (Eq. 3.36 is the limit gain 1/dt; a lower
  // gain slows the approach over the last few cm so the linearisation error stays small).
  CapsulePairs collision_pairs;
  double collision_influence_m = 0.10;
  double collision_gain_per_s = 20.0;

  // Eq. 3.33: the anchors move towards the measured contact poses by this fraction per tick.
  double anchor_alpha = 1e-3;

  int max_qp_iterations = 200;  // active-set changes per solve (kIterationLimit beyond)
};

// Fills *params for fw::RobotModel: Table 3.2 weights, 3.6.5 gains, the l_sole / r_sole and
// l_palm / r_palm frames, the utorso frame, URDF joint limits shrunk by joint_limit_margin_rad
// (rad) on each side, URDF velocity limits capped at max_joint_speed_radps, the thesis 3.6.2
// capsule pairs with margin collision_margin_m, no Cartesian limits.
// kNotFound when a frame is missing; kInvalidInput for bad arguments.
Status MakeDefaultIkParams(IkParams* params, double joint_limit_margin_rad = 0.02,
                           double max_joint_speed_radps = 3.0, double collision_margin_m = 0.02);

// kOk when every value is finite and in range (weights and gains >= 0, floor > 0, frames valid,
// q_min < q_max, qd_max > 0, pairs name distinct capsules on different bodies, margins >= 0);
// kInvalidInput otherwise.
Status ValidateIkParams(const IkParams& params);

}  // namespace fw::ik
