// actuator_bank.h: all MIT-protocol actuators of the robot over several buses: one bus cycle per
// tick (receive replies, then send commands), replies decoded by actuator id, stale detection.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/frame_sink.h"
#include "drivers/wiring.h"
#include "hal/can_bus.h"
#include "hal/command_frame.h"
#include "hal/sensor_frame.h"

namespace fw::drivers {

// Motor-mode state of one actuator as the bank drives it.
enum class MotorState : std::uint8_t {
  kOff,       // exit-motor-mode sent: the actuator is limp
  kEntering,  // enter-motor-mode sent, waiting for its reply
  kOn,        // in motor mode: impedance commands are sent
};

struct BankCounters {
  std::uint64_t replies = 0;            // actuator replies decoded
  std::uint64_t duplicate_replies = 0;  // a second reply from one actuator in one cycle
  std::uint64_t unknown_frames = 0;     // frames neither the bank nor the sink took
  std::uint64_t parse_errors = 0;       // reply-id frames that did not decode
  std::uint64_t reenters = 0;           // kOn actuators sent enter-motor-mode again after silence
  std::uint64_t bus_errors = 0;         // Send/Receive calls that returned a non-ok status
};

// The bus cycle of tick k (the controller runs between the two phases):
//   ReceiveReplies(): drain every bus; actuator replies (id = wiring.reply_id, 6 bytes) update
//     the joint named by byte 0; other frames go to `sink`. An actuator without a reply in this
//     cycle is stale (its last values are kept, missed_cycles counts up).
//   SendCommands(): one frame per actuator, grouped into one Send per bus:
//     motors disabled -> exit-motor-mode (the actuators still answer, so the state stays fresh);
//     enabled and kOff/kEntering -> enter-motor-mode until a reply confirms it, then kOn;
//     kOn -> the impedance command; kOn but silent for kReenterAfterCycles -> enter again
//     (a power-cycled actuator comes back limp).
// Actuators answer every frame addressed to them (the MIT firmware does, and so does the sim's
// device model). No heap; all buffers are members.
class ActuatorBank {
 public:
  static constexpr std::size_t kMaxActuators = hal::kMaxJoints;
  static constexpr std::uint16_t kReenterAfterCycles = 20;
  static constexpr std::size_t kRxBatch = 32;
  static constexpr std::size_t kMaxRxBatchesPerBus = 8;  // at most 256 frames per bus per cycle

  // joint_names[i] is joint i of the robot description; each needs an actuator in `wiring`, and
  // buses[b] is the HAL bus of wiring bus b. kInvalidInput for an invalid wiring, a bus count
  // mismatch or a null bus; kNotFound when a joint has no actuator (the bank is then unusable);
  // kCapacityExceeded for more than kMaxActuators joints.
  Status Init(const Wiring& wiring, std::span<hal::CanBus* const> buses,
                      std::span<const char* const> joint_names);

  // kOk; otherwise the last non-ok bus status (kOverflow, kBusOff, ...) or kCapacityExceeded
  // when a bus still had frames after kMaxRxBatchesPerBus batches. Every bus is drained even
  // when one fails. kNotReady before Init.
  Status ReceiveReplies(FrameSink* sink);
  // kOk; kInvalidInput when commands.num_joints differs from the joint count (then every
  // actuator gets exit-motor-mode) or a command is non-finite (that joint gets the limp
  // command); or the last non-ok bus status. kNotReady before Init.
  Status SendCommands(const hal::CommandFrame& commands);

  // Copies the joint measurements into out->joints[0..n) and sets out->num_joints.
  void Fill(hal::SensorFrame* out) const;

  std::size_t num_actuators() const { return num_; }
  std::size_t num_stale() const;
  const hal::JointMeasurement& joint(std::size_t i) const { return actuators_[i].m; }
  MotorState motor_state(std::size_t i) const { return actuators_[i].state; }
  const DeviceWiring& wiring_of(std::size_t i) const { return *actuators_[i].wiring; }
  const BankCounters& counters() const { return counters_; }

 private:
  struct Actuator {
    const DeviceWiring* wiring = nullptr;
    MotorState state = MotorState::kOff;
    hal::JointMeasurement m;
    bool replied = false;
  };
  bool HandleReply(hal::BusId bus, const hal::CanFrame& frame);

  bool ready_ = false;
  std::size_t num_ = 0;
  std::size_t num_buses_ = 0;
  std::uint16_t reply_id_ = 0;
  std::span<const BusConfig> bus_configs_;
  std::array<hal::CanBus*, hal::kMaxBuses> buses_{};
  std::array<Actuator, kMaxActuators> actuators_{};
  std::array<std::array<std::int8_t, 256>, hal::kMaxBuses> index_{};  // [bus][id] -> joint or -1
  std::array<hal::CanFrame, kRxBatch> rx_{};
  std::array<hal::CanFrame, kMaxActuators> tx_{};
  BankCounters counters_;
};

}  // namespace fw::drivers
