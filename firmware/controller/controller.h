// controller.h: the top-level controller, the one tick of the robot, the vcan bench, the
// simulation and replay: one call per tick turns a SensorFrame into a CommandFrame (DESIGN.md
// section 2): estimator -> behaviour -> whole-body ID QP -> joint servo law (Eq. 3.46 with
// Eq. 4.1), with the hold posture as start-up mode and fallback.
//
//   static fw::controller::Controller controller;        // ~1 MB of static state, no heap
//   fw::controller::ControllerConfig config;
//   MakeControllerConfig(variant, &config);              // controller_variant.h
//   controller.Configure(config);
//   every tick: status = controller.Step(sensors, t_ns, &commands);
//
// Whole-body behaviours (stand, walk, manipulate) implement behaviour::WholeBodyBehaviour; the
// controller holds one instance of each and runs the active one (ControllerConfig::behaviour).
// The walking behaviour takes motion commands through SetMotionCommand (or
// ControllerConfig::walk_command at the start of whole-body control); its planner is the slower
// task the loop runs after each tick (RunPlannerWork). The manipulation behaviour's commands
// (hand targets, key frames) go to manipulation() between ticks. Its probe (probe()) marks every stage of the tick when a
// sink is set: tick, estimator, then model_terms, behaviour, cost_assembly, qp_solve, joint_law in
// whole-body ticks or behaviour (the hold posture) in start-up and fallback ticks.
//
// A pure function of its inputs and its own state: it reads no clock and touches no device.
// Modes: kStartup (hold posture ramps to the standing posture and holds) -> kHandover (once the
// hold has lasted startup_hold_s and the estimate is valid with both feet in contact: the
// commands blend from the hold posture's to the whole-body controller's over handover_s) ->
// kBalance (whole-body control) -> kFallback (hold posture from the measured posture, entered
// when the ID QP has failed more than max_qp_failure_ticks ticks in a row, or the estimate has
// been invalid for more than max_estimator_invalid_ticks; left only by Configure/Reset). While
// the QP fails for fewer ticks the ID keeps its previous torques. kStopped (damping: zero
// stiffness, the hold posture's damping, no torque; entered from whole-body control when the
// fall detector (fall_detector.h) confirms a fall; left only by Configure/Reset): the robot
// runtime sees it and trips its safety monitor, which latches the damping too.
#pragma once

#include <cstdint>

#include "firmware/behaviour/behaviour.h"
#include "firmware/behaviour/hold_posture.h"
#include "firmware/behaviour/standing_balance.h"
#include "firmware/controller/fall_detector.h"
#include "firmware/controller/joint_stage.h"
#include "firmware/estimation/delay_predictor.h"
#include "firmware/estimation/model_error_force.h"
#include "firmware/estimation/state_estimator.h"
#include "firmware/manipulation/manipulation.h"
#include "firmware/model/robot.h"
#include "firmware/probe/tick_probe.h"
#include "firmware/walking/recovery_step.h"
#include "firmware/walking/walking_behaviour.h"
#include "firmware/wbc/inverse_dynamics.h"
#include "hal/command_frame.h"
#include "hal/sensor_frame.h"
#include "hal/status.h"
#include "hal/time.h"

