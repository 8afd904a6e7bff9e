// torque_offset_test.cc: the simulated actuator's modelling errors (sim --torque-offset,
// --torque-sensor-offset; thesis 6.2.3): the command offset acts through the impedance law, the
// sensor offset only on the reported torque, and a non-finite offset is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim_host/devices/mit_actuator.h"
#include "tests/sim_host/devices/test_plants.h"

namespace fw::sim::devices {
namespace {

using testing::ActuatorWiring;
using Drive = testing::ScriptedJoint::Drive;

constexpr double kH = 1e-3;

MitActuatorConfig Config(bool implicit_law, double command_offset_Nm, double sensor_offset_Nm) {
  MitActuatorConfig c;
  c.wiring = ActuatorWiring(5);
  c.bus = testing::kFdBus;
  c.effort_limit_Nm = 30.0;
  c.implicit_law = implicit_law;
  c.encoder_bits = 0;
  c.command_offset_Nm = command_offset_Nm;
  c.sensor_offset_Nm = sensor_offset_Nm;
  return c;
}

// Motor mode, then one command tick (kp 0, kd given, tau_ff given); returns the reported torque.
double CommandTick(MitActuator& a, double kd, double tau_ff) {
  const drivers::MitRanges& ranges = a.config().wiring.ranges;
  FrameOutbox out;
  a.Receive(testing::SpecialFrame(5, drivers::MitFrameKind::kEnterMotorMode, ranges));
  a.BeginTick();
  a.BeforeStep(kH);
  a.AfterStep();
  a.Reply(kH, &out);
  out = FrameOutbox{};
  a.Receive(testing::CommandFrame(5, hal::JointCommand{0.0, 0.0, 0.0, kd, tau_ff}, ranges));
  a.BeginTick();
  a.BeforeStep(kH);
  a.AfterStep();
  a.Reply(kH, &out);
  drivers::MitReply r;
  EXPECT_EQ(out.size(), 1u);
  EXPECT_EQ(drivers::DecodeMitReply(out.frames()[0].data.data(), out.frames()[0].len, ranges, &r), Status::kOk);
  return r.tau_Nm;
}

TEST(TorqueOffset, CommandOffsetActsThroughTheLawSensorOffsetOnlyOnTheReply) {
  // Explicit law, kp = kd = 0: the joint gets tau_ff + command offset; the reply adds the sensor offset.
  testing::ScriptedJoint j;
  MitActuator a(Config(/*implicit_law=*/false, 10.0, -10.0), &j);
  const double reported = CommandTick(a, 0.0, 3.0);
  ASSERT_EQ(j.drive, Drive::kTorque);
  const double tau_ff = testing::Decoded(testing::CommandFrame(5, hal::JointCommand{0.0, 0.0, 0.0, 0.0, 3.0},
                                                               a.config().wiring.ranges),
                                         a.config().wiring.ranges)
                            .tau_ff_Nm;
  EXPECT_DOUBLE_EQ(j.tau_Nm, tau_ff + 10.0);
  EXPECT_DOUBLE_EQ(a.applied_torque_Nm(), tau_ff + 10.0) << "the true applied torque";
  // Reply quantisation: the MIT torque field's LSB (ranges +-tau_max over 12 bits).
  const double lsb = 2.0 * a.config().wiring.ranges.tau_max_Nm / 4095.0;
  EXPECT_NEAR(reported, tau_ff, lsb) << "+10 N m applied, -10 N m on the sensor";

  // Implicit law: the offset is in the velocity target as feed-forward torque.
  testing::ScriptedJoint k;
  MitActuator b(Config(/*implicit_law=*/true, 10.0, 0.0), &k);
  k.applied_implicit_Nm = 7.0;
  const double reported_b = CommandTick(b, 2.0, 3.0);
  ASSERT_EQ(k.drive, Drive::kImplicit);
  const hal::JointCommand c = testing::Decoded(
      testing::CommandFrame(5, hal::JointCommand{0.0, 0.0, 0.0, 2.0, 3.0}, b.config().wiring.ranges), b.config().wiring.ranges);
  EXPECT_NEAR(k.v_target_radps * k.gain_Nms,
              c.kp_Nm_per_rad * (c.q_rad - k.q_rad) + c.kd_Nms_per_rad * c.qd_radps + c.tau_ff_Nm + 10.0, 1e-9);
  EXPECT_NEAR(reported_b, 7.0, lsb) << "no sensor offset: the plant's torque";
}

TEST(TorqueOffset, NonFiniteOffsetsAreRefused) {
  MitActuatorConfig c = Config(true, std::numeric_limits<double>::quiet_NaN(), 0.0);
  EXPECT_NE(CheckMitActuatorConfig(c), "");
  c = Config(true, 0.0, std::numeric_limits<double>::infinity());
  EXPECT_NE(CheckMitActuatorConfig(c), "");
  EXPECT_EQ(CheckMitActuatorConfig(Config(true, 10.0, -10.0)), "");
}

}  // namespace
}  // namespace fw::sim::devices
