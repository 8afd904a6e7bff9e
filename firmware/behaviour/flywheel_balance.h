// flywheel_balance.h: the angular momentum controller of thesis 5.3 on the full robot: two
// LIP+flywheel QPs (sagittal, coronal; firmware/middle/flywheel_qp.h) fed with the estimated CoM
// state and the torso angle / centroidal angular momentum (Eq. 5.9), whose outputs become the ID
// targets: desired CoP, desired rate of change of angular momentum (the flywheel torque, the
// sagittal one negated), CoM acceleration from the LIPFM dynamics, and the torso / pelvis lean
// that the flywheel angle stands for.
//
// The flywheel state (theta, thetad) of each plane is the planned one, integrated here from the
// QP's torque every tick and kept inside the angle limits; the CoM state is the measured one.
// The torso and pelvis track the planned lean (Eq. 3.19), so the lean the robot makes is the one
// the QP planned within its limits, and the QP's cost on theta brings it back to the posture.
// (Feeding the measured torso angle and L / I back instead, as Eq. 5.9 does, let the posture
// drift on the full robot: nothing held it, tested in the ODE simulation.)
//
// Value function: the plane's LQR (DARE of Eq. 5.5 with the thesis 5.3.2 Q, R; the high level
// of a fixed-point balance task reduces to LQR, 5.3.2) is the terminal V of every solve, so the
// QP's Hessian is factorised once (in Configure) and every later solve hot-starts.
//
// Signs (world axes, z up, the LIPFM derivation m z xdd = m g (x - p) + tau):
//   sagittal (axis x): theta = -torso pitch (rotation about +y), thetad = -L_y / I_s, Ldot_y = -tau_s
//   coronal  (axis y): theta = +torso roll  (rotation about +x), thetad = +L_x / I_c, Ldot_x = +tau_c
#pragma once

#include <array>
#include <cstdint>

#include "firmware/core/types.h"
#include "firmware/middle/flywheel_qp.h"
#include "firmware/planner/lip_flywheel_model.h"
#include "hal/status.h"