namespace fw::controller {

// The whole-body behaviours the controller holds (the behaviour slot).
// kWalk: walking (firmware/walking: footsteps -> DDP CoM plan -> ID); kManipulate: the
// manipulation controller of thesis 4.3 (firmware/manipulation: IK -> ID).
enum class BehaviourKind : std::uint8_t { kStand = 0, kWalk, kManipulate };
const char* BehaviourKindName(BehaviourKind kind);

struct ControllerConfig {
  estimation::EstimatorConfig estimator;
  wbc::IdParams id;
  behaviour::HoldPostureConfig hold;
  behaviour::BalanceConfig balance;
  JointStageConfig joint;
  FallDetectorConfig fall;
  manipulation::ManipulationConfig manipulation;  // BehaviourKind::kManipulate
  BehaviourKind behaviour = BehaviourKind::kStand;  // active after the hand-over
  walking::WalkingConfig walking;   // BehaviourKind::kWalk
  // kWalk: a command given to the walking behaviour in the first tick of whole-body control
  // (after the hand-over) at or after walk_command_t_s; kind kNone: none.
  walking::MotionCommand walk_command;
  double walk_command_t_s = 0.0;
  bool balance_enabled = true;      // false: stay in the hold posture (start-up mode) for ever
  double startup_hold_s = 0.5;      // hold after the posture ramp before handing over, s
  double handover_s = 0.3;          // command blend from hold posture to whole-body control, s
  int max_qp_failure_ticks = 3;     // consecutive QP failures tolerated (previous torques kept)
  int max_estimator_invalid_ticks = 20;
  // CoM modelling-error compensation (thesis 3.7): F_err in h' (Eq. 3.45) and the CoM target
  // offset by -x_err; both ramp in over comp_ramp_s once the estimate is valid.
  bool force_compensation = true;
  bool offset_com_target = true;
  double comp_ramp_s = 1.0;
  // Generalised modelling-error force (thesis 6.2.3, Eq. 6.4; estimation/model_error_force.h):
  // when enabled it is estimated in every whole-body tick and added to h in the ID QP
  // (IdTargets::h_offset), ramped in over comp_ramp_s from model_error_start_s (s, controller
  // time) or from when the estimate turns healthy, whichever is later; an unhealthy estimate is
  // not applied (the ramp restarts). Off by default: with force_compensation on, the 3.7 force
  // explains part of the same error (use one of the two).
  bool model_error_compensation = false;
  double model_error_start_s = 0.0;
  estimation::ModelErrorForceConfig model_error;
  // Fixed-delay compensation (thesis 6.2.4; estimation/delay_predictor.h): when enabled, the
  // behaviour, the ID QP and the joint stage of every whole-body tick use the estimate
  // forward-simulated delay.delay_ticks ticks with the commands sent in the ticks before (every
  // command sent is recorded); a failed prediction uses the estimate as it is (counted in
  // delay_predictor().stats().fallbacks). Off: the estimate as it is (what it was before).
  bool delay_compensation = false;
  estimation::DelayPredictorConfig delay;
  // Recovery steps while standing (issue 15 item 4; recovery_handover.cc): with
  // behaviour kStand and recovery.enabled, the standing balance hands over to the walking
  // behaviour (configured from `walking`) when the capture point trigger fires, and takes the
  // robot back once the steps are done. Off by default.
  walking::RecoveryConfig recovery;
};

// Turns recovery steps on: recovery.enabled, and the walking configuration they run with
// (foot placement QP on, a short first transfer, the planner as the slower task).
void ApplyRecoveryConfig(ControllerConfig* config);

// What the recovery hand-over did (ControllerConfig::recovery).
struct RecoveryStats {
  std::uint32_t triggers = 0;       // the trigger fired while standing
  std::uint32_t started = 0;        // recovery step sequences handed to the walking behaviour
  std::uint32_t failures = 0;       // triggers that could not start (last_status says why)
  std::uint32_t completed = 0;      // hand-backs to the standing balance
  std::uint32_t steps_planned = 0;  // footsteps of all started sequences
  Status last_status = Status::kOk;
  double last_trigger_t_s = -1.0;
  double max_excursion_m = -1.0;    // largest trigger excursion seen while armed (m)
  Vec2 last_capture_xy_m = Vec2::Zero();     // capture point at the last trigger (world)
  Vec2 last_first_step_xy_m = Vec2::Zero();  // first footstep of the last started sequence
};

// Defaults of every part for fw::RobotModel and the given balance task.
Status MakeDefaultControllerConfig(behaviour::BalanceTask task, ControllerConfig* config);

enum class ControllerMode : std::uint8_t { kUnconfigured = 0, kStartup, kHandover, kBalance, kFallback, kStopped };
const char* ControllerModeName(ControllerMode mode);

enum class FallbackReason : std::uint8_t { kNone = 0, kQpFailure, kEstimatorInvalid };

struct ControllerStats {
  std::uint64_t ticks = 0;
  std::uint64_t wbc_ticks = 0;             // ticks the whole-body QP ran
  std::uint64_t qp_failure_ticks = 0;      // of those, ticks whose QP did not return kOk
  int max_consecutive_qp_failures = 0;
  std::uint64_t estimator_invalid_ticks = 0;
  std::uint32_t fallbacks = 0;             // entries into kFallback
  FallbackReason fallback_reason = FallbackReason::kNone;
  double handover_t_s = -1.0;              // time kHandover began
  double fallback_t_s = -1.0;              // time kFallback began
  FallReason stop_reason = FallReason::kNone;  // why kStopped was entered
  double stop_t_s = -1.0;                  // time kStopped began
  // Time a foot F/T fault (estimator kFlagFootInvalid: missing, non-finite or frozen) for more
  // than max_estimator_invalid_ticks stopped the walk (-1: never): it finishes its step and its
  // closing step and stands; walk commands are refused until Reset.
  double foot_sensor_stop_t_s = -1.0;
  Status last_qp_status = Status::kNotReady;
};

class Controller {
 public:
  Controller() = default;

