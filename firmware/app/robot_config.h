// robot_config.h: the robot-side configuration (buses, devices and their protocol ranges, loop,
// safety and real-time settings) parsed at start-up from a small text file into static storage.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "drivers/wiring.h"
#include "firmware/app/operator_config.h"
#include "hal/status.h"
#include "hal/can_frame.h"
#include "hal/robot_io_limits.h"
#include "hal/time.h"

namespace fw::app {

inline constexpr std::size_t kConfigNameCapacity = 32;  // names incl. the terminator
inline constexpr std::size_t kConfigIfNameCapacity = 16;  // IFNAMSIZ
// Actuators plus sensors the configuration holds.
inline constexpr std::size_t kMaxConfigDevices = hal::kMaxJoints + 8;

struct LoopConfig {
  double rate_hz = 1000.0;                   // control and bus cycle rate (thesis Ch. 3: 1 kHz)
  // Free-run mode: how long a cycle waits for the replies before it goes on without them.
  hal::TimeNs reply_deadline_ns = 2 * hal::kNsPerMs;
  // An actuator without a reply for more than this many consecutive cycles trips the safety
  // monitor (5 cycles = 5 ms at 1 kHz).
  std::uint16_t stale_limit_cycles = 5;
};

struct RtConfig {
  bool lock_memory = true;          // mlockall(MCL_CURRENT | MCL_FUTURE)
  int priority = 80;                // SCHED_FIFO priority, 1..99; 0 leaves the scheduler alone
  int cpu = -1;                     // CPU to pin the loop to; -1 leaves the affinity alone
  std::uint32_t prefault_stack_kib = 256;  // stack touched once at start-up, KiB (<= 4096)
};

struct BusNames {
  std::array<char, kConfigNameCapacity> label{};   // the wiring's bus name ("left_leg")
  std::array<char, kConfigIfNameCapacity> ifname{};  // the Linux interface ("can0", "vcan0")
};

// Everything the file says. Device and bus names point into the arrays of this object, so it is
// neither copyable nor movable; build it in place (it is meant to be a static object).
struct RobotConfig {
  RobotConfig() = default;
  RobotConfig(const RobotConfig&) = delete;
  RobotConfig& operator=(const RobotConfig&) = delete;

  LoopConfig loop;
  RtConfig rt;
  OperatorLinkConfig operator_link;  // the optional `operator` line (operator_config.h)
  std::uint16_t reply_id = 0;
  std::size_t num_buses = 0;
  std::array<drivers::BusConfig, hal::kMaxBuses> buses{};
  std::array<BusNames, hal::kMaxBuses> bus_names{};
  std::size_t num_devices = 0;
  std::array<drivers::DeviceWiring, kMaxConfigDevices> devices{};
  std::array<std::array<char, kConfigNameCapacity>, kMaxConfigDevices> device_names{};
  std::array<int, kMaxConfigDevices> device_lines{};  // the line of each device, for messages
  // Damping gain the safety monitor commands to each actuator, N m s/rad (> 0, <= kd_max).
  std::array<double, kMaxConfigDevices> damping_kd{};

  // The wiring view (spans into this object).
  drivers::Wiring wiring() const {
    return drivers::Wiring{std::span<const drivers::BusConfig>(buses.data(), num_buses),
                           std::span<const drivers::DeviceWiring>(devices.data(), num_devices), reply_id};
  }
  // Index of the actuator device for a joint name, or -1.
  int FindActuator(const char* joint) const;
};

// Where parsing stopped and why ("line 12: actuator l_leg_hpz: unknown bus 'left_lg'").
struct ConfigError {
  int line = 0;  // 1-based; 0 when the error concerns the whole file
  std::array<char, 320> message{};
};

// Parses the text format below into *out (reset first). kOk, or kParseError with *error set
// (the first bad line; *out is then unusable and the firmware must not start).
//
//   # comment; blank lines are ignored; tokens are separated by blanks; key=value attributes
//   loop rate_hz=1000 reply_deadline_us=2000 stale_cycles=5
//   rt lock_memory=yes priority=80 cpu=-1 prefault_stack_kib=256
//   reply_id 0x000
//   bus LABEL if=IFNAME fd=yes nominal_bps=1000000 data_bps=8000000
//   actuator JOINT bus=LABEL id=1 q=-12.5:12.5 qd=-30:30 kp_max=4000 kd_max=100 tau=-300:300 damping_kd=15
//   imu NAME bus=LABEL id=0x010
//   ft NAME bus=LABEL id=0x020 foot=left|right
//   operator bind=127.0.0.1:47100 peer=127.0.0.1:47101 key_file=PATH heartbeat_ms=200 status_hz=50
//
// operator is optional (operator_config.h; key_file required, the rest default as shown).
// loop, rt and reply_id are optional (defaults above); every attribute of bus/actuator/imu/ft
// lines is required except fd (default no) and data_bps (default nominal_bps). Numbers are
// decimal or 0x-hex integers and decimal reals with at most one sign (fw::ParseInteger,
// fw::ParseFiniteReal); ranges are MIN:MAX with MIN < MAX. A bus must be declared before devices
// name it. The result must pass drivers::ValidateWiring (ids unique per bus, actuator ids 1..255,
// sensors on FD buses, ...); each check names the offending line. Safety checks: an actuator's qd
// and tau ranges contain 0 and its damping and limp commands and replies round-trip through the
// codec to finite values near what was meant; stale_cycles / rate_hz <= 50 ms and
// stale_cycles x reply_deadline <= 2 s (the silence before a trip); the text holds no NUL or
// other control bytes.
Status ParseRobotConfig(std::string_view text, RobotConfig* out, ConfigError* error);

// Reads and parses a file (at most kMaxConfigFileBytes). kNotFound when it cannot be read,
// kCapacityExceeded when it is too long, otherwise as ParseRobotConfig.
inline constexpr std::size_t kMaxConfigFileBytes = 64 * 1024;
Status LoadRobotConfigFile(const char* path, RobotConfig* out, ConfigError* error);

// Checks that every joint in joint_names has an actuator line and that no actuator names a
// joint outside the list (kNotFound, *error names the joint).
Status CheckConfigCoversJoints(const RobotConfig& config, std::span<const char* const> joint_names,
                               ConfigError* error);

// A joint's limits from the robot description (URDF); +-infinity where it gives none.
struct JointLimits {
  const char* name = nullptr;
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  double velocity_radps = 0.0;
  double effort_Nm = 0.0;
};
// Checks each named joint's actuator ranges against its limits: q covers [lower, upper], qd
// covers +-velocity, tau covers +-effort and reaches at most kMaxTorqueRangeOverEffort x effort
// (beyond that the 12-bit torque code wastes two bits and zero torque is sent with an error of
// more than 0.1 % of the effort). kOutOfRange with *error (line of the actuator) naming the joint,
// the range and the limit; kNotFound for a joint without an actuator line.
inline constexpr double kMaxTorqueRangeOverEffort = 4.0;
Status CheckConfigAgainstJointLimits(const RobotConfig& config, std::span<const JointLimits> joints,
                                     ConfigError* error);

}  // namespace fw::app
