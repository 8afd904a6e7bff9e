// mit_actuator.h: the device side of one MIT-protocol actuator: decodes its command and special
// frames, motor mode, optional command latency (0..8 ticks), the impedance law on a JointPlant,
// the quantised encoder, one reply per frame received, and the wire faults.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "drivers/mit_protocol.h"
#include "drivers/wiring.h"
#include "hal/can_frame.h"
#include "hal/command_frame.h"
#include "sim_host/devices/faults.h"
#include "sim_host/devices/frame_outbox.h"
#include "sim_host/devices/plant.h"

namespace fw::sim::devices {

// Longest command latency an actuator models, ticks (sim --latency-ticks).
inline constexpr int kMaxLatencyTicks = 8;

struct MitActuatorConfig {
  drivers::DeviceWiring wiring;  // joint name, bus, CAN id, MIT ranges
  drivers::BusConfig bus;        // frame format of the replies (classic or FD)
  std::uint16_t reply_id = 0;    // arbitration id of the replies (drivers::Wiring::reply_id)
  double effort_limit_Nm = 0.0;  // the law saturates at +-this, > 0
  bool implicit_law = true;      // the law at the end of each step (JointPlant::DriveImplicit)
  int latency_ticks = 0;         // 0..kMaxLatencyTicks: a command acts this many ticks after the tick it arrives
  int encoder_bits = 18;         // 2^bits counts per revolution, 1..52; 0: an ideal encoder
  std::uint64_t fault_seed = 1;  // the wire-fault generator's seed
  // Modelling errors (thesis 6.2.3, sim --torque-offset / --torque-sensor-offset), N m, finite:
  // added to every active command's feed-forward torque, and to the torque each reply reports.
  double command_offset_Nm = 0.0;
  double sensor_offset_Nm = 0.0;
};

// "" when the configuration is usable, else what is wrong with it.
std::string CheckMitActuatorConfig(const MitActuatorConfig& config);

enum class FrameUse : std::uint8_t { kNotAddressed, kAccepted, kMalformed };

// Per tick: Receive(frame) for the frames on its bus, BeginTick(), per physics step
// BeforeStep(h) / (the plant steps) / AfterStep(), then Reply(). Mode frames act at the next
// BeginTick; commands at the next BeginTick, or latency_ticks ticks later. Out of
// motor mode it holds no command (entering motor mode starts limp until a command arrives).
// The law tau = kp (q_d - q) + kd (qd_d - qd) + tau_ff, saturated at effort_limit_Nm, with q
// the encoder position and tau_ff the command's plus command_offset_Nm. Implicit (default): as JointPlant::DriveImplicit with gain kd' = kd +
// h kp and target (kp (q_d - q) + kd qd_d + tau_ff) / kd'; explicit: a torque from the state at
// the start of the step with the finite-difference encoder velocity. Reported: the encoder
// position at the end of the tick, its finite-difference velocity over the tick, the torque
// the last step applied plus sensor_offset_Nm.
class MitActuator {
 public:
  // `plant` must outlive the actuator. The configuration must pass CheckMitActuatorConfig.
  MitActuator(const MitActuatorConfig& config, JointPlant* plant);

  FrameUse Receive(const hal::CanFrame& frame);
  void BeginTick();
  void BeforeStep(double h_s);
  void AfterStep();
  // Samples the encoder and puts this tick's replies (one per frame accepted) into *out,
  // unless the wire faults eat them.
  void Reply(double tick_dt_s, FrameOutbox* out);

  // false (faults unchanged) for a rate outside [0, 1].
  bool SetFaults(const WireFaults& faults) { return wire_.Set(faults); }
  const WireFaults& faults() const { return wire_.faults(); }
  const WireFaultCounters& fault_counters() const { return wire_.counters(); }

  const MitActuatorConfig& config() const { return config_; }
  const drivers::DeviceWiring& wiring() const { return config_.wiring; }
  JointPlant* plant() const { return plant_; }
  bool motor_on() const { return motor_on_; }
  double applied_torque_Nm() const { return tau_applied_; }
  // The encoder position the last reply carried (before the MIT quantisation), rad.
  double q_rad() const { return q_at_last_reply_; }
  const hal::JointCommand& active_command() const { return active_; }
  // The last command frame decoded, and the kind of the last frame accepted.
  const hal::JointCommand& last_command() const { return last_command_; }
  drivers::MitFrameKind last_kind() const { return last_kind_; }
  std::uint64_t frames_received() const { return frames_received_; }
  std::uint64_t bad_frames() const { return bad_frames_; }
  std::uint64_t replies_sent() const { return replies_sent_; }

 private:
  double Encoder() const;

  MitActuatorConfig config_;
  JointPlant* plant_;
  double lsb_rad_;  // 0: ideal encoder
  FaultyWire wire_;
  bool motor_on_ = false;
  bool pending_motor_on_ = false;
  double zero_offset_rad_ = 0.0;
  hal::JointCommand received_{};  // decoded this tick
  bool received_command_ = false;
  // Commands in flight (latency_ticks > 0): a ring of latency_ticks slots, pending_head_ the
  // oldest (the one that becomes active at the next BeginTick).
  std::array<hal::JointCommand, kMaxLatencyTicks> pending_{};
  std::array<bool, kMaxLatencyTicks> pending_valid_{};
  int pending_head_ = 0;
  hal::JointCommand active_{};
  bool active_valid_ = false;
  int replies_due_ = 0;
  double q_at_last_reply_ = 0.0;
  double q_enc_prev_step_ = 0.0;
  bool have_prev_ = false;
  double tau_applied_ = 0.0;
  hal::JointCommand last_command_{};
  drivers::MitFrameKind last_kind_ = drivers::MitFrameKind::kExitMotorMode;
  std::uint64_t frames_received_ = 0;
  std::uint64_t bad_frames_ = 0;
  std::uint64_t replies_sent_ = 0;
};

}  // namespace fw::sim::devices
