// walking_config.h: every parameter of the walking behaviour (thesis 4.1, 4.2), with the
// evidence for the defaults.
#pragma once

#include <array>
#include <cstdint>

#include "hal/status.h"
#include "firmware/planner/ddp_config.h"
#include "firmware/walking/gait_state_machine.h"
#include "firmware/walking/motion_command.h"
#include "firmware/walking/plan_handoff.h"
#include "firmware/walking/step_adjuster.h"
#include "firmware/walking/swing_trajectory.h"
#include "firmware/wbc/id_params.h"
#include "firmware/wbc/id_sizes.h"

namespace fw::walking {

// How the CoM target acceleration is made: kPd tracks the plan's CoM with the ID's CoM PD
// (Eq. 3.19) and the plan's acceleration as feed-forward; kPolicy is thesis 3.5.2: the DDP
// policy (Eq. 2.3) at the estimated CoM state through the planning model gives Pdot*, the PD
// acts only on what the model leaves out (nothing in x and y; the LIPM's z).
enum class ComFeedback : std::uint8_t { kPd = 0, kPolicy };

// The CoM model of the planner (thesis Ch. 2; 5.2.3 uses the LIPM on level ground).
enum class PlannerModel : std::uint8_t { kPointMass = 0, kLipm };
const char* PlannerModelName(PlannerModel m);

struct WalkingConfig {
  WalkLimits limits;
  GaitConfig gait;
  SwingShape swing;
  // Steps up or down by more than step_height_threshold_m use this shape instead: the foot rises
  // before it travels (an edge is cleared before the toe reaches it) and with more clearance.
  SwingShape swing_stairs{0.08, 0.45, 0.35, 0.9, 0.0};
  double step_height_threshold_m = 0.03;
  HandoffConfig handoff;           // latency L of the planner hand-off, synchronous or threaded
  PlannerModel planner_model = PlannerModel::kPointMass;
  planner::DdpConfig ddp;          // iteration cap and tolerances of the replans
  ComFeedback com_feedback = ComFeedback::kPd;

  // Timing (thesis 4.2.5: 0.8 s per step at 0.4 m/s on the robot).
  double default_step_time_s = 0.8;   // touchdown to touchdown
  double double_support_s = 0.1;      // per step, capped at 40 % of the step time
  double first_transfer_s = 0.8;      // from the walk command to the first liftoff
  // Geometry.
  double stance_width_m = 0.0;        // nominal lateral distance of the soles; 0: measured at Start
  double touchdown_depth_m = 0.005;   // the swing aims this far below the footstep (lands surely)
  // The CoM is held this much lower than at Start while the behaviour runs (knees more bent, so
  // the trailing leg is not straight at liftoff).
  double com_height_drop_m = 0.06;

  // Planner in the loop (4.2.3): each plan covers the current stance and the next plan_steps
  // footsteps, then plan_settle_s of standing on the last; replanned once per single support at
  // replan_fraction of it, from the last plan's state.
  int plan_steps = 3;
  double plan_settle_s = 1.0;
  double replan_fraction = 0.3;
  // false (thesis 4.1 / 4.2.3): a replan starts from the last plan's state where it takes over;
  // true (thesis 5.2.3): from the estimated CoM state at the request (the plan starts then, so
  // it is L ticks old when used), and the target blends from the old plan to the new one over
  // switch_blend_s, so tracking errors do not accumulate from step to step.
  bool replan_from_estimate = false;
  double switch_blend_s = 0.1;
  // Foot placement feedback during the swing (a capture-point form of thesis 5.2; Eq. 5.4 blends
  // it in over the swing): the swing target moves by gain (e_x + e_v / omega) in the ground
  // plane, e the estimated CoM's error against the plan, limited to placement_max_m and then
  // saturated as any step. 0 turns it off (pure thesis 4.2: the plan offset of Eq. 4.3 alone).
  double placement_gain = 0.0;
  double placement_max_m = 0.15;
  // The middle level (thesis 5.2, 6.1.1; step_adjuster.h): the swing's foothold (and touchdown
  // time) re-optimised from the estimated CoM with the plan's value function. Off by default.
  // When on it replaces placement_gain's feedback. With timing (kTiming, kPlacementAndTiming) the
  // swing, the gait's single support, the queue and the CoM plan follow the chosen touchdown.
  MiddleLevelConfig middle;
  // Eq. 4.3: alpha ramps from 0 to 1 over this after each touchdown.
  double offset_ramp_s = 0.1;
  // 4.2.1 late touchdown: the swing foot is driven down at this speed and acceleration.
  double late_speed_mps = 0.3;
  double late_acc_mps2 = 3.0;

  // Stability for liftoff (4.2.1 / 4.2.4): the estimated external force and the CoM tracking
  // error below these; after a pause, stable this long before walking resumes.
  double pause_force_N = 150.0;
  double pause_com_error_m = 0.15;
  double resume_stable_s = 1.0;
  // Standing: the CoM moves to the support centre with minimum jerk over this.
  double stand_blend_s = 1.0;
  // After the last touchdown and its weight transfer, this long until the walk counts as over.
  double settle_after_s = 0.5;

  // Joint posture held by the Eq. 3.27 term (back, neck, arms); legs get their measured angles.
  wbc::JointVec joint_posture_rad = wbc::JointVec::Zero();
  std::array<bool, wbc::kNumJoints> posture_joint{};
};

// The defaults above, the standing posture for the posture joints (standing_posture.h).
Status MakeDefaultWalkingConfig(WalkingConfig* config);
// The ID QP weights the walking behaviour is tuned with, applied to the standing defaults
// (firmware/walking/README.md has the measurements): CoM acceleration w_comdd 1 -> 3 (the swing
// leg's reaction otherwise pulls the CoM 4 cm ahead of the plan at 0.4 m/s), angular momentum
// 0.05 -> 0.003 (the swing leg's momentum is let through instead of being fought with the CoP).
void ApplyWalkingIdWeights(wbc::IdParams* params);
// Eq. 4.1's alpha for the leg velocity loops while walking: 0.98 instead of the thesis's 0.95.
// The leak pulls the desired velocity towards the Butterworth-filtered measured rate, which lags
// by ~15 ms (Table 3.5, 15 Hz); at 0.95 the lag made the actuators' velocity loops brake the
// swing leg: the swing foot reached 25-50 % of the planned vertical acceleration (measured in
// the plant), landed early and ever shorter, and the robot fell after ~25 steps at 0.4 m/s.
inline constexpr double kWalkingVelocityAlpha = 0.98;
// kOk when every field is finite and in range.
Status ValidateWalkingConfig(const WalkingConfig& config);

}  // namespace fw::walking
