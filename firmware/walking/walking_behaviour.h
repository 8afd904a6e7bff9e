// walking_behaviour.h: the walking behaviour of the controller (thesis 4.1, 4.2): turns motion
// commands and the estimate into the whole-body ID QP's targets every tick.
//
// It is the controller's BehaviourKind::kWalk (firmware/behaviour/behaviour.h):
//   static WalkingBehaviour walk;               // ~1.5 MB: both planners and their plans
//   walk.Configure(config, id_params);
//   walk.Start(ctx);                            // at the hand-over: stands where it is
//   walk.SetCommand(cmd, &check);               // any time; validated at once
//   every tick: walk.Step(ctx, &targets);       // marks middle_level (and planner) on ctx.probe
//   after the tick: if (walk.PlannerWorkPending()) walk.RunPlannerWork(probe);  // deferred hand-off
//
// Modes: standing (the CoM moves to the support centre and stays) -> starting (the first plan is
// requested; published L ticks later) -> walking -> standing. In walking, each step is double
// support (weight transfer along the plan) then single support: liftoff only when stability has
// held (gait_state_machine.h; otherwise the safety pause: back to standing in double support,
// counted, walking resumes after resume_stable_s of stability), the swing foot on a quintic from
// its liftoff pose to the footstep (swing_trajectory.h), touchdown from the foot force (early:
// contact switches; late: the foot is driven down), the Eq. 4.3 offset of the planned CoM and CoP
// by the touchdown error with alpha ramping in. The CoM plan (walk_planner.h) covers the current
// stance and the next plan_steps footsteps and is replanned once per single support from the last
// plan's state (4.1, 4.2.3); its CoM trajectory is the CoM target (position, velocity,
// acceleration), its CoP the stance foot's CoP target and the weight split, its value function
// the value-function term (Eq. 3.22). Velocity commands are turned into footsteps each replan
// (footstep_generator.h); footstep lists are walked as given (after saturation).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/behaviour/behaviour.h"
#include "firmware/core/fixed_vector.h"
#include "hal/status.h"
#include "firmware/model/robot.h"
#include "firmware/probe/tick_probe.h"
#include "firmware/walking/footstep_generator.h"
#include "firmware/walking/gait_state_machine.h"
#include "firmware/walking/motion_command.h"
#include "firmware/walking/step_adjuster.h"
#include "firmware/walking/swing_trajectory.h"
#include "firmware/walking/walk_planner.h"
#include "firmware/walking/walking_config.h"
#include "firmware/wbc/id_params.h"
#include "firmware/wbc/id_targets.h"

namespace fw::walking {

enum class WalkMode : std::uint8_t { kStanding = 0, kStarting, kWalking, kPaused };
const char* WalkModeName(WalkMode m);

// What the behaviour reads besides the model state.
struct WalkingInput {
  std::array<double, 2> foot_fz_N{};       // measured sole normal forces (left, right), N
  Vec3 external_force_N = Vec3::Zero();    // estimated external / modelling-error force (Eq. 3.44)
  Vec3 com_offset_m = Vec3::Zero();        // estimated CoM offset (Eq. 3.43): true CoM - model CoM
  bool estimate_valid = false;             // the two above are valid
};

// One step of the walk: where, which foot, when.
struct ScheduledStep {
  FootstepTarget target;
  double liftoff_s = 0.0;
  double touchdown_s = 0.0;
  bool closing = false;  // the last step of a walk that ends (feet side by side)
  double frame_distance_m = 0.0;  // walking-frame translation of this step (velocity walks)
};
using StepQueue = FixedVector<ScheduledStep, kMaxCommandFootsteps>;

struct WalkingStats {
  std::uint32_t commands_accepted = 0;
  std::uint32_t commands_rejected = 0;
  std::uint32_t saturated_commands = 0;   // accepted commands with at least one value clamped
  std::uint32_t saturated_values = 0;     // values clamped, over all commands and generated steps
  std::uint32_t plan_requests = 0;
  std::uint32_t plan_start_retries = 0;   // start plans that were not published (retried)
  std::uint32_t walks = 0;                // walks started
  double distance_planned_m = 0.0;        // walking-frame translation of generated steps
  double max_placement_error_m = 0.0;     // largest |actual - target| touchdown position (xy)
  double last_placement_error_m = 0.0;
  // Step timing (config.middle, thesis 6.1.1): swing re-plans to a moved touchdown, the swings
  // that had one, the replans requested for a re-timed touchdown, the largest |touchdown moved|.
  std::uint32_t swing_retimes = 0;
  std::uint32_t retimed_swings = 0;
  std::uint32_t retime_replans = 0;
  double max_retime_s = 0.0;
};

class WalkingBehaviour final : public behaviour::WholeBodyBehaviour {
 public:
  // kOk; kInvalidInput (ValidateWalkingConfig, ValidateIdParams).
  Status Configure(const WalkingConfig& config, const wbc::IdParams& id_params);

