// one_joint_plant_test.cc: the bench's joint plant under the library actuator, frame by frame,
// against closed-form results (steady state under a load, saturated acceleration, terminal
// velocity), special frames, silence and bad frames.
#include "tools/vcan_bench/one_joint_plant.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/sim_host/devices/test_plants.h"

namespace fw::vcan_bench {
namespace {

using sim::devices::FrameOutbox;
using sim::devices::FrameUse;
using sim::devices::MitActuator;

drivers::DeviceWiring Wiring(std::uint16_t id, double tau_max) {
  return sim::devices::testing::ActuatorWiring(id, 0, {tau_max, 10000.0, 300.0, 30.0}, "j");
}
const drivers::BusConfig& kFdBus = sim::devices::testing::kFdBus;

hal::CanFrame Special(std::uint16_t id, drivers::MitFrameKind kind, const drivers::MitRanges& r) {
  return sim::devices::testing::SpecialFrame(id, kind, r);
}
hal::CanFrame Command(std::uint16_t id, const hal::JointCommand& c, const drivers::MitRanges& r) {
  return sim::devices::testing::CommandFrame(id, c, r);
}

// An actuator of the bench on its own plant, answering frame by frame.
struct Joint {
  Joint(const drivers::DeviceWiring& w, const OneJointParams& p)
      : wiring(w), plant(p), actuator(BenchActuatorConfig(wiring, kFdBus, 0), &plant) {}
  FrameUse Answer(const hal::CanFrame& f) {
    out.Clear();
    return AnswerFrame(f, 1e-3, &actuator, &plant, &out);
  }
  drivers::DeviceWiring wiring;
  OneJointPlant plant;
  MitActuator actuator;
  FrameOutbox out;
};

TEST(OneJointPlant, HoldsWithTheSteadyStateErrorOfTheLoad) {
  const OneJointParams p{1.8, 1.8, 45.0, 0.0};
  Joint j(Wiring(3, 900.0), p);
  ASSERT_EQ(j.Answer(Special(3, drivers::MitFrameKind::kEnterMotorMode, j.wiring.ranges)),
            FrameUse::kAccepted);
  const hal::JointCommand hold{0.3, 0.0, 7200.0, 90.0, 0.0};
  const hal::CanFrame cmd = Command(3, hold, j.wiring.ranges);
  drivers::MitDecodedCommand sent;
  ASSERT_EQ(drivers::DecodeMitCommand(cmd.data.data(), 8, j.wiring.ranges, &sent),
            Status::kOk);
  for (int k = 0; k < 3000; ++k) ASSERT_EQ(j.Answer(cmd), FrameUse::kAccepted);
  // At rest kp (q_d - q) + kd qd_d + tau_ff = load, with the command as quantised on the wire
  // (the 12-bit codes have no exact zero: qd_d and tau_ff decode to half an LSB).
  const double q_ss = sent.cmd.q_rad - (p.load_Nm - sent.cmd.kd_Nms_per_rad * sent.cmd.qd_radps -
                                        sent.cmd.tau_ff_Nm) /
                                           sent.cmd.kp_Nm_per_rad;
  EXPECT_NEAR(j.plant.position_rad(), q_ss, 1e-9);
  EXPECT_NEAR(j.plant.velocity_radps(), 0.0, 1e-9);
  EXPECT_NEAR(j.plant.applied_torque_Nm(), p.load_Nm, 1e-6) << "the actuator carries the load";
  EXPECT_NEAR(j.actuator.q_rad(), q_ss, 1e-9) << "ideal encoder";
  ASSERT_EQ(j.out.size(), 1u);
  const hal::CanFrame& reply = j.out.frames()[0];
  drivers::MitReply r;
  ASSERT_EQ(drivers::DecodeMitReply(reply.data.data(), reply.len, j.wiring.ranges, &r),
            Status::kOk);
  EXPECT_EQ(reply.id, 0u);
  EXPECT_EQ(r.actuator_id, 3);
  EXPECT_NEAR(r.q_rad, q_ss, 25.0 / 65535) << "one 16-bit position code";
  EXPECT_NEAR(r.tau_Nm, p.load_Nm, 1800.0 / 4095) << "one 12-bit torque code";
}

TEST(OneJointPlant, ASaturatedCommandAcceleratesAtPeakTorque) {
  const OneJointParams p{0.5, 2.0, 10.0, 0.0};
  Joint j(Wiring(1, 100.0), p);
  j.Answer(Special(1, drivers::MitFrameKind::kEnterMotorMode, j.wiring.ranges));  // one limp step
  const double v0 = j.plant.velocity_radps();
  EXPECT_NEAR(v0, 1e-3 * -10.0 / (0.5 + 1e-3 * 2.0), 1e-12) << "limp until the first command";
  j.Answer(Command(1, hal::JointCommand{10.0, 0.0, 10000.0, 0.0, 0.0}, j.wiring.ranges));
  EXPECT_DOUBLE_EQ(j.plant.applied_torque_Nm(), 100.0);
  EXPECT_DOUBLE_EQ(j.actuator.applied_torque_Nm(), 100.0);
  // Backward Euler with the torque fixed at the limit: v1 = (J/h v0 + tau - load) / (J/h + b).
  EXPECT_NEAR(j.plant.velocity_radps(), (0.5 / 1e-3 * v0 + 100.0 - 10.0) / (0.5 / 1e-3 + 2.0),
              1e-12);
}

TEST(OneJointPlant, LimpItFallsToTheTerminalVelocityOfItsLoad) {
  const OneJointParams p{0.05, 2.0, 5.0, 0.0};
  Joint j(Wiring(1, 100.0), p);
  const hal::CanFrame exit = Special(1, drivers::MitFrameKind::kExitMotorMode, j.wiring.ranges);
  for (int k = 0; k < 2000; ++k) j.Answer(exit);
  EXPECT_FALSE(j.actuator.motor_on());
  EXPECT_NEAR(j.plant.velocity_radps(), -p.load_Nm / p.viscous_Nms, 1e-9) << "b v = -load";
  EXPECT_EQ(j.plant.applied_torque_Nm(), 0.0);
}

TEST(OneJointPlant, SpecialFramesSilenceAndBadFrames) {
  Joint j(Wiring(2, 100.0), OneJointParams{0.1, 0.1, 0.0, 0.7});
  EXPECT_EQ(j.Answer(Special(2, drivers::MitFrameKind::kSetZero, j.wiring.ranges)),
            FrameUse::kAccepted);
  EXPECT_NEAR(j.actuator.q_rad(), 0.0, 1e-12) << "set zero: the current position reads 0";
  EXPECT_EQ(j.out.size(), 1u) << "special frames are answered";
  j.Answer(Special(2, drivers::MitFrameKind::kEnterMotorMode, j.wiring.ranges));
  EXPECT_TRUE(j.actuator.motor_on());
  sim::devices::WireFaults silent;
  silent.silent = true;
  ASSERT_TRUE(j.actuator.SetFaults(silent));
  EXPECT_EQ(j.Answer(Command(2, hal::JointCommand{0.1, 0.0, 50.0, 1.0, 0.0}, j.wiring.ranges)),
            FrameUse::kAccepted);
  EXPECT_EQ(j.out.size(), 0u) << "a silent actuator does not answer ...";
  EXPECT_GT(j.actuator.last_command().kp_Nm_per_rad, 0.0) << "... but still obeys";
  EXPECT_GT(j.actuator.q_rad(), 0.0);
  ASSERT_TRUE(j.actuator.SetFaults(sim::devices::WireFaults{}));
  EXPECT_EQ(j.Answer(drivers::FrameForBus(kFdBus, 2, 5)), FrameUse::kMalformed);
  EXPECT_EQ(j.out.size(), 0u);
  EXPECT_EQ(j.Answer(Special(3, drivers::MitFrameKind::kSetZero, j.wiring.ranges)),
            FrameUse::kNotAddressed);
  EXPECT_EQ(j.actuator.bad_frames(), 1u);
  EXPECT_EQ(j.actuator.frames_received(), 3u);
  EXPECT_EQ(j.actuator.replies_sent(), 2u);
  EXPECT_EQ(j.actuator.fault_counters().silenced, 1u);
}

TEST(PlantForActuator, ScalesWithThePeakTorque) {
  drivers::MitRanges r;
  r.tau_min_Nm = -900.0;
  r.tau_max_Nm = 900.0;
  const OneJointParams p = PlantForActuator(r);
  EXPECT_DOUBLE_EQ(p.inertia_kgm2, 1.8);
  EXPECT_DOUBLE_EQ(p.load_Nm, 45.0);
  EXPECT_DOUBLE_EQ(p.viscous_Nms, 1.8);
}

}  // namespace
}  // namespace fw::vcan_bench
