// lockstep_runner.h: the host composition root: firmware behaviour + drivers over the in-memory
// CAN network, simulated devices, the ODE plant, the stepped clock, stats and the CSV log,
// advanced one control tick at a time.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "drivers/robot_io.h"
#include "firmware/app/tick_record.h"
#include "firmware/behaviour/hold_posture.h"
#include "firmware/controller/controller.h"
#include "hal/sim/sim_can_network.h"
#include "hal/sim/stepped_clock.h"
#include "sim_host/csv_log.h"
#include "sim_host/device_models.h"
#include "sim_host/ode_world.h"
#include "sim_host/robot_description.h"
#include "sim_host/sim_options.h"
#include "sim_host/walk_scenario.h"

namespace fw::sim {

// Figures of a run so far (ground truth from the plant).
struct RunStats {
  std::int64_t ticks = 0;
  double pelvis_z_start_m = 0.0, pelvis_z_min_m = 0.0, pelvis_z_max_m = 0.0;
  double max_pelvis_dev_m = 0.0;   // max |z - z_start|
  std::int64_t limit_hit_ticks = 0;  // ticks with a joint within kLimitMargin_rad of a limit
  std::string first_limit_joint;
  double first_limit_t_s = -1.0;
  std::int64_t stale_joint_samples = 0;  // sum over ticks of stale joints seen by the firmware
  std::int64_t controller_errors = 0;    // ticks whose behaviour or bus status was not ok
  Vec3 push_impulse_Ns = Vec3::Zero();   // sum of F * applied time over all pushes
  std::array<double, hal::kMaxBuses> bus_load{};  // worst-case busy time / elapsed
  std::size_t num_buses = 0;
};

class LockstepRunner {
 public:
  // A joint counts as at its limit when it is within this of it (rad or m).
  static constexpr double kLimitMargin_rad = 0.005;

  LockstepRunner();
  ~LockstepRunner();

  // Loads the robot, builds the world and terrain, wires buses, devices and firmware, places the
  // robot in the nominal posture with its soles on z = 0, opens the log and writes row t = 0.
  // false with *error on any failure.
  bool Init(const SimOptions& options, std::string* error);
  // One control tick: firmware Receive/Step/Send, devices read commands, physics substeps,
  // clock advance, replies and sensor frames, stats and log. Tick() = FirmwareStep() +
  // PlantStep() (tests measure the firmware half alone).
  void Tick();
  void FirmwareStep();
  void PlantStep();
  bool finished() const { return tick_ >= total_ticks_; }
  // Closes the log; false when writing it failed.
  bool Finish(std::string* error);

  double time_s() const { return static_cast<double>(clock_.Now()) * 1e-9; }
  double duration_s() const { return static_cast<double>(total_ticks_) * dt_s_; }
  const RunStats& stats() const { return stats_; }
  const OdeWorld& world() const { return *world_; }
  const RobotDescription& robot() const { return robot_; }
  const behaviour::HoldPosture& behaviour() const { return controller_->hold(); }
  // The firmware's top-level controller (hold posture only unless the scenario is a balance one).
  const controller::Controller& controller() const { return *controller_; }
  // For tests and scenarios that send motion commands between ticks.
  controller::Controller& mutable_controller() { return *controller_; }
  // Installs the controller's stage hook (benchmarks time the stages of a tick with it).
  void SetControllerStageHook(controller::StageHook hook, void* context) { controller_->SetStageHook(hook, context); }
  const hal::SensorFrame& last_sensors() const { return sensors_; }
  const hal::CommandFrame& last_commands() const { return commands_; }
  // Firmware joint i -> plant (description) joint index.
  int plant_joint(std::size_t i) const { return fw_to_plant_[i]; }
  std::size_t num_joints() const { return joint_names_.size(); }
  const drivers::RobotIo& io() const { return *io_; }
  const std::vector<ActuatorModel>& actuators() const { return actuators_; }
  // The walking run (scenario walk), else nullptr.
  const WalkScenario* walk() const { return walk_.get(); }

 private:
  void ApplyPushes(double t_start_s, double h);
  bool OpenRecording(std::string* error);
  void UpdateStats();
  void LogRow();
  std::vector<std::string> LogColumns() const;
  void AppendControllerColumns(std::vector<std::string>* columns) const;
  void PutControllerColumns(std::size_t* k);

  SimOptions options_;
  RobotDescription robot_;
  std::unique_ptr<OdeWorld> world_;
  hal::sim::SteppedClock clock_;
  std::unique_ptr<hal::sim::SimCanNetwork> network_;
  std::unique_ptr<drivers::RobotIo> io_;
  std::unique_ptr<controller::Controller> controller_;  // large: on the heap (host side)
  std::unique_ptr<WalkScenario> walk_;                   // scenario walk
  hal::SensorFrame sensors_;
  hal::CommandFrame commands_;
  std::vector<std::string> joint_names_;   // firmware order
  std::vector<const char*> joint_name_ptrs_;
  std::vector<int> fw_to_plant_;
  std::vector<int> actuator_of_fw_joint_;  // firmware joint -> index into actuators_, or -1
  std::vector<int> push_links_;
  std::vector<ActuatorModel> actuators_;
  std::vector<std::vector<int>> actuators_on_bus_;  // bus -> indices into actuators_
  std::unique_ptr<ImuModel> imu_;
  hal::BusId imu_bus_ = 0;
  std::vector<FootFtModel> feet_;
  std::vector<hal::BusId> foot_bus_;
  std::vector<std::vector<hal::CanFrame>> outgoing_;  // per bus, device side
  std::vector<hal::CanFrame> rx_buffer_;
  int pelvis_link_ = -1;
  std::array<int, hal::kNumFeet> sole_link_{{-1, -1}};
  std::int64_t tick_ = 0, total_ticks_ = 0;
  hal::TimeNs dt_ns_ = 0;
  double dt_s_ = 0.0, h_s_ = 0.0;
  int log_every_ = 1;
  CsvLog log_;
  std::vector<double> row_;
  std::unique_ptr<app::TickWriter> recorder_;  // --record
  std::unique_ptr<app::TickRecord> record_;
  RunStats stats_;
};

// The robot description the firmware was built for (gen/robot_model.h), as a URDF path.
std::string DefaultUrdfPath();

}  // namespace fw::sim