  const char* name() const override { return "walk"; }
  // Captures the feet and the CoM from ctx.dyn (updated at the estimate) at ctx.t_s: standing.
  // kOk; kNotReady when not configured.
  Status Start(const behaviour::BehaviourContext& ctx) override;
  // Targets for ctx.t_s from the estimate (model state, foot forces, CoM offset / external force
  // estimate of Eq. 3.43-3.44). Always kOk (the targets are complete and finite; a walk that
  // cannot go on comes to a stand and says so in its counters).
  Status Step(const behaviour::BehaviourContext& ctx, wbc::IdTargets* targets) override;
  bool started() const { return started_; }
  // Recovery steps while standing (recovery_step.h; walking_recovery.cc): Start(ctx), then the
  // footstep list is checked as a command and its plan requested at once from the estimated CoM
  // state (position and velocity, the CoM offset included), without the standing blend.
  // kOk (mode() is kStarting); kNotReady (not configured, planner busy); kInvalidInput (the
  // list, *check says why); the plan request's status.
  Status StartRecovery(const behaviour::BehaviourContext& ctx, const FootstepList& steps, CommandCheck* check);

  // Validates and applies a command (motion_command.h): kOk (check says what was saturated);
  // kInvalidInput (malformed: nothing changes); kNotReady (not started, or a footstep list while
  // a walk is in progress: stop first).
  Status SetCommand(const MotionCommand& command, CommandCheck* check);

  // The planner's slower task (walk_planner.h): pending work and its execution (marked on probe).
  bool PlannerWorkPending() const { return planner_.WorkPending(); }
  void RunPlannerWork(const probe::Probe& probe) { planner_.RunPending(probe); }

  WalkMode mode() const { return mode_; }
  GaitPhase phase() const { return gait_.phase(); }
  const GaitStateMachine& gait() const { return gait_; }
  const WalkPlanner& planner() const { return planner_; }
  WalkPlanner& planner() { return planner_; }
  const WalkingStats& stats() const { return stats_; }
  const WalkingConfig& config() const { return config_; }
  // Logged quantities of the last Step: the CoM and CoP targets (offset included, before the
  // controller's CoM-offset compensation), the current footstep target and swing-foot target.
  const Vec3& com_target() const { return com_target_; }
  const Vec2& cop_target() const { return cop_target_; }
  const FootPose& step_target() const { return step_target_; }
  // The foot of the last touchdown (valid once gait().counters().steps > 0).
  FootSide last_step_side() const { return last_step_side_; }
  const wbc::FrameTarget& foot_target(int side) const { return foot_target_[static_cast<std::size_t>(side)]; }
  const FootPose& foot(int side) const { return feet_[static_cast<std::size_t>(side)]; }
  const Vec3& plan_offset() const { return offset_; }
  const Vec2& placement_adjustment() const { return placement_m_; }
  // The middle level (config().middle): its last answer and counters.
  const StepAdjuster& step_adjuster() const { return adjuster_; }
  const StepAdjusterOutput& middle_output() const { return middle_out_; }
  double offset_alpha() const { return alpha_; }
  const StepQueue& steps() const { return steps_; }
  // The command in force (what was accepted last).
  const MotionCommand& command() const { return command_; }

 private:
  void Begin(const RobotDynamics& dyn, double t_s);
  void Tick(const RobotDynamics& dyn, const wbc::ConfigVec& q, const WalkingInput& in, double t_s,
            wbc::IdTargets* targets);
  void MeasureFeet(const RobotDynamics& dyn);
  bool Stable(const RobotDynamics& dyn, const WalkingInput& in) const;
  void BeginStanding(double t_s, const Vec3& from_pos, const Vec3& from_vel);
  void StandingTarget(double t_s, wbc::IdTargets* t);
  Status BuildSteps(double t0_s, StepQueue* out);
  Status BuildRequest(double t0_s, bool start, const StepQueue& steps, planner::PlanRequest* request) const;
  void TryStart(double t_s, const RobotDynamics& dyn);
  Status RequestStart(double t_s, const Vec6& x_now);  // the first plan from CoM state x_now at t_s
  void Replan(double t_s, const RobotDynamics& dyn, const WalkingInput& in);
  void OnLiftoff(double t_s, const RobotDynamics& dyn);
  void OnTouchdown(double t_s, const RobotDynamics& dyn, bool missed);
  void PlanTargets(double t_s, const RobotDynamics& dyn, const WalkingInput& in, wbc::IdTargets* t);
  void FootTargets(double t_s, const RobotDynamics& dyn, wbc::IdTargets* t);
  void UpdatePlacement(double t_s, const RobotDynamics& dyn, const WalkingInput& in);
  void UpdateMiddle(double t_s, const RobotDynamics& dyn, const WalkingInput& in);
  void RetimeSwing(double t_s, double touchdown_s, const RobotDynamics& dyn, const WalkingInput& in);
  void SwingTarget(double t_s, wbc::FrameTarget* f) const;
  void ShiftQueue(double delta_s);
  double DoubleSupportOf(double step_time_s) const;

