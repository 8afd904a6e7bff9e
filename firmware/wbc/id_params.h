// id_params.h: weights (thesis Table 3.1), task gains (thesis 3.5.4) and contact parameters of
// the whole-body inverse dynamics QP.
//
// Every cost term is w^2/2 |A X - b|^2 (thesis Eq. 3.7 with w_i multiplying both A_i and b_i), so
// a weight is in the inverse units of its residual: accelerations in m/s^2 or rad/s^2, wrenches
// in N and N m, torques in N m. A weight of 0 removes the term from the QP.
#pragma once

#include <array>

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/wbc/id_sizes.h"

namespace fw::wbc {

struct IdWeights {
  // ---- thesis Table 3.1 (walking controller) ----
  double qdd = 0.1;             // w_qdd: joint acceleration tracking/regularisation (Eq. 3.27)
  double com = 1.0;             // w_comdd: CoM acceleration = linear rows of Eq. 3.20 / mass
  double torso = 0.3;           // w_utorsowd: upper torso angular acceleration (Eq. 3.18)
  double pelvis = 0.3;          // w_pelviswd: pelvis angular acceleration (Eq. 3.18)
  double foot = 1.0;            // w_footdd: foot linear + angular acceleration (Eq. 3.18)
  double stance_foot_factor = 100.0;  // "multiplied by 100 during stance" (3.5.4)
  double cop = 1e-4;            // w_cop: CoP tracking (Eq. 3.25)
  double weight_distribution = 0.0;  // w_w (Eq. 3.26)
  double reg_force = 1e-3;      // w_regF: contact wrench towards lambda* (Eq. 3.27)
  double reg_torque = 0.0;      // w_regTau: joint torque towards tau* (Eq. 3.27)
  double d_force = 1e-2;        // w_dF: change in contact wrench (Eq. 3.28)
  double d_torque = 3e-2;       // w_dtau: change in joint torque (Eq. 3.28)
  double value_function = 0.0;  // w_V: DDP value function of the CoM (Eq. 3.21-3.23), off
  // ---- not in Table 3.1 (chosen here; listed in firmware/wbc/README.md) ----
  // Angular rows of Eq. 3.20 (Ldot towards -K_L L): low, so the hip strategy stays available.
  double angular_momentum = 0.05;
  // 3.5.1: weight of the contact blend term, scaled by (1 - support): it pulls a contact's wrench
  // towards s lambda_ref (lambda_ref: the wrench at release when the contact is being unloaded,
  // the weight-share target when it is being loaded), so at s = 0 the wrench is zero.
  double unloaded_contact = 1.0;
  // Floor that keeps G positive definite whatever the other weights are (tests switch every
  // other term off): identity on qdd and on lambda.
  double floor_qdd = 1e-3;
  double floor_wrench = 1e-5;
};

struct IdGains {
  // Eq. 3.19 gains, thesis 3.5.4: upper body orientation 50 / 5.66 for roll and pitch, 10 / 3.16
  // for yaw (axes of the desired frame). Used for the utorso and for the pelvis.
  Vec3 torso_kp = Vec3(50.0, 50.0, 10.0);
  Vec3 torso_kd = Vec3(5.66, 5.66, 3.16);
  Vec3 pelvis_kp = Vec3(50.0, 50.0, 10.0);
  Vec3 pelvis_kd = Vec3(5.66, 5.66, 3.16);
  // Swing foot, 3.5.4: x, y 100 / 8; z 70 / 13.39 (world axes); roll, pitch 50 / 11.31; yaw
  // 30 / 8.76 (axes of the desired foot frame).
  Vec3 swing_kp_lin = Vec3(100.0, 100.0, 70.0);
  Vec3 swing_kd_lin = Vec3(8.0, 8.0, 13.39);
  Vec3 swing_kp_ang = Vec3(50.0, 50.0, 30.0);
  Vec3 swing_kd_ang = Vec3(11.31, 11.31, 8.76);
  // Joint tracking, 3.5.4: 5 / 2.
  double joint_kp = 5.0;
  double joint_kd = 2.0;
  // CoM (not in 3.5.4, where Pdot* comes from the DDP policy): a PD chosen for standing.
  Vec3 com_kp = Vec3(12.0, 12.0, 40.0);
  Vec3 com_kd = Vec3(7.0, 7.0, 12.0);
  // Angular momentum damping Ldot* = -K_L L (3.5.2: "set to damp out angular momentum"), 1/s.
  double angular_momentum_kd = 3.0;
};

// One contact (foot sole) of the model, with its support rectangle in the sole frame.
struct ContactParams {
  int frame = -1;          // model frame of the sole (wrench reference point, axes)
  double x_min_m = 0.0;    // d_x^-, d_x^+ of Eq. 3.31 (sole frame, margin applied)
  double x_max_m = 0.0;
  double y_min_m = 0.0;    // d_y^-, d_y^+
  double y_max_m = 0.0;
};

struct IdParams {
  IdWeights weights;
  IdGains gains;
  std::array<ContactParams, kNumContacts> contacts{};
  int pelvis_frame = 0;    // model frame of the pelvis (the base)
  int torso_frame = -1;    // model frame of the upper torso; -1: no torso term
  double mu = 0.7;         // friction pyramid coefficient, Eq. 3.30 (plant: 1.0; 0.7 ~ 1/sqrt(2))
  double fz_max_N = 0.0;   // Fz cap of a fully supporting contact (3.5.1 blended bound)
  // Torque limits of Eq. 3.15 (URDF effort limits), N m; +inf where the URDF gives none.
  JointVec tau_max_Nm = JointVec::Zero();
  double dt_s = 1e-3;      // control period (value-function term, Eq. 3.21)
  // 3.5.1: time constant of the first-order low-pass that blends a contact's support factor
  // (its Fz cap, wrench regularisation and stance acceleration weight) between 0 and 1, s.
  double contact_blend_tau_s = 0.03;
  int max_qp_iterations = 300;  // active-set changes per solve (bounded; kIterationLimit beyond)
};

// Fills *params for fw::RobotModel: Table 3.1 weights, 3.5.4 gains, the soles named "l_sole" /
// "r_sole" with the rectangle spanned by their contact points shrunk by cop_margin_m on every
// side, the "utorso" frame, URDF effort limits, fz_max = 2 m g. kNotFound when the model has no
// l_sole / r_sole frame or a sole without contact points; kInvalidInput for a margin that leaves
// no rectangle.
Status MakeDefaultIdParams(IdParams* params, double cop_margin_m = 0.01);

// kOk when every parameter is finite and in range (weights and gains >= 0, frames valid,
// rectangles non-empty, mu > 0, fz_max > 0, dt > 0, tau_max > 0); kInvalidInput otherwise.
Status ValidateIdParams(const IdParams& params);

}  // namespace fw::wbc
