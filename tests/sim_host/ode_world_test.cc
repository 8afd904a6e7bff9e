// ode_world_test.cc: the ODE plant against independent references: forward kinematics of the
// URDF, joint sign conventions, mass, and a wire-level actuator holding a pendulum against
// gravity (static equilibrium kp (q_d - q) = m g l sin q, solved by Newton's method).
#include "sim_host/ode_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "drivers/mit_protocol.h"
#include "sim_host/device_models.h"
#include "sim_host/lockstep_runner.h"
#include "sim_host/robot_description.h"

namespace fw::sim {
namespace {

RobotDescription Atlas() {
  RobotDescription d;
  std::string error;
  EXPECT_TRUE(RobotDescription::Load(DefaultUrdfPath(), &d, &error)) << error;
  return d;
}

TEST(OdeWorld, BodiesMergeFixedLinksAndKeepTheTotalMass) {
  const RobotDescription d = Atlas();
  OdeWorld w;
  std::string error;
  ASSERT_TRUE(w.Build(d, WorldOptions{}, &error)) << error;
  // 31 bodies: the floating base and one per actuated joint (sole, camera, palm frames merged).
  EXPECT_EQ(w.num_bodies(), 31);
  EXPECT_NEAR(w.robot_mass_kg(), d.total_mass_kg(), 1e-9);
  EXPECT_NEAR(d.total_mass_kg(), 174.308, 1e-3) << "firmware/robot/NOTICE.md: 174.31 kg";
  EXPECT_EQ(w.body_of_link(d.FindLink("l_sole")), w.body_of_link(d.FindLink("l_foot")));
}

TEST(OdeWorld, JointPositionsAndLinkPosesMatchTheUrdfKinematics) {
  const RobotDescription d = Atlas();
  OdeWorld w;
  std::string error;
  WorldOptions o;
  o.gravity_mps2 = 0.0;
  ASSERT_TRUE(w.Build(d, o, &error)) << error;
  std::vector<double> q(d.joints().size(), 0.0);
  for (std::size_t j = 0; j < q.size(); ++j) {
    const JointDesc& jd = d.joints()[j];
    if (jd.moving()) q[j] = 0.5 * (jd.lower + jd.upper) + 0.2 * std::sin(3.0 * j) * (jd.upper - jd.lower) * 0.5;
  }
  Iso3 base = Iso3::Identity();
  base.linear() = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  base.translation() = Vec3(0.1, -0.2, 1.3);
  w.SetRobotState(base, q);
  std::vector<Iso3> fk;
  d.LinkPoses(base, q, &fk);
  for (std::size_t j = 0; j < q.size(); ++j) {
    if (d.joints()[j].moving()) {
      EXPECT_NEAR(w.JointPosition(static_cast<int>(j)), q[j], 1e-12) << d.joints()[j].name;
    }
  }
  for (std::size_t l = 0; l < d.links().size(); ++l) {
    const Iso3 p = w.LinkPose(static_cast<int>(l));
    EXPECT_LT((p.translation() - fk[l].translation()).norm(), 1e-12) << d.links()[l].name;
    EXPECT_LT((p.linear() - fk[l].linear()).norm(), 1e-12) << d.links()[l].name;
  }
}

TEST(OdeWorld, PositiveJointTorqueAcceleratesTheJointPositively) {
  const RobotDescription d = Atlas();
  OdeWorld w;
  std::string error;
  WorldOptions o;
  o.gravity_mps2 = 0.0;
  ASSERT_TRUE(w.Build(d, o, &error)) << error;
  // Mid-range posture, away from every stop (r_arm_elx, for one, has its upper stop at 0).
  std::vector<double> mid(d.joints().size(), 0.0);
  for (std::size_t j = 0; j < mid.size(); ++j) {
    if (d.joints()[j].moving()) mid[j] = 0.5 * (d.joints()[j].lower + d.joints()[j].upper);
  }
  for (const char* name : {"l_leg_kny", "r_arm_elx", "back_bkz", "l_arm_wry2"}) {
    OdeWorld fresh;
    ASSERT_TRUE(fresh.Build(d, o, &error));
    fresh.SetRobotState(Iso3::Identity(), mid);
    const int j = d.FindJoint(name);
    fresh.AddJointEffort(j, 1.0);
    fresh.Step();
    EXPECT_GT(fresh.JointVelocity(j), 0.0) << name;
    EXPECT_GT(fresh.JointPosition(j), mid[j]) << name;
  }
}

// A 1000 kg block on the ground with a 1 kg point-like link hanging 0.5 m below a y-axis hinge.
constexpr char kPendulumUrdf[] = R"(<?xml version="1.0"?>
<robot name="pendulum">
  <link name="base">
    <inertial><origin xyz="0 0 0"/><mass value="1000"/><inertia ixx="100" ixy="0" ixz="0" iyy="100" iyz="0" izz="100"/></inertial>
    <collision name="base_box"><origin xyz="0 0 0"/><geometry><box size="1 1 0.2"/></geometry></collision>
  </link>
  <link name="arm">
    <inertial><origin xyz="0 0 -0.5"/><mass value="1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="swing" type="revolute">
    <parent link="base"/><child link="arm"/><origin xyz="0 0 1.0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="40" velocity="10"/>
  </joint>
</robot>
)";

struct PendulumResult {
  double q = 0.0, q_reported = 0.0, tau_reported = 0.0, tau_applied = 0.0;
  hal::JointCommand decoded;
};

PendulumResult RunPendulum(bool implicit_law, int latency_ticks) {
  const std::string path = ::testing::TempDir() + "/pendulum.urdf";
  std::ofstream(path) << kPendulumUrdf;
  RobotDescription d;
  std::string error;
  EXPECT_TRUE(RobotDescription::Load(path, &d, &error)) << error;
  OdeWorld w;
  WorldOptions o;
  o.dt_s = 0.001;
  o.gravity_mps2 = 9.81;
  // A converged solver, so the oracle comparison is about the actuator, not QuickStep's
  // residual (at 20 iterations the 1000:1 mass ratio leaves a 0.1 rad/s jitter).
  o.iterations = 200;
  o.sor = 1.0;
  EXPECT_TRUE(w.Build(d, o, &error)) << error;
  w.AddGroundPlane();
  Iso3 base = Iso3::Identity();
  base.translation() = Vec3(0, 0, 0.1);
  w.SetRobotState(base, std::vector<double>(d.joints().size(), 0.0));

  drivers::DeviceWiring dw;
  dw.name = "swing";
  dw.can_id = 3;
  dw.ranges.q_min_rad = -12.5;
  dw.ranges.q_max_rad = 12.5;
  dw.ranges.kp_max_Nm_per_rad = 500;
  dw.ranges.kd_max_Nms_per_rad = 20;
  dw.ranges.tau_min_Nm = -40;
  dw.ranges.tau_max_Nm = 40;
  const drivers::BusConfig bus{"b", false, {1000000, 1000000}};
  ActuatorModelOptions ao;
  ao.implicit_law = implicit_law;
  ao.latency_ticks = latency_ticks;
  const int joint = d.FindJoint("swing");
  ActuatorModel act(dw, bus, 0, joint, 40.0, ao);

  const hal::JointCommand cmd{0.6, 0.0, 50.0, 2.0, 0.0};
  drivers::MitPayload payload{};
  PendulumResult r;
  std::vector<hal::CanFrame> replies;
  for (int tick = 0; tick < 4000; ++tick) {
    hal::CanFrame f = drivers::FrameForBus(bus, dw.can_id, 8);
    if (tick == 0) {
      payload = drivers::EncodeMitSpecial(drivers::MitFrameKind::kEnterMotorMode, dw.ranges);
    } else {
      EXPECT_EQ(drivers::EncodeMitCommand(cmd, dw.ranges, &payload), fw::Status::kOk);
    }
    std::memcpy(f.data.data(), payload.data(), 8);
    EXPECT_TRUE(act.Receive(f));
    act.BeginTick(w);
    if (latency_ticks == 1 && tick == 1) {
      act.BeforeStep(w, 0.001);
      EXPECT_EQ(act.applied_torque_Nm(), 0.0) << "a one-tick-late command is not active yet";
      w.Step();
      act.AfterStep(w, 0.001);
    } else {
      act.BeforeStep(w, 0.001);
      w.Step();
      act.AfterStep(w, 0.001);
    }
    replies.clear();
    act.Reply(w, 0.001, &replies);
    EXPECT_EQ(replies.size(), 1u) << "one reply per received frame";
  }
  drivers::MitDecodedCommand dec;
  EXPECT_EQ(drivers::DecodeMitCommand(payload.data(), 8, dw.ranges, &dec), fw::Status::kOk);
  drivers::MitReply rep;
  EXPECT_EQ(drivers::DecodeMitReply(replies[0].data.data(), replies[0].len, dw.ranges, &rep), Status::kOk);
  EXPECT_EQ(rep.actuator_id, 3);
  r.q = w.JointPosition(joint);
  r.q_reported = rep.q_rad;
  r.tau_reported = rep.tau_Nm;
  r.tau_applied = act.applied_torque_Nm();
  r.decoded = dec.cmd;
  return r;
}

// At rest (qd = 0) the law gives kp (q_d - q) + kd qd_d + tau_ff, balanced by the gravity
// torque m g l sin q of a mass hanging along -z. The decoded command is used: the MIT codes for
// qd_d = 0 and tau_ff = 0 are mid-range codes that decode to 0.016 rad/s and 0.0098 N m.
double Equilibrium(const hal::JointCommand& c, double mgl) {
  const double offset = c.kd_Nms_per_rad * c.qd_radps + c.tau_ff_Nm;
  double q = c.q_rad;
  for (int i = 0; i < 50; ++i) {
    q -= (c.kp_Nm_per_rad * (c.q_rad - q) + offset - mgl * std::sin(q)) / (-c.kp_Nm_per_rad - mgl * std::cos(q));
  }
  return q;
}

TEST(ActuatorModel, HoldsAPendulumAtTheStaticEquilibriumOfItsImpedanceLaw) {
  for (bool implicit_law : {true, false}) {
    const PendulumResult r = RunPendulum(implicit_law, 0);
    // The law uses the decoded command (MIT quantisation) and the 18-bit encoder.
    const double mgl = 1.0 * 9.81 * 0.5;
    const double q_star = Equilibrium(r.decoded, mgl);
    EXPECT_NEAR(r.q, q_star, 5e-5) << (implicit_law ? "implicit" : "explicit");
    EXPECT_GT(std::abs(r.decoded.q_rad - q_star), 0.04) << "gravity visibly deflects the joint";
    // The reply: position within encoder + MIT quantisation, torque = the gravity load.
    EXPECT_NEAR(r.q_reported, r.q, 2.0 * M_PI / 262144.0 + 0.5 * 25.0 / 65535.0);
    // Explicit law: its finite-difference velocity jitters by one encoder count per step, so
    // its torque by kd * 2 pi / 2^18 / 1 ms = 0.048 N m.
    const double tau_tol = implicit_law ? 2e-3 : 0.1;
    EXPECT_NEAR(r.tau_applied, mgl * std::sin(q_star), tau_tol);
    EXPECT_NEAR(r.tau_reported, mgl * std::sin(q_star), 0.5 * 80.0 / 4095.0 + tau_tol);
  }
}

TEST(ActuatorModel, OneTickLatencyDelaysTheCommandButNotTheEquilibrium) {
  const PendulumResult r = RunPendulum(true, 1);
  const double q_star = Equilibrium(r.decoded, 9.81 * 0.5);
  EXPECT_NEAR(r.q, q_star, 5e-5);
}

}  // namespace
}  // namespace fw::sim
