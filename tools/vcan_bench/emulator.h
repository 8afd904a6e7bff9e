// emulator.h: the device side of every configured bus: actuators (the device library over a
// one-joint plant each) and sensors (a robot standing still) answering the firmware frame by
// frame, with scheduled faults (a silent actuator, a malformed burst, bus-off).
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "firmware/app/robot_config.h"
#include "hal/can_bus.h"
#include "sim_host/devices/device_set.h"
#include "sim_host/devices/still_plants.h"
#include "tools/vcan_bench/one_joint_plant.h"

namespace fw::vcan_bench {

// Puts controller error reports on a bus (SocketCAN: error frames from a raw socket).
class ErrorInjector {
 public:
  virtual ~ErrorInjector() = default;
  virtual bool InjectBusOff(hal::BusId bus) = 0;
  virtual bool InjectRestarted(hal::BusId bus) = 0;
};

// Faults, timed in firmware cycles as bus 0 shows them: the emulator's cycle is the index of the
// command frame its first bus-0 actuator just received (the firmware sends every actuator one
// frame per cycle, so that index is the firmware's cycle number).
struct FaultPlan {
  std::string silence_joint;          // this actuator stops answering frames of cycles >= ...
  std::uint64_t silence_at = 0;       // ... this one (0: never)
  int malformed_bus = -1;             // a burst of malformed frames on this bus ...
  std::uint64_t malformed_at = 0;     // ... after the replies of this cycle
  int bus_off_bus = -1;               // a bus-off error frame on this bus (not bus 0) ...
  std::uint64_t bus_off_at = 0;       // ... in this cycle
  std::uint64_t restart_after = 0;    // and a restarted report this many cycles later (0: none)
};

struct EmulatorBusStats {
  std::uint64_t rx_frames = 0;          // frames received (firmware commands)
  std::uint64_t replies = 0;            // actuator replies sent
  std::uint64_t sensor_frames = 0;      // sensor frames sent
  std::uint64_t malformed_passing = 0;  // malformed frames with ids the firmware listens to
  std::uint64_t malformed_unknown = 0;  // frames with ids the firmware does not listen to
  std::uint64_t tx_frames = 0;          // everything sent
  std::uint64_t send_errors = 0;
  std::uint64_t foreign_frames = 0;     // received frames that address no device here
  std::uint64_t bus_off_injected = 0;
  std::uint64_t restarted_injected = 0;
};

class Emulator {
 public:
  // buses[b] is the device-side bus of config bus b. dt_s: plant step per command frame.
  // Returns false with *error set for an unknown joint or bus in the plan, or bus-off on bus 0.
  bool Init(const app::RobotConfig& config, const std::vector<hal::CanBus*>& buses, double dt_s,
            double robot_mass_kg, const FaultPlan& plan, ErrorInjector* injector, std::string* error);

  // Receives everything pending on the buses in `mask` (bit b: bus b), answers it, fires due
  // faults. Returns the number of frames received.
  std::size_t Service(std::uint32_t mask = ~0u);

  // Silences (or revives) the actuator of a joint at once; false for an unknown joint.
  bool SetSilenced(const std::string& joint, bool silenced);

  std::int64_t cycle() const { return cycle_; }
  const std::vector<EmulatorBusStats>& bus_stats() const { return stats_; }
  const std::vector<sim::devices::MitActuator>& actuators() const { return devices_.actuators(); }
  // |q - q_d| of an actuator after its last command with stiffness (kp > 0): how well the
  // posture was held; the largest over all actuators.
  double hold_error_rad(std::size_t actuator) const { return hold_error_rad_[actuator]; }
  double max_hold_error_rad() const;
  int silenced_actuator() const { return silenced_; }

 private:
  void SendBurst(hal::BusId bus);
  void OnCycle();
  hal::BusId NumBuses() const { return static_cast<hal::BusId>(buses_.size()); }

  const app::RobotConfig* config_ = nullptr;
  std::vector<hal::CanBus*> buses_;
  ErrorInjector* injector_ = nullptr;
  FaultPlan plan_;
  double dt_s_ = 1e-3;
  std::deque<OneJointPlant> plants_;  // like devices_.actuators()
  sim::devices::StillImu still_imu_;
  std::deque<sim::devices::ConstantWrench> foot_loads_;  // like devices_.feet()
  sim::devices::DeviceSet devices_;
  std::vector<double> hold_error_rad_;
  sim::devices::FrameOutbox out_;
  std::vector<int> trigger_of_bus_;         // actuator whose frame marks a cycle on each bus
  std::vector<EmulatorBusStats> stats_;
  std::int64_t cycle_ = -1;
  int silenced_ = -1;
  bool burst_done_ = false;
  bool bus_off_done_ = false;
  bool restart_done_ = false;
};

}  // namespace fw::vcan_bench
