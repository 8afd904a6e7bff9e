// robot_runtime.h: the one robot loop: buses -> drivers -> start-up gate -> safety monitor ->
// controller -> damping override -> drivers -> buses -> wait, with absolute-time or free-running
// cycles and run statistics. The same code runs on the robot (SocketCAN, monotonic clock), on the
// vcan bench and in the simulation, where the clock is the plant: sleeping until the next cycle
// steps the physics and lets the simulated devices answer (sim_host/plant_clock.h).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/robot_io.h"
#include "firmware/app/cycle_schedule.h"
#include "firmware/app/robot_config.h"
#include "firmware/app/safety_monitor.h"
#include "firmware/app/staging_bus.h"
#include "firmware/controller/controller.h"
#include "firmware/operator/operator_channel.h"
#include "hal/status.h"
#include "hal/can_bus.h"
#include "hal/clock.h"
#include "hal/command_frame.h"
#include "hal/sensor_frame.h"

namespace fw::app {

// Blocks until some bus has received something or the deadline passes (free-run mode).
class ActivityWaiter {
 public:
  // Returns a mask of the buses (bit b for bus b) that may have frames; 0 after a timeout.
  // A waiter that cannot tell returns all bits set.
  virtual std::uint32_t WaitActivity(hal::TimeNs deadline_ns) = 0;

 protected:
  ActivityWaiter() = default;
  ActivityWaiter(const ActivityWaiter&) = default;
  ActivityWaiter& operator=(const ActivityWaiter&) = default;
  ~ActivityWaiter() = default;
};

// Sees each cycle's controller step: its inputs and its output exactly as the controller wrote
// them (before the runtime sets the joint count and motors flag or applies the damping override).
// The simulation's tick recorder uses it, so a recording replays through the controller alone.
class CycleObserver {
 public:
  virtual void AfterController(std::uint64_t cycle, hal::TimeNs t_ns, const hal::SensorFrame& sensors, Status status,
                               const hal::CommandFrame& command) = 0;

 protected:
  CycleObserver() = default;
  CycleObserver(const CycleObserver&) = default;
  CycleObserver& operator=(const CycleObserver&) = default;
  ~CycleObserver() = default;
};

struct RuntimeOptions {
  // false: cycle k starts at t0 + k / rate_hz (absolute-time sleeps, overruns counted).
  // true: the next cycle starts as soon as every expected reply is in or the reply deadline
  //   passed; the controller then runs on nominal time (k / rate_hz), the time base of a
  //   frame-driven bench whose kernel cannot keep a 1 ms timer.
  bool free_run = false;
  // Replies missed in cycles 1 .. fault_free_cycles-1 are reported separately as `lost`
  // (0: the whole run is fault-free). Cycle 0 has no replies to miss: nothing was sent before.
  std::uint64_t fault_free_cycles = 0;
};

enum class StartupState : std::uint8_t {
  kWaitingForActuators,  // motors disabled (exit-motor-mode frames, which actuators answer)
  kRunning,              // every actuator answered: motors enabled, controller output sent
  kRefused,              // the safety monitor tripped before start-up: motors stay disabled
};
const char* StartupStateName(StartupState state);

struct RuntimeStats {
  std::uint64_t cycles = 0;
  std::uint64_t start_cycle = 0;            // cycle in which the motors were enabled (0: never)
  bool started = false;
  std::uint64_t missed_replies = 0;         // joint-cycles without a reply (cycles >= 1)
  std::uint64_t missed_replies_fault_free = 0;
  std::uint64_t reply_timeouts = 0;         // free-run cycles that ended at the reply deadline
  std::uint64_t receive_errors = 0;         // cycles whose drivers receive was not kOk
  std::uint64_t send_errors = 0;
  std::uint64_t controller_errors = 0;
  std::uint64_t clock_errors = 0;           // cycles whose SleepUntil failed (the next started early)
  std::uint64_t damping_cycles = 0;         // cycles that sent the damping command
  std::uint64_t first_damping_cycle = 0;    // 0: never
  // For a stale-actuator trip: the first cycle of the tripping joint's run of missed replies.
  std::uint64_t trip_onset_cycle = 0;
  std::array<std::uint64_t, hal::kMaxBuses> first_bus_off_cycle{};  // 0: never seen bus-off
  hal::TimeNs max_work_ns = 0;              // receive .. send, wall time
  hal::TimeNs sum_work_ns = 0;
  hal::TimeNs max_cycle_ns = 0;             // start to start, wall time
  hal::TimeNs sum_cycle_ns = 0;
};

class RobotRuntime {
 public:
  static constexpr std::size_t kMaxWaitRounds = 64;  // WaitActivity calls per free-run cycle