namespace fw::behaviour {

struct FlywheelBalanceConfig {
  bool enabled = false;  // false: the standing balance is exactly the CoM PD of its script
  // CoM height above the soles of the QPs' model (z of Eq. 5.5), m: Atlas v5 standing in the
  // ODE simulation (sim --scenario stand --log: com_z 1.15 m over soles at 0).
  double com_height_m = 1.15;
  // Flywheel inertias about the CoM, kg m^2: thesis 5.3.2's I_s = 11, I_c = 23 for a 97 kg Atlas,
  // scaled by the mass ratio 174.3 / 97 of our model (placeholder until measured).
  double inertia_sagittal_kgm2 = 20.0;
  double inertia_coronal_kgm2 = 41.0;
  // |tau| bound of the QP (the "arbitrary torque limits" of 5.3.1), N m.
  double torque_max_Nm = 150.0;
  // false: only the sagittal plane runs (the coronal plane keeps the script's CoM PD): on one foot
  // the coronal flywheel lost pushes towards the free foot that the CoM PD recovers (ODE
  // simulation, 250 N x 0.1 s to the right, with coronal limits of 0.25 and 0.05 rad; README).
  bool coronal_plane = false;
  // |theta| bound: the torso lean the QP may plan, per plane (sagittal, coronal), rad.
  double angle_max_sagittal_rad = 0.35;
  double angle_max_coronal_rad = 0.05;
  // Inset of the CoP bounds inside the ID's sole rectangles (which already carry their own
  // margin), m: the QP plans with a little room for the ID's tracking error.
  double cop_inset_m = 0.005;
  // LIPFM cost: thesis 5.3.2 Q = diag(10, 0.01, 1, 0.01) except theta's weight, raised so the
  // torso returns to its posture after the push (tests/sim_host/balance/flywheel_balance_test.cc);
  // R = diag(1000, 0.01) as 5.3.2.
  Vec4 q_diag = Vec4(10.0, 300.0, 1.0, 10.0);
  Vec2 r_diag = Vec2(1000.0, 0.01);
  // Solve every this many ticks (>= 1); in between the last controls are held (the LIPFM's
  // zero-order hold is dt = 10 ms, so up to 10 keeps the model's own discretisation).
  int solve_period_ticks = 1;
};

// Support region and robot figures of one tick (world axes).
struct FlywheelBalanceInput {
  Vec3 com_m = Vec3::Zero();           // estimated CoM (model)
  Vec3 com_vel_mps = Vec3::Zero();
  Vec3 angular_momentum_Nms = Vec3::Zero();  // L about the CoM
  Vec2 torso_lean_rad = Vec2::Zero();  // measured torso (roll, pitch) vs its reference (diagnostics)
  Vec2 reference_xy_m = Vec2::Zero();  // where the CoM should rest (the script's CoM target)
  Vec2 reference_vel_xy_mps = Vec2::Zero();  // its velocity (the QP's state is relative to it)
  Vec2 support_min_xy_m = Vec2::Zero();  // axis-aligned box of the supporting soles
  Vec2 support_max_xy_m = Vec2::Zero();
  double com_height_m = 0.85;            // CoM above the supporting soles (z of Eq. 5.5)
  double dt_s = 0.001;                   // time since the previous Step (integration of the flywheel)
};

struct FlywheelBalanceOutput {
  Vec2 cop_xy_m = Vec2::Zero();          // desired CoP (world)
  Vec2 com_acc_xy_mps2 = Vec2::Zero();   // LIPFM CoM acceleration with these controls
  Vec2 torque_Nm = Vec2::Zero();         // (tau_s, tau_c) of the two planes
  Vec3 angular_momentum_rate_Nm = Vec3::Zero();  // (tau_c, -tau_s, 0)
  Vec2 lean_rad = Vec2::Zero();          // flywheel angles as (roll, pitch), the QP's state (clamped)
  Vec2 lean_rate_radps = Vec2::Zero();   // (roll, pitch) rates of the planned flywheel
  Vec2 lean_acc_radps2 = Vec2::Zero();   // (roll, pitch) accelerations: tau / I with signs
  Vec2 momentum_xy_Nms = Vec2::Zero();   // planned angular momentum about world x, y: I thetad with signs
  double max_planned_angle_rad = 0.0;    // over both planes' horizons, last solve
  int qp_iterations = 0;                 // both planes, this tick (0 when held)
  bool solved = false;                   // the QPs ran this tick
  bool angle_clamped = false;            // the integrated angle reached its limit this tick
};

// Statuses: Configure kOk / kInvalidInput (non-finite or non-positive figures) / the QP's or the
// DARE's failures. Step kOk; kNotReady before Configure; kInvalidInput for non-finite input or an
// empty support box; the QP's statuses (then the outputs are the clamped reference controls:
// CoP at the reference point clamped into the box, zero torque, the LIP acceleration).
class FlywheelBalance {
 public:
  Status Configure(const FlywheelBalanceConfig& config, double mass_kg, double com_height_m,
                   double gravity_mps2);
  void Reset() {
    tick_ = 0;
    have_solution_ = false;
    flywheel_ = {{Vec2::Zero(), Vec2::Zero()}};
  }
  Status Step(const FlywheelBalanceInput& in, FlywheelBalanceOutput* out);

  const FlywheelBalanceConfig& config() const { return config_; }
  const Mat4& terminal_value(int plane) const { return v_[static_cast<std::size_t>(plane)]; }
  const planner::LipFlywheelModel& model(int plane) const { return model_[static_cast<std::size_t>(plane)]; }
  const middle::FlywheelQp& qp(int plane) const { return qp_[static_cast<std::size_t>(plane)]; }

 private:
  FlywheelBalanceConfig config_;
  bool ready_ = false;
  bool have_solution_ = false;
  std::uint32_t tick_ = 0;
  std::array<planner::LipFlywheelModel, 2> model_{};  // 0 sagittal (axis x), 1 coronal (axis y)
  std::array<Mat4, 2> v_{{Mat4::Zero(), Mat4::Zero()}};
  std::array<Vec2, 2> u_{{Vec2::Zero(), Vec2::Zero()}};  // held (p relative to the reference, tau)
  std::array<Vec2, 2> flywheel_{{Vec2::Zero(), Vec2::Zero()}};  // planned (theta, thetad) per plane
  double max_planned_angle_rad_ = 0.0;
  std::array<middle::FlywheelQp, 2> qp_;
  middle::FlywheelQpInput qp_in_;
  middle::FlywheelQpOutput qp_out_;
};

// Torso lean (roll about world x, pitch about world y), rad, of `rot` relative to `reference`:
// the x, y components of the rotation vector of rot reference' (world axes).
Vec2 LeanOf(const Mat3& rot, const Mat3& reference);
// The inverse for a target: the reference rotated by the lean (roll about x, pitch about y).
Mat3 LeanedRotation(const Mat3& reference, const Vec2& lean_rad);

}  // namespace fw::behaviour
