// joint_level_test.cc: the Eq. 3.46 servo law on the actuator command, Eq. 4.1 integration,
// actuator-space gain conversion (Eq. 3.47-3.54) on synthetic transmissions, Eq. 3.56.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware/joint/actuator_gains.h"
#include "firmware/joint/elasticity.h"
#include "firmware/joint/servo_law.h"
#include "firmware/joint/transmission.h"

namespace fw::joint {
namespace {

TEST(ServoLaw, ActuatorCommandReproducesEquation346) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    ServoGains g{std::fabs(u(rng)) * 100, std::fabs(u(rng)) * 10, u(rng), u(rng), u(rng), u(rng), u(rng)};
    const ServoTarget t{u(rng), u(rng), 50 * u(rng)};
    const ServoMeasurement m{u(rng), u(rng), 50 * u(rng)};
    hal::JointCommand c;
    ASSERT_EQ(ServoCommand(g, t, m, &c), Status::kOk);
    // What the actuator applies (hal/command_frame.h) ...
    const double applied = c.kp_Nm_per_rad * (c.q_rad - m.q_rad) + c.kd_Nms_per_rad * (c.qd_radps - m.qd_radps) + c.tau_ff_Nm;
    // ... equals Eq. 3.46 evaluated directly (K_qi = 0), 1e-12 N m.
    const double eq346 = g.kqp_Nm_per_rad * (t.q_rad - m.q_rad) + g.kqd_Nms_per_rad * (t.qd_radps - m.qd_radps) +
                         g.fqd_Nms_per_rad * m.qd_radps + g.fqdd_Nms_per_rad * t.qd_radps +
                         g.ktaup * (t.tau_Nm - m.tau_Nm) + g.ftaud * t.tau_Nm + g.fconst_Nm;
    EXPECT_NEAR(applied, eq346, 1e-12);
  }
}

TEST(ServoLaw, BadInputGivesALimpDefinedCommand) {
  hal::JointCommand c;
  c.kp_Nm_per_rad = 5;
  EXPECT_EQ(ServoCommand(ServoGains{}, ServoTarget{std::nan(""), 0, 0}, ServoMeasurement{0.3, 0, 0}, &c),
            Status::kInvalidInput);
  EXPECT_EQ(c.kp_Nm_per_rad, 0.0);
  EXPECT_EQ(c.tau_ff_Nm, 0.0);
  EXPECT_EQ(c.q_rad, 0.3);
  ServoGains neg;
  neg.kqp_Nm_per_rad = -1.0;
  EXPECT_EQ(ServoCommand(neg, ServoTarget{}, ServoMeasurement{}, &c), Status::kInvalidInput);
}

TEST(DesiredVelocity, Equation41LeakAndIntegration) {
  // Measured rate following the target exactly: a pure integrator of alpha * qdd.
  DesiredVelocityIntegrator i;
  i.Reset(0.2);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(i.Step(3.0, i.value(), 0.001), Status::kOk);
  EXPECT_NEAR(i.value(), 0.2 + 0.95 * 3.0 * 1.0, 1e-9);
  // Measured rate stuck at 0: converges to the fixed point alpha a dt / (1 - alpha).
  i.Reset(0.0);
  for (int k = 0; k < 2000; ++k) EXPECT_EQ(i.Step(3.0, 0.0, 0.001), fw::Status::kOk);
  EXPECT_NEAR(i.value(), 0.95 * 3.0 * 0.001 / 0.05, 1e-12);
  // alpha = 0 follows the measurement, alpha = 1 integrates.
  i.Reset(1.0);
  EXPECT_EQ(i.Step(10.0, 0.5, 0.001, 0.0), fw::Status::kOk);
  EXPECT_EQ(i.value(), 0.5);
  EXPECT_EQ(i.Step(10.0, 0.5, 0.001, 1.0), fw::Status::kOk);
  EXPECT_NEAR(i.value(), 0.51, 1e-15);
  EXPECT_EQ(i.Step(std::nan(""), 0.0, 0.001), Status::kInvalidInput);
  EXPECT_EQ(i.Step(0.0, 0.0, 0.001, 1.5), Status::kInvalidInput);
  EXPECT_NEAR(i.value(), 0.51, 1e-15);
}

