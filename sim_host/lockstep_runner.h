// lockstep_runner.h: the host composition root: the robot's runtime loop (start-up gate, safety
// monitor, controller, damping override; firmware/app/robot_runtime.h) over the in-memory CAN
// network, the simulated devices and the ODE plant, whose clock it is (sim_host/plant_clock.h),
// with stats, the CSV log and the tick recording, advanced one control tick at a time.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "drivers/robot_io.h"
#include "firmware/app/robot_config.h"
#include "firmware/app/operator_setup.h"
#include "firmware/app/robot_runtime.h"
#include "firmware/app/tick_record.h"
#include "firmware/behaviour/hold_posture.h"
#include "firmware/controller/controller.h"
#include "firmware/controller/controller_variant.h"
#include "hal/sim/sim_can_network.h"
#include "sim_host/csv_log.h"
#include "sim_host/fault_schedule.h"
#include "sim_host/ode_devices.h"
#include "sim_host/manipulation_scenario.h"
#include "sim_host/ode_world.h"
#include "sim_host/plant_clock.h"
#include "sim_host/robot_description.h"
#include "sim_host/sim_options.h"
#include "sim_host/walk_scenario.h"

namespace fw::sim {

// Figures of a run so far (ground truth from the plant).
struct RunStats {
  std::int64_t ticks = 0;
  double pelvis_z_start_m = 0.0, pelvis_z_min_m = 0.0, pelvis_z_max_m = 0.0;
  double max_pelvis_dev_m = 0.0;   // max |z - z_start|
  double pelvis_z_final_m = 0.0;
  double max_pelvis_tilt_rad = 0.0;  // pelvis z axis from the vertical
  double pelvis_tilt_final_rad = 0.0;
  Vec2 pelvis_xy_start_m = Vec2::Zero(), pelvis_xy_final_m = Vec2::Zero();
  std::int64_t limit_hit_ticks = 0;  // ticks with a joint within kLimitMargin_rad of a limit
  std::string first_limit_joint;
  double first_limit_t_s = -1.0;
  std::int64_t stale_joint_samples = 0;  // sum over ticks of stale joints seen by the firmware
  std::int64_t record_errors = 0;        // ticks whose --record write failed
  std::int64_t clock_errors = 0;         // runtime waits the plant clock refused (a bug if > 0)
  Vec3 push_impulse_Ns = Vec3::Zero();   // sum of F * applied time over all pushes
  std::array<double, hal::kMaxBuses> bus_load{};  // worst-case busy time / elapsed
  std::size_t num_buses = 0;
};

class LockstepRunner final : private PlantClock::Plant, private app::CycleObserver {
 public:
  // A joint counts as at its limit when it is within this of it (rad or m).
  static constexpr double kLimitMargin_rad = 0.005;

  LockstepRunner();
  ~LockstepRunner();

  // Loads the robot and its configuration (--config: the file fw-robot reads), builds the world
  // and terrain, wires buses, devices, runtime and controller, places the robot in the nominal
  // posture with its soles on z = 0, opens the log and writes row t = 0. false with *error on
  // any failure.
  bool Init(const SimOptions& options, std::string* error);
  // After a failed Init: true when the options named something the robot does not have (an
  // unknown --push or --mass-scale link, a --rate the firmware does not run at): bad usage.
  bool init_usage_error() const { return usage_error_; }
  // One control tick: one cycle of the robot runtime (receive, start-up gate, safety, controller,
  // damping, send), whose sleep until the next cycle runs the plant tick (devices take their
  // commands, physics substeps, clock advance, replies and sensor frames, stats and log).
  void Tick();
  // The two halves of Tick (tests and benchmarks measure the firmware's half alone): the
  // runtime's work (receive .. send), then its wait, which runs the plant tick.
  void FirmwareStep();
  void PlantStep();
  bool finished() const { return tick_ >= total_ticks_; }
  // Closes the log and the recording; false when writing either failed.
  bool Finish(std::string* error);