  // Validates and installs the configuration of every part, then Reset(). kOk, or the first
  // failing part's status (the controller is then unconfigured: Step disables the motors).
  Status Configure(const ControllerConfig& config);
  // Back to kStartup with the same configuration.
  void Reset();

  // One tick at controller time t_ns. Always writes a complete command frame to *out.
  // Returns kOk, kInvalidInput (null out: nothing written), kNotReady (unconfigured: motors
  // disabled), or the status of the active mode's part when it was not ok (hold posture
  // status in kStartup/kFallback, the QP status in kHandover/kBalance).
  Status Step(const hal::SensorFrame& sensors, hal::TimeNs t_ns, hal::CommandFrame* out);

  // Motion command for the walking behaviour (BehaviourKind::kWalk), validated at once: the
  // statuses of WalkingBehaviour::SetCommand; kNotReady before whole-body control or without
  // walking (*check says the same).
  Status SetMotionCommand(const walking::MotionCommand& command, walking::CommandCheck* check);
  // The result of ControllerConfig::walk_command: sent() once it was given (status in check).
  struct WalkCommandResult {
    bool sent = false;
    double t_s = -1.0;
    walking::CommandCheck check;
  };
  const WalkCommandResult& walk_command_result() const { return walk_command_result_; }
  // The walking planner's slower task (DESIGN.md section 2): with the deferred hand-off
  // (walking.handoff.synchronous false, what MakeControllerConfig sets) a replan requested
  // inside Step is solved here, after the tick: by the robot runtime after each cycle's send
  // (robot, vcan bench, simulation) and by the replay loop after each Step, so that runs repeat
  // bit for bit (its result is used L ticks after the request either way). True when it solved
  // something; marks probe::Component::kPlanner on probe().
  bool PlannerWorkPending() const;
  bool RunPlannerWork();

  // The probe of this controller's stages (set a sink on it to measure; off by default).
  probe::Probe& probe() { return probe_; }