// Synthetic linear actuator: a piston between a point at distance a from the joint axis on one
// link and a point at distance b on the other: l(q) = sqrt(a^2 + b^2 - 2ab cos q).
constexpr double kA = 0.05, kB = 0.30;
double PistonLength(double q) { return std::sqrt(kA * kA + kB * kB - 2 * kA * kB * std::cos(q)); }
double PistonLever(double q) { return kA * kB * std::sin(q) / PistonLength(q); }

TEST(Transmission, LeverTableInterpolatesTheAnalyticRatio) {
  LeverTable t;
  t.q_min_rad = 0.3;
  t.q_max_rad = 2.8;
  t.num_samples = 64;
  const double h = (t.q_max_rad - t.q_min_rad) / 63;
  for (int i = 0; i < 64; ++i) t.dl_dq_m_per_rad[static_cast<std::size_t>(i)] = PistonLever(t.q_min_rad + i * h);
  double max_err = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    const double q = t.q_min_rad + (t.q_max_rad - t.q_min_rad) * k / 1000.0;
    double r = 0.0;
    ASSERT_EQ(LeverRatio(t, q, &r), Status::kOk);
    max_err = std::max(max_err, std::fabs(r - PistonLever(q)));
    // The ratio is the derivative of the length: central difference, 1e-8 m/rad.
    EXPECT_NEAR(PistonLever(q), (PistonLength(q + 1e-6) - PistonLength(q - 1e-6)) / 2e-6, 1e-8);
  }
  // Linear interpolation error <= max|f''| h^2 / 8; |f''| < 0.06 m/rad^2 here.
  EXPECT_LT(max_err, 0.06 * h * h / 8.0);
  double r = 0.0;
  ASSERT_EQ(LeverRatio(t, 10.0, &r), Status::kOk);  // clamped
  EXPECT_EQ(r, t.dl_dq_m_per_rad[63]);
  t.num_samples = 1;
  EXPECT_EQ(LeverRatio(t, 1.0, &r), Status::kInvalidInput);
}

TEST(ActuatorGains, SingleActuatorConversionKeepsTheCommandEqual) {
  const ActuatorGains a{100.0, 20.0, 0.002};  // Table 3.4, hip y
  for (double q : {0.5, 1.2, 2.0}) {
    const double lever = PistonLever(q);
    JointGains j;
    ASSERT_EQ(ActuatorToJointGains(a, lever, &j), Status::kOk);
    // Eq. 3.47: K_qd e_qdot == K_ld e_ldot with e_ldot = dl/dq e_qdot.
    const double e_qd = 0.37;
    EXPECT_NEAR(j.kqd * e_qd, a.kld * (lever * e_qd), 1e-12);
    EXPECT_NEAR(j.fqd * e_qd, a.fld * (lever * e_qd), 1e-12);
    // Eq. 3.48: virtual work tau dq = F dl, so e_tau = dl/dq e_F and K_taup e_tau == K_Fp e_F.
    const double e_f = 120.0;
    EXPECT_NEAR(j.ktaup * (lever * e_f), a.kfp * e_f, 1e-12);
  }
  JointGains j;
  EXPECT_EQ(ActuatorToJointGains(a, 0.0, &j), Status::kInvalidInput);
  EXPECT_EQ(j.kqd, 0.0);
}

// Synthetic coupled ankle: two pistons attached at (+-d, 0, -h) on the foot, pivoting about
// pitch (y) then roll (x); l_i = | R(qy, qx) p_i - top_i |, J = dl/dq by central differences.
Vec2 AnkleLengths(double qy, double qx) {
  const Mat3 r = (Eigen::AngleAxisd(qy, Vec3::UnitY()) * Eigen::AngleAxisd(qx, Vec3::UnitX())).toRotationMatrix();
  const Vec3 foot[2] = {Vec3(0.08, 0.04, -0.05), Vec3(0.08, -0.04, -0.05)};
  const Vec3 top[2] = {Vec3(0.05, 0.05, 0.35), Vec3(0.05, -0.05, 0.35)};
  return Vec2((r * foot[0] - top[0]).norm(), (r * foot[1] - top[1]).norm());
}
Mat2 AnkleJacobian(double qy, double qx) {
  const double e = 1e-6;
  Mat2 j;
  j.col(0) = (AnkleLengths(qy + e, qx) - AnkleLengths(qy - e, qx)) / (2 * e);
  j.col(1) = (AnkleLengths(qy, qx + e) - AnkleLengths(qy, qx - e)) / (2 * e);
  return j;
}

