// ik_oracle_test.cc: the IK QPs of closed IK runs (hands through the torso, across each other,
// out of reach, below a Cartesian limit: collision rows, limit rows and joint bounds active)
// solved again by cvxopt (tests/firmware/ik/oracle/solve_qps.py, /usr/bin/python3): the same
// objective within 1e-7 relative and the same velocities within 1e-5 rad/s. Host only.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "firmware/ik/inverse_kinematics.h"
#include "tests/firmware/ik/ik_test_support.h"

namespace fw::ik {
namespace {

Vec3 FramePos(const RobotDynamics& d, int frame) {
  Mat3 r;
  Vec3 p;
  (void)d.FramePlacement(frame, &r, &p);
  return p;
}

void WriteProblem(const IkProblem& p, std::FILE* f) {
  const int n = p.n;
  std::fprintf(f, "%d %d\n", n, p.mi);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) std::fprintf(f, "%.17g ", p.G(i, j));
  for (int j = 0; j < n; ++j) std::fprintf(f, "%.17g ", p.g[j]);
  for (int i = 0; i < p.mi; ++i)
    for (int j = 0; j < n; ++j) std::fprintf(f, "%.17g ", p.CI(i, j));
  for (int i = 0; i < p.mi; ++i) std::fprintf(f, "%.17g ", p.ci[i]);
  for (int j = 0; j < n; ++j) std::fprintf(f, "%.17g ", p.lower[j]);  // printf writes -inf / inf
  for (int j = 0; j < n; ++j) std::fprintf(f, "%.17g ", p.upper[j]);
  std::fprintf(f, "\n");
}

struct Solved {
  double objective;
  std::vector<double> x;
  int active;
};

TEST(IkOracle, MatchesCvxoptOnProblemsWithActiveConstraints) {
  static InverseKinematicsQp ik;
  IkParams params;
  ASSERT_EQ(MakeDefaultIkParams(&params), Status::kOk);
  CartesianLimit lim;
  lim.frame = params.hand_frames[0];
  ASSERT_EQ(params.cartesian_limits.PushBack(lim), Status::kOk);  // bound set per case below
  const std::string dir = ::testing::TempDir();
  const std::string in_path = dir + "/ik_oracle_in.txt", out_path = dir + "/ik_oracle_out.txt";
  std::FILE* f = std::fopen(in_path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::vector<Solved> ours;
  for (int c = 0; c < 4; ++c) {
    static RobotDynamics d;
    const ConfigVec q0 = test::StandingConfiguration();
    (void)d.ComputeKinematics(q0);
    params.cartesian_limits[0].lower_m.z() = c == 3 ? FramePos(d, params.hand_frames[0]).z() - 0.04 : -kInfinity;
    ASSERT_EQ(ik.Configure(params), Status::kOk);
    ASSERT_EQ(ik.Reset(q0), Status::kOk);
    IkTargets t;
    t.com_pos_m = d.CoM();
    Vec3 p;
    (void)d.FramePlacement(params.pelvis_frame, &t.pelvis_rot, &p);
    (void)d.FramePlacement(params.torso_frame, &t.torso_rot, &p);
    t.joint_q_ref_rad = q0.tail<kNumJoints>();
    const Vec3 lh = FramePos(d, params.hand_frames[0]), rh = FramePos(d, params.hand_frames[1]);
    t.hand[0].track_orientation = t.hand[1].track_orientation = false;
    if (c == 0) {
      t.hand[1].active = true;
      t.hand[1].pos_m = FramePos(d, params.torso_frame) + Vec3(-0.05, 0.1, 0.3);
    } else if (c == 1) {
      t.hand[0].active = t.hand[1].active = true;
      const Vec3 mid = 0.5 * (lh + rh) + Vec3(0.35, 0.0, 0.25);
      t.hand[0].pos_m = mid + Vec3(0.0, -0.15, 0.0);
      t.hand[1].pos_m = mid + Vec3(0.0, 0.15, 0.0);
    } else if (c == 2) {
      t.hand[1].active = true;
      t.hand[1].pos_m = rh + Vec3(1.2, -0.6, 0.3);
    } else {
      t.hand[0].active = true;
      t.hand[0].pos_m = lh + Vec3(0.2, 0.0, -0.3);
    }
    IkOutput out;
    IkContactMeasurement cm;
    for (int k = 0; k < 2500; ++k) {
      ASSERT_EQ(ik.Step(t, cm, &out), Status::kOk);
      if (k % 125 != 124) continue;
      WriteProblem(ik.problem(), f);
      ours.push_back({ik.result().objective - ik.problem().objective_constant,
                      std::vector<double>(ik.result().x.data(), ik.result().x.data() + kNv),
                      static_cast<int>(ik.result().active.size())});
    }
  }
  std::fclose(f);
  const std::string cmd = "/usr/bin/python3 tests/firmware/ik/oracle/solve_qps.py " + in_path + " " + out_path;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out_path);
  int with_active = 0;
  double worst_x = 0.0, worst_f = 0.0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    double fo = 0.0;
    ASSERT_TRUE(static_cast<bool>(in >> fo)) << "oracle output ends at problem " << i;
    double dx = 0.0;
    for (int j = 0; j < kNv; ++j) {
      double xj = 0.0;
      in >> xj;
      dx = std::fmax(dx, std::fabs(xj - ours[i].x[static_cast<std::size_t>(j)]));
    }
    const double df = std::fabs(fo - ours[i].objective) / std::fmax(1.0, std::fabs(fo));
    worst_x = std::fmax(worst_x, dx);
    worst_f = std::fmax(worst_f, df);
    EXPECT_LT(dx, 1e-5) << "problem " << i;
    EXPECT_LT(df, 1e-7) << "problem " << i << " ours " << ours[i].objective << " cvxopt " << fo;
    // Ours is optimal: never worse than the oracle beyond its tolerance.
    EXPECT_LE(ours[i].objective, fo + 1e-9 * std::fmax(1.0, std::fabs(fo)));
    if (ours[i].active > 0) ++with_active;
  }
  std::printf("IK oracle: %zu problems (%d with active constraints), worst |dx| %.2e, objective %.2e\n",
              ours.size(), with_active, worst_x, worst_f);
  EXPECT_EQ(ours.size(), 80u);
  EXPECT_GT(with_active, 30);
}

}  // namespace
}  // namespace fw::ik