  // joint_names: the robot description's joints in order, each with an actuator in `config`;
  // buses[b]: the opened HAL bus of config bus b. kInvalidInput for null pointers, a bus count
  // mismatch or a configuration the drivers or the safety monitor reject; kNotFound when a
  // joint has no actuator. The config, buses, clock, waiter and controller must outlive this.
  Status Init(const RobotConfig& config, std::span<const char* const> joint_names,
              std::span<hal::CanBus* const> buses, hal::Clock* clock, ActivityWaiter* waiter,
              controller::Controller* controller, const RuntimeOptions& options);

  // One cycle: receive and decode, start-up gate, safety check, controller, damping override,
  // send, then wait (free-run: for the replies; else: until the next grid point). kNotReady
  // before Init; otherwise kOk (bus and controller trouble is counted, not returned).
  // Cycle() = Work() then Wait(); the halves are public so that the simulation can measure the
  // firmware's work apart from the plant, which runs inside Wait().
  Status Cycle();
  Status Work();
  Status Wait();

  // After the last cycle: pulls what is still arriving (the last replies) into the staging
  // buffers so the bus counters include it, until no frame came for quiet_ns (bounded by
  // kMaxWaitRounds waits). Needs the waiter.
  void Settle(hal::TimeNs quiet_ns);

  // Installs (or with nullptr removes) the observer of every later cycle.
  void set_observer(CycleObserver* observer) { observer_ = observer; }
  // Installs (or with nullptr removes) the operator channel (firmware/operator/operator_channel.h):
  // polled each cycle after the safety check and before the controller step; while its e-stop
  // latch holds, the cycle's commands are the damping command (counted in damping_cycles).
  void set_operator(op::OperatorChannel* channel) { operator_ = channel; }

  const RuntimeStats& stats() const { return stats_; }
  const ScheduleStats& schedule_stats() const { return schedule_.stats(); }
  const SafetyMonitor& safety() const { return safety_; }
  const drivers::RobotIo& io() const { return io_; }
  StartupState startup_state() const { return state_; }
  const hal::SensorFrame& sensors() const { return sensors_; }
  const hal::CommandFrame& last_command() const { return cmd_; }
  std::size_t num_buses() const { return num_buses_; }
  hal::BusCounters bus_counters(std::size_t b) const { return staging_[b].Counters(); }
  std::uint64_t cycle() const { return cycle_; }
  // Bus of joint i.
  hal::BusId joint_bus(std::size_t i) const { return joint_bus_[i]; }

 private:
  void SetExpectations();
  void WaitForReplies();

  bool ready_ = false;
  const RobotConfig* config_ = nullptr;
  hal::Clock* clock_ = nullptr;
  ActivityWaiter* waiter_ = nullptr;
  controller::Controller* controller_ = nullptr;
  CycleObserver* observer_ = nullptr;
  op::OperatorChannel* operator_ = nullptr;
  RuntimeOptions options_;
  std::size_t num_buses_ = 0;
  std::size_t num_joints_ = 0;
  std::array<StagingBus, hal::kMaxBuses> staging_{};
  std::array<hal::CanBus*, hal::kMaxBuses> staged_ptrs_{};
  std::array<hal::BusId, hal::kMaxJoints> joint_bus_{};
  std::array<std::uint16_t, hal::kMaxJoints> joint_can_id_{};
  std::array<std::uint64_t, hal::kMaxJoints> stale_since_{};  // first cycle of the current miss run
  drivers::RobotIo io_;
  SafetyMonitor safety_;
  CycleSchedule schedule_;
  StartupState state_ = StartupState::kWaitingForActuators;
  hal::SensorFrame sensors_;
  hal::CommandFrame cmd_;
  RuntimeStats stats_;
  std::uint64_t cycle_ = 0;
  hal::TimeNs period_ns_ = hal::kNsPerMs;
  hal::TimeNs t0_ns_ = 0;
  hal::TimeNs last_start_ns_ = 0;
  std::array<hal::BusState, hal::kMaxBuses> bus_states_{};
};

}  // namespace fw::app
