// controller.h: the top-level controller: one call per tick turns a SensorFrame into a
// CommandFrame (DESIGN.md section 2): estimator -> behaviour -> whole-body ID QP -> joint servo
// law (Eq. 3.46 with Eq. 4.1),
// with the hold posture as start-up mode and fallback.
//
//   static fw::controller::Controller controller;        // ~1 MB of static state, no heap
//   fw::controller::ControllerConfig config;
//   fw::controller::MakeDefaultControllerConfig(behaviour::BalanceTask::kStand, &config);
//   controller.Configure(config);
//   every tick: controller.Step(sensors, t_ns, commands);
//
// A pure function of its inputs and its own state: it reads no clock and touches no device.
// Modes: kStartup (hold posture ramps to the standing posture and holds) -> kHandover (once the
// hold has lasted startup_hold_s and the estimate is valid with both feet in contact: the
// commands blend from the hold posture's to the whole-body controller's over handover_s) ->
// kBalance (whole-body control) -> kFallback (hold posture from the measured posture, entered
// when the ID QP has failed more than max_qp_failure_ticks ticks in a row, or the estimate has
// been invalid for more than max_estimator_invalid_ticks; left only by Configure/Reset). While
// the QP fails for fewer ticks the ID keeps its previous torques.
#pragma once

#include <cstdint>

#include "firmware/behaviour/hold_posture.h"
#include "firmware/behaviour/standing_balance.h"
#include "firmware/controller/joint_stage.h"
#include "firmware/core/status.h"
#include "firmware/estimation/state_estimator.h"
#include "firmware/model/robot.h"
#include "firmware/walking/walking_behaviour.h"
#include "firmware/wbc/inverse_dynamics.h"
#include "hal/command_frame.h"
#include "hal/sensor_frame.h"
#include "hal/time.h"

namespace fw::controller {

struct ControllerConfig {
  estimation::EstimatorConfig estimator;
  wbc::IdParams id;
  behaviour::HoldPostureConfig hold;
  behaviour::BalanceConfig balance;
  JointStageConfig joint;
  bool balance_enabled = true;      // false: stay in the hold posture (start-up mode) for ever
  // true: the walking behaviour (firmware/walking/) instead of the standing balance script;
  // motion commands arrive through SetMotionCommand.
  bool walking_enabled = false;
  walking::WalkingConfig walking;
  double startup_hold_s = 0.5;      // hold after the posture ramp before handing over, s
  double handover_s = 0.3;          // command blend from hold posture to whole-body control, s
  int max_qp_failure_ticks = 3;     // consecutive QP failures tolerated (previous torques kept)
  int max_estimator_invalid_ticks = 20;
  // CoM modelling-error compensation (thesis 3.7): F_err in h' (Eq. 3.45) and the CoM target
  // offset by -x_err; both ramp in over comp_ramp_s once the estimate is valid.
  bool force_compensation = true;
  bool offset_com_target = true;
  double comp_ramp_s = 1.0;
};

// Defaults of every part for fw::RobotModel and the given balance task.
Status MakeDefaultControllerConfig(behaviour::BalanceTask task, ControllerConfig* config);

enum class ControllerMode : std::uint8_t { kUnconfigured = 0, kStartup, kHandover, kBalance, kFallback };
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
  Status last_qp_status = Status::kNotReady;
};

// Points of a tick at which the stage hook (if set) is called: for benchmarks, which read a
// clock there. The hook must not touch the controller.
enum class ControllerStage : std::uint8_t {
  kTickStart = 0, kEstimatorDone, kModelDone, kAssemblyDone, kSolveDone, kTickEnd,
};
using StageHook = void (*)(void* context, ControllerStage stage);

class Controller {
 public:
  Controller() = default;

  // Validates and installs the configuration of every part, then Reset(). kOk, or the first
  // failing part's status (the controller is then unconfigured: Step disables the motors).
  Status Configure(const ControllerConfig& config);
  // Back to kStartup with the same configuration.
  void Reset();

  // One tick at time t_ns. Always writes a complete command frame. Returns kOk, kNotReady
  // (unconfigured: motors disabled), or the status of the active mode's part when it was not
  // ok (hold posture status in kStartup/kFallback, the QP status in kHandover/kBalance).
  Status Step(const hal::SensorFrame& sensors, hal::TimeNs t_ns, hal::CommandFrame& out);

  // Motion command for the walking behaviour (walking_enabled): validated at once; statuses of
  // WalkingBehaviour::SetCommand, kNotReady before the whole-body hand-over or without walking.
  Status SetMotionCommand(const walking::MotionCommand& command, walking::CommandCheck* check);
  // The walking planner's slower task (DESIGN.md section 2): with a deferred hand-off
  // (walking.handoff.synchronous = false) a replan requested inside Step waits until this is
  // called, outside the tick: by the simulation and the replay after each Step (bit for bit the
  // synchronous result), by a second thread on the robot. True when it solved something.
  bool PlannerWorkPending() const;
  bool RunPlannerWork();

  void SetStageHook(StageHook hook, void* context) {
    hook_ = hook;
    hook_context_ = context;
  }

  ControllerMode mode() const { return mode_; }
  const ControllerStats& stats() const { return stats_; }
  const estimation::EstimatorOutput& estimate() const { return est_; }
  const wbc::IdOutput& id_output() const { return id_out_; }
  const wbc::IdTargets& targets() const { return targets_; }
  const wbc::InverseDynamicsQp& id() const { return id_; }
  const behaviour::StandingBalance& balance() const { return balance_; }
  const behaviour::HoldPosture& hold() const { return hold_; }
  const walking::WalkingBehaviour& walking() const { return walking_; }
  const RobotDynamics& dynamics() const { return dyn_; }
  const ControllerConfig& config() const { return config_; }
  // The compensation actually applied in the last whole-body tick (after the ramp).
  const Vec3& applied_force_N() const { return applied_force_; }
  const Vec3& applied_com_offset_m() const { return applied_offset_; }

 private:
  void Hook(ControllerStage s) const {
    if (hook_ != nullptr) hook_(hook_context_, s);
  }
  void BeginHandover(const hal::SensorFrame& sensors, double t_s);
  Status WholeBodyTick(double t_s);
  void EnterFallback(FallbackReason reason, double t_s);

  ControllerConfig config_;
  bool configured_ = false;
  ControllerMode mode_ = ControllerMode::kUnconfigured;
  ControllerStats stats_;
  double holding_since_s_ = -1.0;
  double comp_valid_since_s_ = -1.0;
  int estimator_invalid_run_ = 0;

  estimation::StateEstimator estimator_;
  estimation::EstimatorOutput est_;
  RobotDynamics dyn_;
  behaviour::HoldPosture hold_;
  behaviour::StandingBalance balance_;
  walking::WalkingBehaviour walking_;
  wbc::InverseDynamicsQp id_;
  wbc::IdTargets targets_;
  wbc::IdOutput id_out_;
  JointStage joint_stage_;
  hal::CommandFrame hold_cmd_;
  hal::CommandFrame wbc_cmd_;
  Vec3 applied_force_ = Vec3::Zero();
  Vec3 applied_offset_ = Vec3::Zero();

  StageHook hook_ = nullptr;
  void* hook_context_ = nullptr;
};

}  // namespace fw::controller
