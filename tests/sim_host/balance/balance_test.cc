// balance_test.cc: the whole-body balance scenarios of issue 6 in the ODE simulation, asserting
// physical outcomes from the plant's ground truth: 30 s standing, CoM shift over the left foot
// and back, 10 cm squat, 5 s on one foot, 30 N s pushes front/back/left/right, hands 3.5 kg
// heavier with the CoM compensation on and off; on every tick the ID solution satisfies its
// constraints, the commands stay continuous through contact changes, and the firmware half of
// the loop allocates nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/sim_host/balance/balance_run.h"

namespace fw::sim::balance_test {
namespace {

constexpr double kMg = 174.31 * 9.81;  // N (plant mass with the nominal hands)

SimOptions Scenario(const char* name, double duration_s) {
  SimOptions o;
  o.scenario = name;
  o.duration_s = duration_s;
  o.quiet = true;
  return o;
}

// The common outcome of every scenario: the robot stood throughout, whole-body control ran
// from about 1.5 s to the end without QP failures or fallback, every solution kept its
// constraints and the firmware never touched the heap.
void ExpectHealthyRun(const RunRecord& rec) {
  EXPECT_GT(rec.stats.pelvis_z_min_m, 0.75) << "m: fell";
  EXPECT_EQ(rec.final_mode, controller::ControllerMode::kBalance);
  EXPECT_GT(rec.controller.handover_t_s, 1.0);
  EXPECT_LT(rec.controller.handover_t_s, 2.0);
  EXPECT_EQ(rec.controller.qp_failure_ticks, 0u);
  EXPECT_EQ(rec.controller.fallbacks, 0u);
  EXPECT_GT(rec.checked_solutions, 1000);
  EXPECT_EQ(rec.constraint_violations, 0) << "worst margin " << rec.worst_violation << " N / N m";
  EXPECT_EQ(rec.stats.limit_hit_ticks, 0) << rec.stats.first_limit_joint;
  EXPECT_EQ(rec.firmware_allocations, 0) << "over " << rec.firmware_ticks << " ticks";
}

double PelvisRelFeetDrift(const RunRecord& rec, double t0) {
  const Sample& a = rec.samples[rec.At(t0)];
  const Vec2 rel0 = a.pelvis.head<2>() - a.feet_mid();
  double worst = 0.0;
  for (std::size_t i = rec.At(t0); i < rec.samples.size(); ++i) {
    const Sample& s = rec.samples[i];
    worst = std::fmax(worst, (s.pelvis.head<2>() - s.feet_mid() - rel0).norm());
  }
  return worst;
}

// The one 30 s run (issue: stand on flat ground under the full stack for 30 s). It also
// provides the 10,000-tick allocation check (27,000 ticks of the full stack here).
TEST(Balance, StandsThirtySecondsUnderTheFullStack) {
  RunRecord rec;
  std::string error;
  ASSERT_TRUE(RunScenario(Scenario("stand", 30.0), &rec, &error)) << error;
  ExpectHealthyRun(rec);
  EXPECT_GE(rec.firmware_ticks, 30000);
  double worst_inside = 1.0;
  bool inside = true;
  for (std::size_t i = rec.At(rec.first_balance_t_s); i < rec.samples.size(); ++i) {
    const Sample& s = rec.samples[i];
    inside = inside && InsideSupport(s.com.head<2>(), s.sole, true, true, 0.03);
    worst_inside = std::fmin(worst_inside, s.com.z());
  }
  EXPECT_TRUE(inside) << "the CoM left the support shrunk by 3 cm";
  // The plant's contacts creep (both soles slide about 1 mm/s backwards under any controller,
  // hold posture included), so the pelvis is measured relative to the feet.
  const double drift = PelvisRelFeetDrift(rec, rec.first_balance_t_s + 1.5);
  std::printf("[ stand 30 s ] pelvis drift relative to the feet %.1f mm, soles slid %.1f mm\n", 1e3 * drift,
              1e3 * (rec.samples.back().sole[0] - rec.samples[rec.At(2.0)].sole[0]).norm());
  EXPECT_LT(drift, 0.01) << "m";
  EXPECT_LT(rec.stats.max_pelvis_dev_m, 0.02) << "m, pelvis height";
}

TEST(Balance, ShiftsTheComOverTheLeftFootAndBack) {
  RunRecord rec;
  std::string error;
  ASSERT_TRUE(RunScenario(Scenario("shift", 9.5), &rec, &error)) << error;
  ExpectHealthyRun(rec);
  const double t0 = rec.controller.handover_t_s;
  // Script: 1 s to the centre, 0.5 s, 2 s to the left sole, 2 s hold, 2 s back.
  double worst_left = 0.0, min_share = 1.0;
  for (std::size_t i = rec.At(t0 + 4.0); i < rec.At(t0 + 5.5); ++i) {
    const Sample& s = rec.samples[i];
    worst_left = std::fmax(worst_left, (s.com.head<2>() - s.sole[0].head<2>()).norm());
    min_share = std::fmin(min_share, s.fz_N[0] / (s.fz_N[0] + s.fz_N[1]));
  }
  const Sample& end = rec.samples.back();
  std::printf("[ shift ] CoM to the left sole %.1f mm (worst in the hold), left share >= %.3f, CoM to the centre at the end %.1f mm\n",
              1e3 * worst_left, min_share, 1e3 * (end.com.head<2>() - end.feet_mid()).norm());
  EXPECT_LT(worst_left, 0.025) << "m: CoM over the left sole";
  EXPECT_GT(min_share, 0.85) << "share of the weight on the left foot";
  EXPECT_LT((end.com.head<2>() - end.feet_mid()).norm(), 0.025) << "m: back over the centre";
}

TEST(Balance, SquatsTenCentimetresAndStandsUp) {
  RunRecord rec;
  std::string error;
  ASSERT_TRUE(RunScenario(Scenario("squat", 8.5), &rec, &error)) << error;
  ExpectHealthyRun(rec);
  const double t0 = rec.controller.handover_t_s;
  const double z0 = rec.samples[rec.At(t0 + 1.4)].com.z();
  // Script: 1 s centre, 0.5 s, 2 s down, 1 s hold, 2 s up.
  double drop_min = 1.0, drop_max = 0.0;
  for (std::size_t i = rec.At(t0 + 3.6); i < rec.At(t0 + 4.5); ++i) {
    drop_min = std::fmin(drop_min, z0 - rec.samples[i].com.z());
    drop_max = std::fmax(drop_max, z0 - rec.samples[i].com.z());
  }
  const double z_end = rec.samples.back().com.z();
  std::printf("[ squat ] CoM drop %.1f-%.1f mm in the hold, end %.1f mm from the start height\n", 1e3 * drop_min,
              1e3 * drop_max, 1e3 * (z_end - z0));
  EXPECT_GT(drop_min, 0.085) << "m";
  EXPECT_LT(drop_max, 0.115) << "m";
  EXPECT_LT(std::fabs(z_end - z0), 0.015) << "m: stood up again";
}

TEST(Balance, BalancesFiveSecondsOnTheLeftFoot) {
  RunRecord rec;
  std::string error;
  ASSERT_TRUE(RunScenario(Scenario("one_foot", 15.5), &rec, &error)) << error;
  ExpectHealthyRun(rec);
  const double t0 = rec.controller.handover_t_s;
  // Script: 1 + 0.5 centre, 2 s to the left sole, 0.5 s unload, 1 s lift, 5 s on one foot,
  // 1 s down, 0.5 s load, 2 s back to the centre.
  const double ss0 = t0 + 5.0, ss1 = t0 + 10.0;
  const double right_z0 = rec.samples[rec.At(t0)].sole[1].z();
  double max_fz_right = 0.0, min_lift = 1.0;
  bool inside = true;
  for (std::size_t i = rec.At(ss0); i < rec.At(ss1); ++i) {
    const Sample& s = rec.samples[i];
    max_fz_right = std::fmax(max_fz_right, s.fz_N[1]);
    min_lift = std::fmin(min_lift, s.sole[1].z() - right_z0);
    inside = inside && InsideSupport(s.com.head<2>(), s.sole, true, false, 0.02);
  }
  const Sample& end = rec.samples.back();
  std::printf("[ one foot ] right foot lifted >= %.1f mm for 5 s, its Fz <= %.1f N, commanded torque steps: "
              "<= %.1f N m per tick during contact blends (total change %.0f N m), <= %.1f N m overall\n",
              1e3 * min_lift, max_fz_right, rec.max_tau_step_blend_Nm, rec.max_tau_change_blend_Nm,
              rec.max_tau_step_Nm);
  EXPECT_GT(min_lift, 0.04) << "m";
  EXPECT_LT(max_fz_right, 20.0) << "N: the lifted foot carries nothing";
  EXPECT_TRUE(inside) << "the CoM left the left sole (2 cm margin)";
  EXPECT_GT(end.fz_N[0], 0.3 * kMg);
  EXPECT_GT(end.fz_N[1], 0.3 * kMg);
  // Continuity across the contact changes (3.5.1): the whole change of a joint torque (the
  // stance knee takes the whole weight) is spread over many ticks.
  EXPECT_GT(rec.max_tau_change_blend_Nm, 50.0) << "N m";
  EXPECT_LT(rec.max_tau_step_blend_Nm, 0.1 * rec.max_tau_change_blend_Nm) << "N m per tick";
}

struct PushCase {
  const char* name;
  Vec3 force_N;
};

// 30 N s (300 N for 0.1 s) at the pelvis in double support, four directions: recovered means
// no fall, no step (soles move < 1 cm), pelvis back within 2 cm of where it was within 3 s.
TEST(Balance, RecoversFromThirtyNewtonSecondPushesInEveryDirection) {
  const PushCase cases[] = {{"front", Vec3(300, 0, 0)}, {"back", Vec3(-300, 0, 0)},
                            {"left", Vec3(0, 300, 0)}, {"right", Vec3(0, -300, 0)}};
  for (const PushCase& c : cases) {
    SCOPED_TRACE(c.name);
    SimOptions o = Scenario("stand", 6.5);
    PushSpec p;
    p.t_s = 3.0;
    p.dur_s = 0.1;
    p.body = "pelvis";
    p.force_N = c.force_N;
    o.pushes.push_back(p);
    RunRecord rec;
    std::string error;
    ASSERT_TRUE(RunScenario(o, &rec, &error)) << error;
    ExpectHealthyRun(rec);
    EXPECT_NEAR(rec.stats.push_impulse_Ns.norm(), 30.0, 1e-6) << "N s";
    const Sample& before = rec.samples[rec.At(p.t_s) - 1];
    double max_dev = 0.0, max_sole = 0.0, back_at = -1.0;
    for (std::size_t i = rec.At(p.t_s); i < rec.samples.size(); ++i) {
      const Sample& s = rec.samples[i];
      const double d = (s.pelvis.head<2>() - before.pelvis.head<2>()).norm();
      max_dev = std::fmax(max_dev, d);
      for (int f = 0; f < 2; ++f) max_sole = std::fmax(max_sole, (s.sole[f] - before.sole[f]).norm());
      if (d > 0.02) back_at = -1.0;
      else if (back_at < 0.0) back_at = s.t;
    }
    std::printf("[ push %s 30 N s ] pelvis moved up to %.1f mm, back within 2 cm %.2f s after the push, soles moved %.1f mm\n",
                c.name, 1e3 * max_dev, back_at - p.t_s, 1e3 * max_sole);
    EXPECT_GT(max_dev, 0.02) << "m: the push moved the robot";
    EXPECT_GT(back_at, 0.0);
    EXPECT_LT(back_at - p.t_s, 3.0) << "s";
    EXPECT_LT(max_sole, 0.01) << "m: no step";
  }
}

// Thesis 6.2.3: the plant's hands are 3.5 kg heavier than the model's (1.75 kg each, a factor
// 3.997 on the 0.584 kg hand links). The CoM offset estimator and Eq. 3.45 move the true CoM
// back over its target (the support centre); reported with the compensation on and off.
TEST(Balance, ForceCompensationBringsTheComBackUnderModelMismatch) {
  Vec2 err[2];
  for (int on = 0; on < 2; ++on) {
    SimOptions o = Scenario("stand", 10.0);
    o.force_compensation = on == 1;
    o.mass_scales = {MassScale{"l_hand", 3.997}, MassScale{"r_hand", 3.997}};
    RunRecord rec;
    std::string error;
    ASSERT_TRUE(RunScenario(o, &rec, &error)) << error;
    ExpectHealthyRun(rec);
    // Mean over the last 2 s of the true CoM relative to the support centre (the CoM target).
    Vec2 sum = Vec2::Zero();
    int n = 0;
    for (std::size_t i = rec.At(8.0); i < rec.samples.size(); ++i, ++n) {
      sum += rec.samples[i].com.head<2>() - rec.samples[i].feet_mid();
    }
    err[on] = sum / n;
    std::printf("[ mismatch, compensation %s ] true CoM - target: x %.1f mm, y %.1f mm; applied offset %.1f, %.1f mm\n",
                on ? "on" : "off", 1e3 * err[on].x(), 1e3 * err[on].y(), 1e3 * rec.samples.back().comp_offset.x(),
                1e3 * rec.samples.back().comp_offset.y());
  }
  // The hands sit ahead of the CoM: the error is sagittal.
  EXPECT_GT(err[0].x(), 0.01) << "m: without compensation the CoM sits ahead of its target";
  EXPECT_LT(std::fabs(err[1].x()), 0.5 * err[0].x()) << "m: compensation halves it at least";
  EXPECT_LT(err[1].norm(), 0.006) << "m: and brings the CoM within 6 mm of its target";
}

}  // namespace
}  // namespace fw::sim::balance_test
