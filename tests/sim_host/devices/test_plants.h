// test_plants.h: a joint plant for the device tests that records how it was driven and moves
// only when told to, and wiring and frame helpers (also used by the bench and ODE tests).
#pragma once

#include <gtest/gtest.h>

#include <cstring>

#include "drivers/mit_protocol.h"
#include "drivers/wiring.h"
#include "sim_host/devices/plant.h"

namespace fw::sim::devices::testing {

class ScriptedJoint final : public JointPlant {
 public:
  enum class Drive { kNone, kImplicit, kTorque };
  double position_rad() const override { return q_rad; }
  double velocity_radps() const override { return qd_radps; }
  void DriveImplicit(double v_target, double gain, double max) override {
    drive = Drive::kImplicit;
    v_target_radps = v_target;
    gain_Nms = gain;
    max_Nm = max;
    ++drives;
  }
  void DriveTorque(double tau) override {
    drive = Drive::kTorque;
    tau_Nm = tau;
    ++drives;
  }
  double applied_torque_Nm() const override {
    return drive == Drive::kTorque ? tau_Nm : applied_implicit_Nm;
  }

  double q_rad = 0.0, qd_radps = 0.0;
  Drive drive = Drive::kNone;
  double v_target_radps = 0.0, gain_Nms = 0.0, max_Nm = 0.0, tau_Nm = 0.0;
  double applied_implicit_Nm = 0.0;  // what the "physics" reports for an implicit step
  int drives = 0;
};

// An actuator's wiring with symmetric MIT ranges (position +-12.5 rad).
struct Limits {
  double tau_max_Nm = 100.0;
  double kp_max_Nm_per_rad = 1000.0;
  double kd_max_Nms_per_rad = 50.0;
  double qd_max_radps = 30.0;
};
inline drivers::DeviceWiring ActuatorWiring(std::uint16_t id, hal::BusId bus = 0,
                                            const Limits& l = Limits{}, const char* name = "knee") {
  drivers::DeviceWiring d;
  d.name = name;
  d.bus = bus;
  d.can_id = id;
  d.ranges = drivers::MitRanges{-12.5,
                                12.5,
                                -l.qd_max_radps,
                                l.qd_max_radps,
                                l.kp_max_Nm_per_rad,
                                l.kd_max_Nms_per_rad,
                                -l.tau_max_Nm,
                                l.tau_max_Nm};
  return d;
}

inline const drivers::BusConfig kFdBus{"fd", true, hal::BusBitRates{1000000, 8000000}};
inline const drivers::BusConfig kClassicBus{"classic", false, hal::BusBitRates{1000000, 1000000}};

inline hal::CanFrame SpecialFrame(std::uint16_t id, drivers::MitFrameKind kind,
                                  const drivers::MitRanges& r) {
  hal::CanFrame f = drivers::FrameForBus(kFdBus, id, 8);
  const drivers::MitPayload p = drivers::EncodeMitSpecial(kind, r);
  std::memcpy(f.data.data(), p.data(), 8);
  return f;
}

inline hal::CanFrame CommandFrame(std::uint16_t id, const hal::JointCommand& c,
                                  const drivers::MitRanges& r) {
  hal::CanFrame f = drivers::FrameForBus(kFdBus, id, 8);
  drivers::MitPayload p{};
  EXPECT_EQ(drivers::EncodeMitCommand(c, r, &p), Status::kOk);
  std::memcpy(f.data.data(), p.data(), 8);
  return f;
}

// The command as the actuator sees it after the wire's quantisation.
inline hal::JointCommand Decoded(const hal::CanFrame& f, const drivers::MitRanges& r) {
  drivers::MitDecodedCommand d;
  EXPECT_EQ(drivers::DecodeMitCommand(f.data.data(), f.len, r, &d), Status::kOk);
  return d.cmd;
}

}  // namespace fw::sim::devices::testing