  ControllerMode mode() const { return mode_; }
  const ControllerStats& stats() const { return stats_; }
  const FallDetector& fall_detector() const { return fall_; }
  const estimation::EstimatorOutput& estimate() const { return est_; }
  const wbc::IdOutput& id_output() const { return id_out_; }
  const wbc::IdTargets& targets() const { return targets_; }
  const wbc::InverseDynamicsQp& id() const { return id_; }
  const behaviour::StandingBalance& balance() const { return balance_; }
  // The manipulation behaviour (BehaviourKind::kManipulate): its commands are accepted once the
  // hand-over has started it (kNotReady before).
  manipulation::ManipulationBehaviour& manipulation() { return manipulate_; }
  const manipulation::ManipulationBehaviour& manipulation() const { return manipulate_; }
  const walking::WalkingBehaviour& walking() const { return walking_; }
  const RecoveryStats& recovery_stats() const { return recovery_stats_; }
  // True while recovery steps run (the walking behaviour holds the slot of a standing config).
  bool recovering() const { return config_.behaviour == BehaviourKind::kStand && active_ == &walking_; }
  // The whole-body behaviour that runs after the hand-over.
  const behaviour::WholeBodyBehaviour& active_behaviour() const { return *active_; }
  const behaviour::HoldPosture& hold() const { return hold_; }
  const RobotDynamics& dynamics() const { return dyn_; }
  const ControllerConfig& config() const { return config_; }
  // The compensation actually applied in the last whole-body tick (after the ramp).
  const Vec3& applied_force_N() const { return applied_force_; }
  const Vec3& applied_com_offset_m() const { return applied_offset_; }
  // The Eq. 6.4 estimator (runs in whole-body ticks when model_error_compensation is on) and
  // the generalised force the last whole-body tick added to h (after the ramp).
  const estimation::ModelErrorForceEstimator& model_error() const { return model_error_; }
  const wbc::TangentVec& applied_h_offset() const { return applied_h_offset_; }
  // The fixed-delay predictor (its counters) and the estimate the last whole-body tick
  // controlled with (the prediction with delay_compensation, else estimate()).
  const estimation::DelayPredictor& delay_predictor() const { return delay_; }
  const estimation::EstimatorOutput& control_estimate() const { return *control_est_; }

 private:
  behaviour::BehaviourContext Context(double t_s) const { return {dyn_, *control_est_, t_s, probe_}; }
  Status BeginHandover(const hal::SensorFrame& sensors, double t_s);
  void ApplyCompensation(double t_s);
  void ApplyModelErrorCompensation(const hal::SensorFrame& sensors, double t_s);
  Status WholeBodyTick(const hal::SensorFrame& sensors, double t_s);
  void SelectBehaviour(double t_s);  // the behaviour hand-overs of whole-body control (recovery)
  bool walking_configured() const { return config_.behaviour == BehaviourKind::kWalk || config_.recovery.enabled; }
  Status ModeTick(const hal::SensorFrame& sensors, double t_s, hal::CommandFrame* out);
  void EnterFallback(FallbackReason reason, double t_s);
  void StopWalkingOnFootSensorFault(double t_s);
  void StopCommand(hal::CommandFrame* out) const;

  ControllerConfig config_;
  bool configured_ = false;
  ControllerMode mode_ = ControllerMode::kUnconfigured;
  ControllerStats stats_;
  double holding_since_s_ = -1.0;
  double comp_valid_since_s_ = -1.0;
  double model_error_since_s_ = -1.0;
  int estimator_invalid_run_ = 0;
  int foot_invalid_run_ = 0;  // ticks in a row with a foot F/T unusable (estimator kFlagFootInvalid)

  estimation::StateEstimator estimator_;
  estimation::EstimatorOutput est_;
  RobotDynamics dyn_;
  behaviour::HoldPosture hold_;
  behaviour::StandingBalance balance_;
  manipulation::ManipulationBehaviour manipulate_;
  walking::WalkingBehaviour walking_;
  behaviour::WholeBodyBehaviour* active_ = &balance_;
  WalkCommandResult walk_command_result_;
  RecoveryStats recovery_stats_;
  double recovery_armed_s_ = 0.0;  // no trigger before this controller time
  double recovery_fire_since_s_ = -1.0;  // the trigger has fired in every tick since (-1: not firing)
  wbc::InverseDynamicsQp id_;
  wbc::IdTargets targets_;
  wbc::IdOutput id_out_;
  JointStage joint_stage_;
  FallDetector fall_;
  hal::CommandFrame hold_cmd_;
  hal::CommandFrame wbc_cmd_;
  Vec3 applied_force_ = Vec3::Zero();
  Vec3 applied_offset_ = Vec3::Zero();
  estimation::ModelErrorForceEstimator model_error_;
  wbc::TangentVec applied_h_offset_ = wbc::TangentVec::Zero();
  estimation::DelayPredictor delay_;
  estimation::EstimatorOutput predicted_est_;
  const estimation::EstimatorOutput* control_est_ = &est_;  // est_ or predicted_est_
  probe::Probe probe_;
};

}  // namespace fw::controller