  WalkingConfig config_;
  wbc::IdParams id_params_;
  probe::Probe no_probe_;                   // before the first Start / Step
  const probe::Probe* probe_ = &no_probe_;  // the controller's, from the context of the tick
  bool configured_ = false;
  bool started_ = false;
  WalkMode mode_ = WalkMode::kStanding;
  std::uint64_t tick_ = 0;
  double dt_s_ = 1e-3;
  double com_height_m_ = 0.85;     // CoM height above the soles at Start
  double width_m_ = 0.22;
  double feet_yaw0_ = 0.0;          // mean heading of the feet at Start
  Mat3 pelvis_rot0_ = Mat3::Identity(), torso_rot0_ = Mat3::Identity();

  MotionCommand command_;
  MotionKind walk_kind_ = MotionKind::kNone;  // the walk in progress: velocity or footsteps
  bool stop_requested_ = false;
  double walked_distance_m_ = 0.0;   // walking-frame distance of the steps planned so far
  std::array<FootPose, 2> feet_{};   // the feet's last touchdown poses (estimate world)
  std::array<Mat3, 2> feet_rot_{{Mat3::Identity(), Mat3::Identity()}};
  std::array<wbc::FrameTarget, 2> foot_target_{};

  GaitStateMachine gait_;
  SwingTrajectory swing_;
  WalkPlanner planner_;
  StepQueue steps_;          // steps not yet touched down; [0] the current or next one
  StepQueue pending_steps_;  // the steps of the plan in flight
  bool awaiting_plan_ = false;     // a request of ours is in flight (its steps are pending)
  bool replanned_this_step_ = false;
  double end_touchdown_s_ = -1.0;  // actual touchdown time of the final step

  // Standing target: minimum jerk from (from_pos, velocity ignored) to the support centre.
  double stand_t0_s_ = 0.0;
  Vec3 stand_from_ = Vec3::Zero();
  double stable_since_s_ = -1.0;

  // Blend of the CoM target from the old plan to a new one (replan_from_estimate).
  Vec3 switch_pos_ = Vec3::Zero(), switch_vel_ = Vec3::Zero();
  double switch_t0_s_ = -1.0;
  // Eq. 4.3.
  Vec3 offset_ = Vec3::Zero();
  double offset_t0_s_ = 0.0;
  double alpha_ = 0.0;

  Vec2 placement_m_ = Vec2::Zero();  // foot placement feedback of the current swing (world xy)
  // Step timing: the swing's touchdown in the plan in force (the queue and the gait carry the
  // re-timed one), the placement already inside the re-planned swing and the start of the Eq. 5.4
  // blend of the rest (liftoff, or the last re-plan), the shape the swing was planned with.
  double plan_touchdown_s_ = 0.0;
  double liftoff_touchdown_s_ = 0.0;  // the swing's planned touchdown at its liftoff
  Vec2 swing_baked_m_ = Vec2::Zero();
  double blend_t0_s_ = 0.0;
  bool swing_stairs_ = false;
  bool retimed_this_swing_ = false;
  bool retime_replanned_this_swing_ = false;
  // Touchdowns so far, and at the request in flight: a plan published after a touchdown drops
  // the steps that have landed since its request.
  std::uint32_t touchdowns_ = 0;
  std::uint32_t pending_touchdowns_ = 0;
  bool touchdown_replan_due_ = false;  // a touchdown's replan (middle level) waits for the hand-off
  StepAdjuster adjuster_;             // the middle level (config_.middle)
  StepAdjusterOutput middle_out_;
  Vec3 com_target_ = Vec3::Zero();
  Vec3 com_vel_target_ = Vec3::Zero();
  Vec2 cop_target_ = Vec2::Zero();
  FootPose step_target_;
  FootSide last_step_side_ = FootSide::kLeft;
  WalkingStats stats_;
};

}  // namespace fw::walking
