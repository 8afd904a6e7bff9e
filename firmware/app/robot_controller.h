// robot_controller.h: the controller the robot runs, named once for fw-robot, the replay runner,
// the timing tools and the benchmark mode (the narrow controller-step seam of issue 8).
//
// RobotController is an fw::app::Controller around the top-level whole-body controller
// (firmware/controller: estimator -> behaviour -> ID QP -> joint law, hold posture at start-up
// and as fallback). A ControllerVariant picks what the simulation's scenarios pick (balance task,
// whole-body control on or off, force compensation, gravity); its text form is stored in tick
// recordings so that a replay configures the controller exactly as the recording run did.
// The controller's stage hook is turned into tick probe marks (firmware/probe/tick_probe.h):
//   estimator      kTickStart .. kEstimatorDone
//   model_terms    kEstimatorDone .. kModelDone        (whole-body ticks)
//   cost_assembly  kModelDone .. kAssemblyDone         (balance targets + ID QP assembly)
//   qp_solve       kAssemblyDone .. kSolveDone         (+ counter qp_iterations)
//   joint_law      kSolveDone .. kTickEnd              (joint law, mode logic, hand-over blend)
//   behaviour      kEstimatorDone .. kTickEnd          (hold-posture ticks: start-up, fallback)
#pragma once

#include <cstddef>

#include "firmware/app/robot_runtime.h"
#include "firmware/behaviour/standing_balance.h"
#include "firmware/controller/controller.h"
#include "hal/status.h"
#include "firmware/probe/tick_probe.h"

namespace fw::app {

struct ControllerVariant {
  behaviour::BalanceTask task = behaviour::BalanceTask::kStand;
  // false: the hold posture for ever (start-up mode; what fw-robot runs by default). true:
  // whole-body balance after the start-up hold.
  bool balance_enabled = false;
  bool force_compensation = true;  // CoM offset / external force compensation (thesis 3.7)
  double gravity_mps2 = 0.0;       // > 0: the estimator's gravity; 0: the default (9.81)
};

// Text form: space-separated key=value, any subset, e.g.
//   "task=stand balance=on fcomp=on gravity=9.81"
// keys: task (stand | shift_left | squat | stand_on_left), balance (on | off), fcomp (on | off),
// gravity (m/s^2, >= 0, written with as many digits as it takes to read back the same double).
// "" gives the defaults. kParseError for an unknown key or value.
Status ParseControllerVariant(const char* text, ControllerVariant* variant);
// Writes the text form (always NUL-terminated, truncated to n - 1 characters). false when it
// was truncated (e.g. a gravity of 17 significant digits does not fit a recording header's 64
// bytes together with the longest task name).
bool FormatControllerVariant(const ControllerVariant& variant, char* out, std::size_t n);

class RobotController;
// Configures `controller` with the variant stored in a tick recording's header (the defaults
// when the field is empty). kUnavailable / kParseError for an unreadable file or variant, else
// the status of Configure.
Status ConfigureFromRecording(const char* recording_path, RobotController* controller);

class RobotController final : public Controller {
 public:
  // Default configuration of every part for fw::RobotModel with the variant applied. Status of
  // MakeDefaultControllerConfig / Controller::Configure.
  Status Configure(const ControllerVariant& variant);
  Status Configure() { return Configure(ControllerVariant{}); }
  // t_ns = round(t_s * 1e9) (exact for every t_s = t_ns * 1e-9 below 2^53 ns). A non-finite
  // or out-of-range t_s steps at the previous tick's time and returns kInvalidInput (when the
  // step itself was ok).
  Status Step(const hal::SensorFrame& sensors, double t_s, hal::CommandFrame* out) override;
  void Reset() override { controller_.Reset(); }

  const controller::Controller& controller() const { return controller_; }
  const controller::ControllerConfig& config() const { return config_; }
  const ControllerVariant& variant() const { return variant_; }

  // Iteration caps of the iterative methods inside the tick (for the cap tests): the whole-body
  // QP's active-set changes. Takes effect at the next Configure.
  void set_max_qp_iterations(int cap) { max_qp_iterations_ = cap; }

 private:
  static void OnStage(void* self, controller::ControllerStage stage);
  void Mark(probe::Component next);

  controller::ControllerConfig config_;
  controller::Controller controller_;
  ControllerVariant variant_;
  int max_qp_iterations_ = -1;  // < 0: the default of wbc::IdParams
  hal::TimeNs last_t_ns_ = 0;
  probe::Component open_ = probe::Component::kCount;  // the mark open inside Step
};

}  // namespace fw::app
