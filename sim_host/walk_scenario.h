// walk_scenario.h: the `sim --scenario walk` run: the walking options applied to the controller
// configuration (planner, value function, the motion command the controller gives itself at the
// start of whole-body control), the walking log columns and the run's walking figures (from the
// plant's ground truth).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/controller/controller.h"
#include "firmware/walking/motion_command.h"
#include "sim_host/ode_world.h"
#include "sim_host/walk_options.h"

namespace fw::sim {

// Walking run figures (ground truth from the plant, in the controller's world frame).
struct WalkFigures {
  double distance_m = 0.0;           // pelvis travel in the ground plane, start to end
  double walk_start_t_s = -1.0, walk_end_t_s = -1.0;  // first liftoff, last touchdown
  double average_speed_mps = 0.0;    // forward (heading) distance / walking time
  std::uint32_t steps = 0;
  std::uint32_t pauses = 0, early = 0, late = 0, missed = 0;
  double max_placement_error_m = 0.0;  // |true sole - footstep target| at touchdown (xy)
  double com_tracking_rms_m = 0.0;     // estimated model CoM vs its target, while walking
  double com_tracking_max_m = 0.0;
  double estimator_drift_m = 0.0;      // |estimated - true pelvis| (xy) at the end
  std::uint64_t qp_failures = 0;
  bool fell = false;
  std::uint32_t commands_rejected = 0, saturated_values = 0;
  std::string command_message;       // what happened to the command (accepted / saturated / rejected)
};

// Drives a walk run: Init reads the footstep file; Configure applies the options to the
// configuration MakeControllerConfig made for variant walk=V; AfterTick (plant side) reports the
// command's outcome once and accumulates the figures.
class WalkScenario {
 public:
  bool Init(const WalkOptions& options, std::string* error);
  bool Configure(controller::ControllerConfig* config, std::string* error) const;
  // Records the frame offset between the plant and the controller's world (soles at start).
  void SetWorldOffset(const Vec2& soles_mid_world_m) { frame_offset_ = soles_mid_world_m; }
  // True when the options are a forward walk at --walk-speed alone: what variant walk=V (and so
  // a recording) describes.
  bool PlainForwardWalk() const;
  void AfterTick(const controller::Controller& c, const OdeWorld& world, int pelvis_link, const int sole_link[2],
                 double t_s);
  const WalkFigures& figures() const { return figures_; }

  static std::vector<std::string> LogColumns();
  // Values of LogColumns() for the last tick, appended to *row from index *k.
  static void PutLogValues(const controller::Controller& c, std::vector<double>* row, std::size_t* k);

 private:
  WalkOptions options_;
  walking::FootstepList footsteps_;
  void Report(const controller::Controller& c);
  bool reported_ = false;
  Vec2 frame_offset_ = Vec2::Zero();
  Vec2 pelvis_start_ = Vec2::Zero();
  bool have_start_ = false;
  std::uint32_t steps_seen_ = 0;
  double com_err_sq_sum_ = 0.0;
  std::uint64_t com_err_n_ = 0;
  WalkFigures figures_;
};

}  // namespace fw::sim
