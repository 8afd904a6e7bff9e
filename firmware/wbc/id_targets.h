// id_targets.h: what a behaviour asks of the inverse dynamics QP in one tick (desired motions of
// thesis Eq. 3.19, contact plan, direct targets of Eq. 3.27, value function of Eq. 3.22, and the
// external / modelling-error force of Eq. 3.45). World axes, SI units.
#pragma once

#include <array>

#include "firmware/core/types.h"
#include "firmware/wbc/id_sizes.h"

namespace fw::wbc {

// Desired motion of a frame: x_d*, xd_d*, xdd_d* of Eq. 3.19 (world axes; orientation as the
// frame's axes in the world).
struct FrameTarget {
  Vec3 pos_m = Vec3::Zero();
  Mat3 rot = Mat3::Identity();
  Vec3 vel_mps = Vec3::Zero();
  Vec3 angvel_radps = Vec3::Zero();
  Vec3 acc_mps2 = Vec3::Zero();
  Vec3 angacc_radps2 = Vec3::Zero();
};

struct IdTargets {
  // CoM (Eq. 3.19 -> linear rows of Eq. 3.20), world.
  Vec3 com_pos_m = Vec3::Zero();
  Vec3 com_vel_mps = Vec3::Zero();
  Vec3 com_acc_mps2 = Vec3::Zero();
  // Desired rate of change of angular momentum about the CoM, added to -K_L L (N m).
  Vec3 angular_momentum_rate_Nm = Vec3::Zero();

  // Orientation targets (only the angular rows of Eq. 3.18 are used).
  FrameTarget pelvis;
  FrameTarget torso;

  // Contacts, index 0 = left sole, 1 = right sole. `in_contact` is the plan: a foot that should
  // carry weight (the QP blends its support factor towards 1; towards 0 when false). `foot` is
  // the motion tracked when the foot is not supporting (swing, Eq. 3.18-3.19 with the 3.5.4
  // swing gains); a supporting foot is held at zero acceleration (3.5.2).
  std::array<bool, kNumContacts> in_contact{{true, true}};
  std::array<FrameTarget, kNumContacts> foot{};
  // Desired CoP of each foot in its sole frame (x forward, y left), m (Eq. 3.25).
  std::array<Vec2, kNumContacts> cop_sole_m{{Vec2::Zero(), Vec2::Zero()}};
  // Desired share of the vertical force on the left foot, w* = Fz_L / (Fz_L + Fz_R) (Eq. 3.26);
  // also sets the vertical force targets of the wrench regularisation (Eq. 3.27). Values outside
  // [0, 1] (the default -1) mean: derive it from the CoM target between the two soles.
  double weight_left = -1.0;

  // Direct joint tracking (Eq. 3.27 with the 3.5.4 joint gains): qdd* = Kp (q_ref - q) +
  // Kd (qd_ref - qd) + qdd_ref.
  JointVec joint_q_ref_rad = JointVec::Zero();
  JointVec joint_qd_ref_radps = JointVec::Zero();
  JointVec joint_qdd_ref_radps2 = JointVec::Zero();
  // Torque target tau* of Eq. 3.27 (used when IdWeights::reg_torque > 0), N m.
  JointVec tau_ref_Nm = JointVec::Zero();

  // Value function of the CoM state X = [x; xdot] (Eq. 3.22): V_xx = value_sqrt' value_sqrt and
  // the set point X* (used when IdWeights::value_function > 0).
  Mat6 value_sqrt = Mat6::Identity();
  Vec6 value_setpoint = Vec6::Zero();

  // Modelling-error / external force at the model CoM, world, N (Eq. 3.44): the QP uses
  // h' = h - J_com' F_err (Eq. 3.45).
  Vec3 external_force_N = Vec3::Zero();
  // Generalised modelling-error force (Eq. 6.4's tau_err; firmware/estimation/model_error_force.h),
  // model convention (N on the base's linear rows, N m else): the QP uses h' = h - J_com' F_err + h_offset.
  TangentVec h_offset = TangentVec::Zero();
};

}  // namespace fw::wbc