  double time_s() const { return hal::NsToSeconds(clock_.Now()); }
  double duration_s() const { return static_cast<double>(total_ticks_) * dt_s_; }
  const RunStats& stats() const { return stats_; }
  const OdeWorld& world() const { return *world_; }
  const RobotDescription& robot() const { return robot_; }
  const behaviour::HoldPosture& behaviour() const { return controller_->hold(); }
  // The firmware's controller and the variant it was configured with.
  const controller::Controller& controller() const { return *controller_; }
  // The same for sending commands between ticks (tests: motion commands, hand targets).
  controller::Controller* mutable_controller() { return controller_.get(); }
  // The manipulation scenario's driver (reach, keyframes, wall_press), else null.
  const ManipulationScenario* manipulation_scenario() const { return manipulation_.get(); }
  // The plant's configuration in the firmware model's convention (ground truth).
  Vec<RobotModel::kNq> TrueConfiguration() const;
  // The controller time of the next cycle (the runtime's clock since the start-up gate), s.
  double next_controller_time_s() const { return hal::NsToSeconds(controller_t_ns_ + dt_ns_); }
  const controller::ControllerVariant& variant() const { return variant_; }
  // The walking run (scenario walk), else nullptr.
  const WalkScenario* walk() const { return walk_.get(); }
  // The controller's probe (benchmarks give it a sink to time the stages of a tick).
  probe::Probe& controller_probe() { return controller_->probe(); }
  // The robot runtime (start-up state, safety monitor, its counters) and its configuration.
  const app::RobotRuntime& runtime() const { return *runtime_; }
  const app::RobotConfig& config() const { return *config_; }
  const hal::SensorFrame& last_sensors() const { return runtime_->sensors(); }
  const hal::CommandFrame& last_commands() const { return runtime_->last_command(); }
  // Firmware joint i -> plant (description) joint index.
  int plant_joint(std::size_t i) const { return fw_to_plant_[i]; }
  std::size_t num_joints() const { return joint_names_.size(); }
  const drivers::RobotIo& io() const { return runtime_->io(); }
  // The simulated devices (their fault switches: devices().actuators()[i].SetFaults, ...).
  const devices::DeviceSet& devices() const { return devices_.set(); }
  devices::DeviceSet& devices() { return devices_.set(); }
  // The in-memory network (fault injection: bus-off, dropped frames).
  hal::sim::SimCanNetwork& network() { return *network_; }
  const FaultSchedule& faults() const { return faults_; }
  // The operator channel (--operator-port or the --config operator line), else null.
  const app::OperatorStack* operator_stack() const { return operator_.get(); }

 private:
  void StepTick() override;
  void AfterController(std::uint64_t cycle, hal::TimeNs t_ns, const hal::SensorFrame& sensors, Status status,
                       const hal::CommandFrame& command) override;
  bool ApplyModelErrorToPlant(const std::string& urdf, std::string* error);
  bool LoadConfig(std::string* error);
  bool FindSoles(const std::string& urdf, std::string* error);
  bool BuildDevices(std::string* error);
  void PlaceRobot(const behaviour::HoldPostureConfig& hold);
  void ApplyPushes(double t_start_s, double h);
  bool OpenRecording(std::string* error);
  void UpdateStats();
  void LogRow();
  std::vector<std::string> LogColumns() const;
  void AppendControllerColumns(std::vector<std::string>* columns) const;
  void PutControllerColumns(std::size_t* k);
  void PutModelErrorColumns(std::size_t* k);

  SimOptions options_;
  bool usage_error_ = false;
  RobotDescription robot_;
  std::unique_ptr<OdeWorld> world_;
  PlantClock clock_{this};
  std::unique_ptr<app::RobotConfig> config_;  // large and not movable: on the heap (host side)
  std::unique_ptr<hal::sim::SimCanNetwork> network_;
  std::unique_ptr<controller::Controller> controller_;
  std::unique_ptr<controller::ControllerConfig> controller_config_;
  controller::ControllerVariant variant_;
  std::unique_ptr<WalkScenario> walk_;  // scenario walk
  std::unique_ptr<app::RobotRuntime> runtime_;
  std::unique_ptr<app::OperatorStack> operator_;
  std::vector<std::string> joint_names_;   // firmware order
  std::vector<const char*> joint_name_ptrs_;
  std::vector<int> fw_to_plant_;
  std::vector<int> actuator_of_fw_joint_;  // firmware joint -> index into devices().actuators(), or -1
  std::vector<int> push_links_;
  OdeDevices devices_;
  FaultSchedule faults_;  // --fault
  std::vector<hal::CanBus*> device_ports_;  // per bus, device side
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
  std::unique_ptr<ManipulationScenario> manipulation_;
  hal::TimeNs controller_t_ns_ = 0;  // controller time of the last cycle (AfterController)
};

// The robot description and the robot configuration the firmware was built for.
std::string DefaultUrdfPath();
std::string DefaultConfigPath();

}  // namespace fw::sim
