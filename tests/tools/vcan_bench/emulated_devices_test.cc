// emulated_devices_test.cc: the bench's device models: the joint plant against closed-form
// results (steady state, saturated acceleration, terminal velocity), the MIT frame handling, and
// the sensor frames as the drivers decode them.
#include "tools/vcan_bench/emulated_devices.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "drivers/foot_ft_codec.h"
#include "drivers/imu_codec.h"

namespace fw::vcan_bench {
namespace {

drivers::DeviceWiring Wiring(std::uint16_t id, double tau_max) {
  drivers::DeviceWiring d;
  d.name = "j";
  d.can_id = id;
  d.ranges.q_min_rad = -12.5;
  d.ranges.q_max_rad = 12.5;
  d.ranges.qd_min_radps = -30.0;
  d.ranges.qd_max_radps = 30.0;
  d.ranges.kp_max_Nm_per_rad = 10000.0;
  d.ranges.kd_max_Nms_per_rad = 300.0;
  d.ranges.tau_min_Nm = -tau_max;
  d.ranges.tau_max_Nm = tau_max;
  return d;
}
const drivers::BusConfig kFdBus{"b", true, hal::BusBitRates{1000000, 8000000}};

hal::CanFrame Special(std::uint16_t id, drivers::MitFrameKind kind, const drivers::MitRanges& r) {
  hal::CanFrame f = drivers::FrameForBus(kFdBus, id, 8);
  const drivers::MitPayload p = drivers::EncodeMitSpecial(kind, r);
  std::memcpy(f.data.data(), p.data(), 8);
  return f;
}
hal::CanFrame Command(std::uint16_t id, const hal::JointCommand& c, const drivers::MitRanges& r) {
  hal::CanFrame f = drivers::FrameForBus(kFdBus, id, 8);
  drivers::MitPayload p{};
  EXPECT_EQ(drivers::EncodeMitCommand(c, r, &p), Status::kOk);
  std::memcpy(f.data.data(), p.data(), 8);
  return f;
}

TEST(EmulatedActuator, HoldsWithTheSteadyStateErrorOfTheLoad) {
  const drivers::DeviceWiring w = Wiring(3, 900.0);
  JointPlant plant{1.8, 1.8, 45.0, 0.0};
  EmulatedActuator a(w, kFdBus, 0, plant, 1e-3);
  hal::CanFrame reply;
  ASSERT_TRUE(a.Handle(Special(3, drivers::MitFrameKind::kEnterMotorMode, w.ranges), &reply));
  const hal::JointCommand hold{0.3, 0.0, 7200.0, 90.0, 0.0};
  const hal::CanFrame cmd = Command(3, hold, w.ranges);
  drivers::MitDecodedCommand sent;
  ASSERT_EQ(drivers::DecodeMitCommand(cmd.data.data(), 8, w.ranges, &sent), Status::kOk);
  for (int k = 0; k < 3000; ++k) ASSERT_TRUE(a.Handle(cmd, &reply));
  // At rest kp (q_d - q) + kd qd_d + tau_ff = load, with the command as quantised on the wire
  // (the 12-bit codes have no exact zero: qd_d and tau_ff decode to half an LSB).
  const double q_ss = sent.cmd.q_rad -
                      (plant.load_Nm - sent.cmd.kd_Nms_per_rad * sent.cmd.qd_radps - sent.cmd.tau_ff_Nm) /
                          sent.cmd.kp_Nm_per_rad;
  EXPECT_NEAR(a.q_rad(), q_ss, 1e-9);
  EXPECT_NEAR(a.qd_radps(), 0.0, 1e-9);
  EXPECT_NEAR(a.tau_Nm(), plant.load_Nm, 1e-6) << "the actuator carries the load";
  EXPECT_NEAR(a.hold_error_rad(), std::fabs(q_ss - sent.cmd.q_rad), 1e-9);
  drivers::MitReply r;
  ASSERT_EQ(drivers::DecodeMitReply(reply.data.data(), reply.len, w.ranges, &r), Status::kOk);
  EXPECT_EQ(reply.id, 0u);
  EXPECT_EQ(r.actuator_id, 3);
  EXPECT_NEAR(r.q_rad, a.q_rad(), 25.0 / 65535) << "one 16-bit position code";
  EXPECT_NEAR(r.tau_Nm, a.tau_Nm(), 1800.0 / 4095) << "one 12-bit torque code";
}

TEST(EmulatedActuator, ASaturatedCommandAcceleratesAtPeakTorque) {
  const drivers::DeviceWiring w = Wiring(1, 100.0);
  JointPlant plant{0.5, 2.0, 10.0, 0.0};
  EmulatedActuator a(w, kFdBus, 0, plant, 1e-3);
  hal::CanFrame reply;
  a.Handle(Special(1, drivers::MitFrameKind::kEnterMotorMode, w.ranges), &reply);
  a.Handle(Command(1, hal::JointCommand{10.0, 0.0, 10000.0, 0.0, 0.0}, w.ranges), &reply);
  EXPECT_DOUBLE_EQ(a.tau_Nm(), 100.0);
  // Backward Euler from rest with fixed torque: v1 = h (tau - load) / (J + h b).
  EXPECT_NEAR(a.qd_radps(), 1e-3 * (100.0 - 10.0) / (0.5 + 1e-3 * 2.0), 1e-12);
}

TEST(EmulatedActuator, LimpItFallsToTheTerminalVelocityOfItsLoad) {
  const drivers::DeviceWiring w = Wiring(1, 100.0);
  JointPlant plant{0.05, 2.0, 5.0, 0.0};
  EmulatedActuator a(w, kFdBus, 0, plant, 1e-3);
  hal::CanFrame reply;
  const hal::CanFrame exit = Special(1, drivers::MitFrameKind::kExitMotorMode, w.ranges);
  for (int k = 0; k < 2000; ++k) a.Handle(exit, &reply);
  EXPECT_FALSE(a.motor_on());
  EXPECT_NEAR(a.qd_radps(), -plant.load_Nm / plant.viscous_Nms, 1e-9) << "b v = -load";
  EXPECT_EQ(a.tau_Nm(), 0.0);
}

TEST(EmulatedActuator, SpecialFramesSilenceAndBadFrames) {
  const drivers::DeviceWiring w = Wiring(2, 100.0);
  EmulatedActuator a(w, kFdBus, 0, JointPlant{0.1, 0.1, 0.0, 0.7}, 1e-3);
  hal::CanFrame reply;
  EXPECT_TRUE(a.Handle(Special(2, drivers::MitFrameKind::kSetZero, w.ranges), &reply));
  EXPECT_NEAR(a.q_rad(), 0.0, 1e-12) << "set zero: the current position reads 0";
  EXPECT_TRUE(a.Handle(Special(2, drivers::MitFrameKind::kEnterMotorMode, w.ranges), &reply));
  EXPECT_TRUE(a.motor_on());
  a.set_silenced(true);
  EXPECT_FALSE(a.Handle(Command(2, hal::JointCommand{0.1, 0.0, 50.0, 1.0, 0.0}, w.ranges), &reply));
  EXPECT_EQ(a.last_command().kp_Nm_per_rad > 0.0, true) << "a silent actuator still obeys";
  EXPECT_GT(a.q_rad(), 0.0);
  a.set_silenced(false);
  hal::CanFrame shortf = drivers::FrameForBus(kFdBus, 2, 5);
  EXPECT_FALSE(a.Handle(shortf, &reply));
  EXPECT_EQ(a.bad_frames(), 1u);
  EXPECT_EQ(a.frames(), 4u);
  EXPECT_EQ(a.replies(), 2u);
}

TEST(EmulatedSensors, FramesDecodeToAStandingRobot) {
  drivers::DeviceWiring imu_w;
  imu_w.kind = drivers::DeviceKind::kImu;
  imu_w.can_id = 0x10;
  EmulatedImu imu(imu_w, kFdBus);
  const hal::CanFrame f0 = imu.Sample(1000);
  const hal::CanFrame f1 = imu.Sample(2000);
  EXPECT_EQ(f0.id, 0x10u);
  EXPECT_TRUE(f0.fd());
  EXPECT_TRUE(f0.brs()) << "8 Mbit/s data phase";
  drivers::ImuSample s;
  std::uint8_t status = 0;
  ASSERT_EQ(drivers::DecodeImuFrame(f1.data.data(), f1.len, &s, &status), Status::kOk);
  EXPECT_EQ(s.sequence, 1);
  EXPECT_EQ(s.sample_time_us, 2000);
  EXPECT_NE(status & drivers::kImuStatusOrientationValid, 0);
  EXPECT_NEAR(s.quat_wxyz[0], 1.0, 1e-12);
  EXPECT_NEAR(s.accel_mps2[2], 9.81, drivers::kImuAccelLsb_mps2);

  drivers::DeviceWiring ft_w;
  ft_w.kind = drivers::DeviceKind::kFootFt;
  ft_w.can_id = 0x20;
  EmulatedFootFt ft(ft_w, kFdBus, 175.0);
  const hal::CanFrame g = ft.Sample(7);
  drivers::FootFtSample fs;
  ASSERT_EQ(drivers::DecodeFootFtFrame(g.data.data(), g.len, &fs, &status), Status::kOk);
  EXPECT_NE(status & drivers::kFootFtStatusValid, 0);
  EXPECT_NEAR(fs.force_N[2], 0.5 * 175.0 * 9.81, drivers::kFootFtForceLsb_N) << "half the weight per foot";
  EXPECT_NEAR(fs.force_N[0], 0.0, drivers::kFootFtForceLsb_N);
}

TEST(PlantForActuator, ScalesWithThePeakTorque) {
  drivers::MitRanges r;
  r.tau_min_Nm = -900.0;
  r.tau_max_Nm = 900.0;
  const JointPlant p = PlantForActuator(r);
  EXPECT_DOUBLE_EQ(p.inertia_kgm2, 1.8);
  EXPECT_DOUBLE_EQ(p.load_Nm, 45.0);
  EXPECT_DOUBLE_EQ(p.viscous_Nms, 1.8);
}

}  // namespace
}  // namespace fw::vcan_bench
