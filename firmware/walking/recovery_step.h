// recovery_step.h: stepping to recover while standing (issue 15 item 4): the trigger (the
// capture point nearing the edge of the support rectangle) and the recovery footsteps (stepping
// foot from the push direction, footholds around the predicted capture point, as many steps as
// the step limits need), handed to the walking behaviour (WalkingBehaviour::StartRecovery),
// whose foot placement QP (step_adjuster.h) re-optimises every swing from the DDP value function.
//
//   RecoveryInput in;   // feet, sole rectangles, estimated CoM state, gravity (world frame)
//   RecoveryTriggerOutput trig;
//   EvaluateRecoveryTrigger(config, in, &trig);               // trig.fire: step now
//   walking::FootstepList steps;
//   PlanRecoverySteps(config, in, walking_limits, &steps);   // 2 .. max_steps footsteps
//
// Frames: world, z up; the support frame is the midpoint of the soles with their mean heading.
// Pure functions of their arguments: fixed-size, no heap, bounded loops.
#pragma once

#include <array>

#include "firmware/core/types.h"
#include "firmware/walking/foot_pose.h"
#include "firmware/walking/motion_command.h"
#include "hal/status.h"

namespace fw::walking {

inline constexpr int kMaxRecoverySteps = 4;

struct RecoveryConfig {
  bool enabled = false;  // sim --scenario stand --middle placement; off: in-place balance only
  // The trigger fires when the capture point xi = c + c_dot / omega is beyond the support
  // rectangle shrunk by -trigger_excursion_m front or back (negative: a region inside the
  // support polygon).
  // -0.03 m: measured in the ODE plant (firmware/walking/README.md, "Recovery steps"): the
  // largest pushes the in-place controller absorbs (60-80 N s) bring xi to -0.05..-0.003 m
  // (backward 70 N s: -0.003, falls at 80); 50 N s pushes stay below -0.041 m in every
  // direction, so they never step.
  double trigger_excursion_m = -0.03;
  // Sideways the threshold is beyond the support (m): a side step needs the weight on the far
  // foot first, which accelerates the CoM towards the push; measured, 80 N s to the left or
  // right fell with a side step at -0.03 m and are absorbed in place (excursion 0.018-0.025 m),
  // 90-100 N s fall in place.
  double lateral_trigger_excursion_m = 0.03;
  // Recovery step timing: touchdown to touchdown of each step (WalkLimits::min_step_time_s 0.5
  // is the floor); the first liftoff comes WalkingConfig::first_transfer_s after the plan.
  double step_time_s = 0.6;
  // Prediction horizon of the capture point for the first foothold: the first transfer plus the
  // first swing (s); xi(T) = p + (xi0 - p) exp(omega T) with the CoP p at the support centre.
  double predict_s = 0.35;
  // A step chain ends when each foot is within this of its goal (m).
  double reach_tolerance_m = 0.02;
  int max_steps = kMaxRecoverySteps;  // 2 .. kMaxRecoverySteps
  // The trigger must hold this long before the steps are planned (s): a capture point that
  // comes back inside within it does not step, and the footholds are planned from a state
  // that shows more of the push (the trigger fires 15-20 ms into a 0.1 s push of 100 N s).
  // 0: measured, 0.05 s recovered fewer pushes (forward 100 N s fell, 80 N s stepped 5 times).
  double confirm_s = 0.0;
  // After the hand-over to whole-body control (and after each recovery), no trigger for this
  // long (s): the start-up blend is not a push.
  double arm_delay_s = 0.5;
};

// kOk, or kInvalidInput (non-finite, step time below 0.5 s, max_steps outside [2, 4], ...).
Status ValidateRecoveryConfig(const RecoveryConfig& c);

// The support rectangle of one sole in its own frame (the ID's CoP bounds, wbc::ContactParams).
struct SoleRectangle {
  double x_min_m = -0.1, x_max_m = 0.1, y_min_m = -0.05, y_max_m = 0.05;
};

struct RecoveryInput {
  std::array<FootPose, 2> feet{};            // left, right sole centres (world)
  std::array<SoleRectangle, 2> soles{};
  Vec3 com_m = Vec3::Zero();                 // estimated CoM (world)
  Vec3 com_vel_mps = Vec3::Zero();
  double gravity_mps2 = 9.81;
  double stance_width_m = 0.0;               // nominal lateral distance of the soles; 0: measured
};

struct RecoveryTriggerOutput {
  bool fire = false;
  double excursion_m = 0.0;      // signed distance of xi outside the support rectangle (m)
  double excursion_x_m = 0.0;    // ... along the support frame's heading (front or back)
  double excursion_y_m = 0.0;    // ... sideways
  Vec2 capture_xy_m = Vec2::Zero();  // xi (world)
  Vec2 direction = Vec2::Zero();     // unit (xi - support centre), world; zero at the centre
  double omega_radps = 0.0;
};

// The capture point against the support rectangle (both soles' corners in the support frame).
// kOk; kInvalidInput (non-finite input, CoM not above the soles): *out says fire = false.
Status EvaluateRecoveryTrigger(const RecoveryConfig& c, const RecoveryInput& in, RecoveryTriggerOutput* out);

// The recovery footsteps: the foot on the side the capture point moves to steps first (left on
// a tie), the feet's goals are the predicted capture point -+ half the stance width (support
// frame heading), each step saturated from the other foot (SaturateStep) and the chain goes on
// alternately until both feet are within reach_tolerance_m of their goals or max_steps.
// kOk and *steps (2 .. max_steps, the last one closes the stance); kInvalidInput (bad input,
// *steps cleared).
Status PlanRecoverySteps(const RecoveryConfig& c, const RecoveryInput& in, const WalkLimits& limits,
                         FootstepList* steps);

}  // namespace fw::walking
