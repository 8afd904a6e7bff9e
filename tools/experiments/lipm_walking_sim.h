// lipm_walking_sim.h: reduced-model walking simulation of thesis 5.2.2 and 6.1.1: an exact LIPM
// plant, the stepping controller at 500 Hz, the DDP LIPM plan replanned at every touchdown.
#pragma once

#include <memory>
#include <vector>

#include "hal/status.h"
#include "firmware/middle/stepping_controller.h"
#include "firmware/planner/com_planner.h"

namespace experiments {

// Which gait: walking forward in x (6.1.1: 1.2 m/s, 0.6 m steps) or stepping in place laterally
// (5.2.2 / 6.1.1: feet 0.34 m apart). Each experiment is one-dimensional like the thesis': the
// other axis stays at rest and its cost terms vanish.
enum class Gait { kForwardX, kInPlaceY };

struct WalkingConfig {
  Gait gait = Gait::kInPlaceY;
  double cycle_s = 0.5;           // nominal step duration (5.2.3, 6.1.1)
  double forward_step_m = 0.6;    // kForwardX
  double lateral_step_m = 0.34;   // kInPlaceY
  double com_height_m = 0.88;
  double sim_dt_s = 0.002;        // 6.1.1
  int plan_steps = 5;             // footsteps per DDP replan (current stance + 4)
  fw::middle::SteppingConfig stepping{};
};

// One touchdown.
struct StepRecord {
  double time_s = 0.0;
  fw::Vec2 foot_xy_m = fw::Vec2::Zero();  // new stance foot
  fw::Vec4 com = fw::Vec4::Zero();        // CoM at touchdown
  fw::Vec2 offset_m = fw::Vec2::Zero();   // new foot minus previous stance foot
  double duration_s = 0.0;                // time since the previous touchdown
  fw::planner::FootSide side = fw::planner::FootSide::kLeft;  // side of the new stance foot
};

// One controller tick (for plots).
struct TickRecord {
  double t_s;
  fw::Vec4 com;
  fw::Vec2 cop;
  fw::Vec2 stance;
  fw::Vec2 next_foot;
  double time_to_touchdown_s;
  bool cop_saturated;
};

class LipmWalkingSim {
 public:
  explicit LipmWalkingSim(const WalkingConfig& config);
  LipmWalkingSim(const LipmWalkingSim& other);
  LipmWalkingSim& operator=(const LipmWalkingSim&) = delete;

  // Starts at t = 0 with the left foot as stance (at y = +lateral/2 for kInPlaceY, at the
  // origin for kForwardX) from the given CoM state; plans the first DDP trajectory.
  fw::Status Start(const fw::Vec4& com);
  // Advances one sim step (control, touchdown when due, LIPM propagation).
  fw::Status Tick();
  // Runs until time t_end_s; stops early on failure. Returns the first non-ok status.
  fw::Status RunUntil(double t_end_s);
  // Instantaneous CoM velocity change [m/s] (the thesis' perturbation).
  void Push(const fw::Vec2& dv_mps) { com_.tail<2>() += dv_mps; }

  // Fallen: CoM more than 1 m from the stance foot, or a non-finite state.
  bool Fallen() const;
  double time_s() const { return t_s_; }
  const fw::Vec4& com() const { return com_; }
  const fw::planner::Footstep& stance() const { return stance_; }
  const std::vector<StepRecord>& steps() const { return steps_; }
  std::vector<TickRecord>& ticks() { return ticks_; }
  void set_log_ticks(bool on) { log_ticks_ = on; }
  int controller_failures() const { return controller_failures_; }
  const WalkingConfig& config() const { return config_; }

 private:
  fw::Status Replan();
  fw::Vec2 NominalNext(const fw::planner::Footstep& from, int k) const;

  WalkingConfig config_;
  double omega_ = 0.0;
  double t_s_ = 0.0;
  fw::Vec4 com_ = fw::Vec4::Zero();
  fw::planner::Footstep stance_{};
  std::unique_ptr<fw::planner::LipmPlanner> planner_;
  std::unique_ptr<fw::planner::LipmPlanner::Plan> plan_;
  std::unique_ptr<fw::middle::SteppingController> controller_;
  std::vector<StepRecord> steps_;
  std::vector<TickRecord> ticks_;
  bool log_ticks_ = false;
  int controller_failures_ = 0;
};

// Touchdown "shape" of a step for convergence tests: CoM relative to the old stance foot and its
// velocity at touchdown, the step offset and duration, mirrored for right stance in kInPlaceY
// so that the periodic gait has one value.
struct StepShape {
  fw::Vec4 rel_com = fw::Vec4::Zero();
  fw::Vec2 offset = fw::Vec2::Zero();
  double duration_s = 0.0;
};
StepShape ShapeOf(const std::vector<StepRecord>& steps, std::size_t i, Gait gait);
// True when two shapes agree within 1 cm, 2 cm/s and 10 ms.
bool ShapesClose(const StepShape& a, const StepShape& b);

}  // namespace experiments
