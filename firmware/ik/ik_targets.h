// ik_targets.h: what a behaviour asks of the inverse kinematics in one tick: the desired
// motions x_d*, xd_d* of thesis Eq. 3.38 for hands, CoM, pelvis and torso, and the joint
// references of Eq. 3.39. World axes, SI units. The feet are not targets: they are the IK's own
// contact anchors (Eq. 3.33), adapted towards the measured soles.
#pragma once

#include <array>

#include "firmware/core/types.h"
#include "firmware/ik/ik_sizes.h"

namespace fw::ik {

// A hand target: pose of the palm frame and its velocity feed-forward (Eq. 3.38).
struct HandTarget {
  bool active = false;            // false: the hand has no Cartesian term
  bool track_orientation = true;  // false: position only
  Vec3 pos_m = Vec3::Zero();
  Mat3 rot = Mat3::Identity();    // palm axes in the world
  Vec3 vel_mps = Vec3::Zero();
  Vec3 angvel_radps = Vec3::Zero();
  double weight_scale = 1.0;      // multiplies IkWeights::hand_* (key frames raise it)
};

struct IkTargets {
  std::array<HandTarget, 2> hand{};  // 0 = left, 1 = right

  // CoM (Eq. 3.37 with J_com). Horizontal rows always; the height row only when
  // track_com_height (else the height follows the posture).
  Vec3 com_pos_m = Vec3::Zero();
  Vec3 com_vel_mps = Vec3::Zero();
  bool track_com_height = false;
  double com_weight_scale = 1.0;

  // Pelvis and torso orientation (axes in the world) and angular velocity feed-forward.
  Mat3 pelvis_rot = Mat3::Identity();
  Vec3 pelvis_angvel_radps = Vec3::Zero();
  Mat3 torso_rot = Mat3::Identity();
  Vec3 torso_angvel_radps = Vec3::Zero();
  double orientation_weight_scale = 1.0;  // both pelvis and torso

  // Eq. 3.39: qd* = K_p (q_ref - q_ik) + qd_ref on the joints, 0 on the floating base.
  JointVec joint_q_ref_rad = JointVec::Zero();
  JointVec joint_qd_ref_radps = JointVec::Zero();
  double joint_weight_scale = 1.0;
};

// The measured contacts the anchors adapt to (Eq. 3.33): sole poses from the state estimate.
struct IkContactMeasurement {
  std::array<bool, 2> in_contact{{false, false}};
  std::array<Vec3, 2> sole_pos_m{{Vec3::Zero(), Vec3::Zero()}};
  std::array<Mat3, 2> sole_rot{{Mat3::Identity(), Mat3::Identity()}};
};

}  // namespace fw::ik