TEST(ActuatorGains, CoupledAnkleConversionAndSplit) {
  CoupledTable table;
  table.qy_min_rad = -0.6;
  table.qy_max_rad = 0.6;
  table.qx_min_rad = -0.4;
  table.qx_max_rad = 0.4;
  table.ny = table.nx = 16;
  for (int iy = 0; iy < 16; ++iy) {
    for (int ix = 0; ix < 16; ++ix) {
      table.jac[static_cast<std::size_t>(iy)][static_cast<std::size_t>(ix)] =
          AnkleJacobian(-0.6 + 1.2 * iy / 15, -0.4 + 0.8 * ix / 15);
    }
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Mat2 k_ld;
  k_ld << 30.0, 2.0, 2.0, 30.0;
  Mat2 k_fp;
  k_fp << 0.0025, 0.0001, 0.0001, 0.0025;
  for (int trial = 0; trial < 50; ++trial) {
    const double qy = 0.5 * u(rng), qx = 0.3 * u(rng);
    Mat2 jac;
    ASSERT_EQ(CoupledJacobian(table, qy, qx, &jac), Status::kOk);
    // Table vs analytic Jacobian: bilinear interpolation on a 16x16 grid, 1e-3 m/rad.
    EXPECT_LT((jac - AnkleJacobian(qy, qx)).cwiseAbs().maxCoeff(), 1e-3);
    Mat2 k_qd, k_taup;
    ASSERT_EQ(CoupledVelocityGain(jac, k_ld, &k_qd), Status::kOk);
    ASSERT_EQ(CoupledTorqueGain(jac, k_fp, &k_taup), Status::kOk);
    const Vec2 e_qd(u(rng), u(rng));
    // Eq. 3.51: the actuator command J K_qd e_qdot equals K_ld e_ldot, e_ldot = J e_qdot.
    EXPECT_LT((jac * (k_qd * e_qd) - k_ld * (jac * e_qd)).norm(), 1e-10);
    // Eq. 3.54: K_Fp e_F = J K_taup e_tau with e_tau = J' e_F (Eq. 3.53).
    const Vec2 e_f(100 * u(rng), 100 * u(rng));
    EXPECT_LT((jac * (k_taup * (jac.transpose() * e_f)) - k_fp * e_f).norm(), 1e-10);
    // Eq. 3.52: per-joint diagonal gains plus cross torques reproduce K e exactly.
    Vec2 diag, cross;
    SplitCoupledGain(k_qd, e_qd, &diag, &cross);
    EXPECT_LT((diag.cwiseProduct(e_qd) + cross - k_qd * e_qd).norm(), 1e-12);
  }
  Mat2 out;
  EXPECT_EQ(CoupledVelocityGain(Mat2::Zero(), k_ld, &out), Status::kInvalidInput);
  EXPECT_EQ(out, Mat2::Zero());
}

TEST(Elasticity, Equation356AndTable36) {
  EXPECT_DOUBLE_EQ(CompensateElasticity(0.5, 200.0, 1e-4), 0.48);
  EXPECT_DOUBLE_EQ(ThesisLegCompliance_rad_per_Nm("l_leg_hpz"), 1.0 / 7000.0);
  EXPECT_DOUBLE_EQ(ThesisLegCompliance_rad_per_Nm("r_leg_hpx"), 1.0 / 6000.0);
  EXPECT_DOUBLE_EQ(ThesisLegCompliance_rad_per_Nm("l_leg_kny"), 1e-4);
  EXPECT_DOUBLE_EQ(ThesisLegCompliance_rad_per_Nm("r_leg_akx"), 1e-4);
  EXPECT_EQ(ThesisLegCompliance_rad_per_Nm("l_arm_elx"), 0.0);  // legs only
  EXPECT_EQ(ThesisLegCompliance_rad_per_Nm("back_bky"), 0.0);
}

}  // namespace
}  // namespace fw::joint
