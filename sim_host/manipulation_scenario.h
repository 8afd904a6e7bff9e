// manipulation_scenario.h: the manipulation scenarios of the simulation (reach, keyframes,
// wall_press; thesis 4.3): the wall, the commands the operator would send (issued to the
// controller's manipulation behaviour between ticks), ground-truth figures (palm positions, the
// smallest self-collision distance of the plant's configuration, the press force), the log
// columns and the summary lines.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "firmware/controller/controller.h"
#include "firmware/ik/capsule_geometry.h"
#include "firmware/model/robot.h"
#include "sim_host/ode_world.h"
#include "sim_host/robot_description.h"
#include "sim_host/sim_options.h"

namespace fw::sim {

struct ManipulationRunStats {
  bool commanded = false;
  double command_t_s = -1.0;
  Vec3 goal_m = Vec3::Zero();                 // the commanded palm goal (reach, wall_press approach)
  double final_hand_error_m = 0.0;            // ground-truth palm to goal at the end (reach)
  double final_ik_hand_error_m = 0.0;         // IK palm to goal at the end
  double final_ik_shortfall_m = 0.0;          // IK palm to the IK's own target at the end: > 3 mm
                                              // means the goal is outside the IK's workspace
  double min_pair_distance_plant_m = 1e9;     // smallest checked capsule pair, plant configuration
  double min_pair_distance_ik_m = 1e9;        // the same on the IK's state
  std::string min_pair_plant;                 // the pair's capsule names
  bool fall_prevention_triggered = false;
  double fall_prevention_t_s = -1.0;
  double min_ccp_distance_m = 1e9;            // smallest signed CCP distance to the support hull
  int keyframes = 0;                          // frames played
  double keyframe_duration_s = 0.0;           // their total duration (momentum bound)
  double keyframe_final_joint_error_rad = 0.0;  // plant joints vs the last frame, max abs
  // wall_press: the hand-wall normal force (ground truth, ODE contact) over the last 2 s.
  double press_mean_N = 0.0, press_min_N = 0.0, press_max_N = 0.0;
  int press_samples = 0;
  std::uint32_t refused_commands = 0;
  std::int64_t ik_failure_ticks = 0;
};

class ManipulationScenario {
 public:
  // Reads the key-frame file (errors FILE:LINE), adds the wall for wall_press. false with *error.
  bool Init(const SimOptions& options, const RobotDescription& robot, OdeWorld* world, std::string* error);
  // Between cycles: the scenario's commands, once whole-body control runs. t_s: the controller
  // time of the next cycle (what the commands are stamped with); t_sim_s: simulation time (the
  // --nudge times).
  void Command(controller::Controller* controller, double t_s, double t_sim_s);
  // After a plant step: ground truth. q_true: the plant's configuration in the firmware model's
  // convention.
  void Observe(const OdeWorld& world, const Vec<RobotModel::kNq>& q_true, const controller::Controller& controller,
               double t_s, double duration_s);
  void AppendColumns(std::vector<std::string>* columns) const;
  void PutColumns(std::vector<double>* row, std::size_t* k) const;
  // Summary lines (each starting with two spaces, ending with a newline).
  std::string Summary() const;
  const ManipulationRunStats& stats() const { return stats_; }

 private:
  void FillLogValues(const controller::Controller& controller);

  SimOptions options_;
  std::vector<std::vector<double>> frames_;
  std::array<int, 2> palm_link_{{-1, -1}};
  int hand_link_ = -1;                 // the commanded hand's link (contact force)
  ik::CapsulePairs pairs_;
  bool approach_sent_ = false, press_sent_ = false;
  double approach_done_t_s_ = -1.0;
  std::size_t next_nudge_ = 0;
  ManipulationRunStats stats_;
  // Last observed values for the log.
  std::array<Vec3, 2> palm_{{Vec3::Zero(), Vec3::Zero()}};
  double pair_plant_ = 0.0, pair_ik_ = 0.0, press_N_ = 0.0;
  double press_sum_ = 0.0;
  std::array<double, 24> log_values_{};
  RobotDynamics dyn_;
};

}  // namespace fw::sim
