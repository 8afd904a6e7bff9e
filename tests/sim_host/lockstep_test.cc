// lockstep_test.cc: whole-loop tests of the host simulation: the 10 s hold-posture stand,
// bit-identical logs, push impulses, sensor consistency with the plant, bus load.
#include "sim_host/lockstep_runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "drivers/bus_load.h"
#include "drivers/wiring.h"

namespace fw::sim {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void RunToEnd(LockstepRunner* r) {
  while (!r->finished()) r->Tick();
}

// The acceptance run: the default scenario (flat ground, 10 s) with the firmware's
// hold-posture mode. Run once; the other checks below reuse its end state.
TEST(Lockstep, HoldPostureStandsTenSecondsOnFlatGround) {
  SimOptions o;  // the sim binary's defaults: flat ground, hold posture
  LockstepRunner r;
  std::string error;
  ASSERT_TRUE(r.Init(o, &error)) << error;
  // Sensor means over the last second (the contact solver jitters from step to step).
  Vec3 accel_sum = Vec3::Zero(), gyro_sum = Vec3::Zero();
  double fz_sum = 0.0, fz_left_sum = 0.0;
  Vec2 cop_ft_sum = Vec2::Zero(), cop_plant_sum = Vec2::Zero();
  const int sole_links[2] = {r.robot().FindLink("l_sole"), r.robot().FindLink("r_sole")};
  int n = 0;
  while (!r.finished()) {
    r.Tick();
    if (r.time_s() <= 9.0 + 1e-9) continue;
    const hal::SensorFrame& f = r.last_sensors();
    accel_sum += Vec3(f.imu.accel_mps2[0], f.imu.accel_mps2[1], f.imu.accel_mps2[2]);
    gyro_sum += Vec3(f.imu.gyro_radps[0], f.imu.gyro_radps[1], f.imu.gyro_radps[2]);
    fz_sum += f.foot_wrench[0].force_N[2] + f.foot_wrench[1].force_N[2];
    fz_left_sum += f.foot_wrench[0].force_N[2];
    // Centre of pressure from the two F/T sensors (sole frame: p = (-ty, tx) / fz, mapped to
    // the world by the sole pose) against the plant's contact points.
    Vec3 moment = Vec3::Zero();
    double fz = 0.0;
    for (int foot = 0; foot < 2; ++foot) {
      const hal::WrenchMeasurement& w = f.foot_wrench[foot];
      const Vec3 p_sole(-w.torque_Nm[1] / w.force_N[2], w.torque_Nm[0] / w.force_N[2], 0.0);
      moment += w.force_N[2] * (r.world().LinkPose(sole_links[foot]) * p_sole);
      fz += w.force_N[2];
    }
    cop_ft_sum += (moment / fz).head<2>();
    Vec2 cop;
    double fz_plant = 0.0;
    EXPECT_TRUE(r.world().CenterOfPressure(&cop, &fz_plant));
    cop_plant_sum += cop;
    ++n;
  }
  const RunStats& s = r.stats();
  EXPECT_EQ(s.ticks, 10000);
  EXPECT_NEAR(r.time_s(), 10.0, 1e-12);
  // Pelvis height within 2 cm of its start, and no joint at a limit, at any tick.
  EXPECT_LT(s.max_pelvis_dev_m, 0.02);
  EXPECT_EQ(s.limit_hit_ticks, 0) << s.first_limit_joint << " at " << s.first_limit_t_s << " s";
  EXPECT_EQ(r.behaviour().phase(), behaviour::HoldPosture::Phase::kHolding);
  EXPECT_EQ(r.runtime().stats().controller_errors, 0u);
  EXPECT_EQ(r.runtime().stats().receive_errors, 0u);
  EXPECT_EQ(r.runtime().stats().send_errors, 0u);
  // The robot loop ran: motors enabled in cycle 1, once every actuator answered cycle 0's
  // frames, and no safety trip.
  EXPECT_EQ(r.runtime().stats().start_cycle, 1u);
  EXPECT_FALSE(r.runtime().safety().tripped());
  // Only tick 0 (before any actuator answered) has stale joints.
  EXPECT_EQ(s.stale_joint_samples, static_cast<std::int64_t>(r.num_joints()));

  // The firmware's view agrees with the plant. Joints: encoder + MIT quantisation.
  const hal::SensorFrame& fw = r.last_sensors();
  for (std::size_t i = 0; i < r.num_joints(); ++i) {
    EXPECT_NEAR(fw.joints[i].q_rad, r.world().JointPosition(r.plant_joint(i)), 2.0 * M_PI / 262144.0 + 25.0 / 65535.0);
  }
  // Standing still, the mean momentum rate is ~0 (the CoM moves less than 1 mm in that second),
  // so the F/T vertical forces carry the weight (1 %; noise 1 N, bias-free) ...
  ASSERT_EQ(n, 1000);
  const double weight_N = r.world().robot_mass_kg() * 9.81;
  EXPECT_NEAR(fz_sum / n, weight_N, 0.01 * weight_N);
  EXPECT_GT(fz_left_sum / n, 0.3 * weight_N) << "both feet carry load";
  EXPECT_LT(fz_left_sum / n, 0.7 * weight_N) << "both feet carry load";
  // ... and the IMU reads the specific force +g (pelvis nearly level; bias sigma 0.02 m/s^2
  // per axis, tolerance 5 sigma) and no rotation (bias sigma 1e-3 rad/s).
  EXPECT_LT((cop_ft_sum / n - cop_plant_sum / n).norm(), 0.003) << "F/T centre of pressure within 3 mm";
  const Vec3 accel = accel_sum / n, gyro = gyro_sum / n;
  EXPECT_NEAR(accel.norm(), 9.81, 0.1);
  EXPECT_GT(accel.z(), 9.7);
  EXPECT_LT(gyro.norm(), 0.01);
  EXPECT_GT(fw.imu.quat_wxyz[0], 0.99);
  EXPECT_FALSE(fw.imu.freshness.stale);
  // The centre of mass stays above the support polygon (between and within the feet).
  const Vec3 com = r.world().CenterOfMass();
  const Iso3 l = r.world().LinkPose(r.robot().FindLink("l_sole"));
  const Iso3 rs = r.world().LinkPose(r.robot().FindLink("r_sole"));
  EXPECT_GT(com.y(), rs.translation().y());
  EXPECT_LT(com.y(), l.translation().y());
  EXPECT_LT(std::abs(com.x() - 0.5 * (l.translation().x() + rs.translation().x())), 0.13) << "half a foot length";
  // Measured bus load = the worst-case model of drivers/bus_load for the same wiring and rate.
  std::array<drivers::BusLoad, hal::kMaxBuses> load{};
  ASSERT_EQ(drivers::ComputeBusLoad(drivers::DefaultWiring(), 1000.0, &load), Status::kOk);
  for (std::size_t b = 0; b < s.num_buses; ++b) EXPECT_NEAR(s.bus_load[b], load[b].load, 1e-9) << b;
}

SimOptions ShortRun(std::uint64_t seed, const std::string& log) {
  SimOptions o;
  o.duration_s = 0.8;
  o.seed = seed;
  o.log_path = log;
  o.log_rate_Hz = 1000.0;
  o.log_precision = 17;
  o.pushes.push_back(PushSpec{0.3, 0.05, "utorso", Vec3(40.0, -80.0, 0.0)});
  return o;
}

TEST(Lockstep, SameSeedAndOptionsGiveIdenticalLogBytes) {
  const std::string dir = ::testing::TempDir();
  std::string error;
  for (const std::string name : {"a.csv", "b.csv", "c.csv"}) {
    LockstepRunner r;
    ASSERT_TRUE(r.Init(ShortRun(name == "c.csv" ? 2 : 7, dir + name), &error)) << error;
    RunToEnd(&r);
    ASSERT_TRUE(r.Finish(&error)) << error;
  }
  const std::string a = ReadFile(dir + "a.csv"), b = ReadFile(dir + "b.csv"), c = ReadFile(dir + "c.csv");
  ASSERT_GT(a.size(), 100000u) << "801 rows of about 150 columns";
  EXPECT_TRUE(a == b) << "two runs with seed 7 differ";
  EXPECT_FALSE(a == c) << "the seed has no effect";
  // Header and first row.
  const std::string header = a.substr(0, a.find('\n'));
  for (const char* col : {"t,", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz", "com_x",
                          "com_y", "com_z", "l_foot_fz", "r_foot_fz", "q_l_leg_kny", "qd_l_leg_kny", "tau_l_leg_kny"}) {
    EXPECT_NE(header.find(col), std::string::npos) << col;
  }
}

TEST(Lockstep, PushImpulseEqualsTheMomentumChangeOfTheFloatingRobot) {
  // No ground, no gravity: only the pushes change the total linear momentum (joint, motor and
  // friction forces are internal). 200 N for 0.1 s and a second push overlapping it.
  SimOptions o;
  o.terrain = "space";
  o.gravity_mps2 = 0.0;
  o.duration_s = 0.6;
  o.pushes.push_back(PushSpec{0.2, 0.1, "pelvis", Vec3(0.0, 200.0, 0.0)});
  o.pushes.push_back(PushSpec{0.25, 0.05, "l_hand", Vec3(-50.0, 0.0, 30.0)});
  LockstepRunner r;
  std::string error;
  ASSERT_TRUE(r.Init(o, &error)) << error;
  while (r.time_s() < 0.1 - 1e-9) r.Tick();
  const Vec3 p0 = r.world().LinearMomentum();
  EXPECT_LT(p0.norm(), 1e-9) << "at rest before the pushes";
  RunToEnd(&r);
  const Vec3 dp = r.world().LinearMomentum() - p0;
  const Vec3 expected(-50.0 * 0.05, 200.0 * 0.1, 30.0 * 0.05);  // F * dt, N s
  EXPECT_LT((r.stats().push_impulse_Ns - expected).norm(), 1e-9) << "pushes cover whole steps";
  EXPECT_LT((dp - expected).norm(), 1e-6) << dp.transpose();
  // The centre of mass moves with the momentum: v = p / m after the pushes.
  const double m = r.world().robot_mass_kg();
  EXPECT_NEAR(dp.y() / m, 20.0 / m, 1e-9);
}

TEST(Lockstep, MassScaleChangesThePlantOnly) {
  SimOptions o;
  o.duration_s = 0.01;
  o.mass_scales.push_back(MassScale{"r_hand", 1.5});
  LockstepRunner r, nominal;
  std::string error;
  ASSERT_TRUE(r.Init(o, &error)) << error;
  ASSERT_TRUE(nominal.Init(SimOptions{}, &error)) << error;
  EXPECT_NEAR(r.world().robot_mass_kg() - nominal.world().robot_mass_kg(), 0.5 * 0.5839, 1e-9)
      << "r_hand is 0.5839 kg in the URDF";
  SimOptions bad;
  bad.mass_scales.push_back(MassScale{"no_such_link", 2.0});
  LockstepRunner b;
  EXPECT_FALSE(b.Init(bad, &error));
  EXPECT_NE(error.find("no_such_link"), std::string::npos);
}

}  // namespace
}  // namespace fw::sim
