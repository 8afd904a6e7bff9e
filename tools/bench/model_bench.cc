// model_bench.cc: dynamics of the build robot (ROBOT=), ours side by side with MuJoCo 2.2.
//
// Each benchmark cycles through 64 random states (fixed seed) and repeats 9 times; the table at
// the end prints the medians and the ratio ours / MuJoCo for the same quantity:
//   FK + all frame Jacobians   ComputeKinematics + FrameJacobian for every frame
//                              | mj_kinematics + mj_comPos + mj_jac for every body
//   RNEA                       InverseDynamics(q, v, a)
//                              | mj_kinematics + mj_comPos + mj_comVel + mj_rne(flg_acc = 1)
//   CRBA                       ComputeKinematics + ComputeMassMatrix (M and C)
//                              | mj_kinematics + mj_comPos + mj_crb + mj_fullM
//   CMM                        ComputeKinematics + ComputeCentroidalMatrix (no MuJoCo equivalent)
//   tick                       Update (M, h, C, Cdot v) + sole and palm Jacobians with Jdot v
//                              + CoM Jacobian | the position and velocity stages above
//                              + mj_rne(flg_acc = 0) + mj_jac per frame + mj_jacSubtreeCom
//                              (MuJoCo 2.2 has neither a CMM nor Jdot v: its tick does less)
// Pinocchio 3.7 on the drcsim Atlas (nv = 36), same machine class, for reference (issue 3):
// RNEA 4.3 us, CRBA 3.6 us, all terms 11.5 us.
#include <array>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "firmware/model/robot.h"
#include "tests/firmware/model/mujoco/mujoco_oracle.h"
#include "tests/firmware/model/test_robots.h"

#ifndef MODEL_BENCH_URDF
#error "MODEL_BENCH_URDF (the ROBOT= URDF path) must be defined by the build"
#endif

namespace {

using Model = fw::RobotModel;
using Dyn = fw::RobotDynamics;
constexpr int kStates = 64;

struct States {
  std::array<Dyn::ConfigVector, kStates> q;
  std::array<Dyn::TangentVector, kStates> v, a;
  States() {
    model_test::RandomStates<Model> rnd(2024);
    for (int i = 0; i < kStates; ++i) {
      q[static_cast<std::size_t>(i)] = rnd.Configuration();
      v[static_cast<std::size_t>(i)] = rnd.Velocity();
      a[static_cast<std::size_t>(i)] = rnd.Acceleration();
    }
  }
};
const States& TheStates() {
  static const States s;
  return s;
}
Dyn& TheDyn() {
  static Dyn dyn;
  return dyn;
}
model_test::MujocoOracle& TheOracle() {
  static model_test::MujocoOracle* oracle = [] {
    std::vector<std::string> names;
    for (const auto& j : Model::kJoints) names.push_back(j.name);
    return new model_test::MujocoOracle(MODEL_BENCH_URDF, Model::kBodies[0].name, "build/model_bench_mujoco.urdf",
                                        names);
  }();
  return *oracle;
}

// The frames the whole-body QP needs every tick: soles and palms (or every frame's first few
// when the robot names none).
std::vector<int> TickFrames() {
  std::vector<int> frames;
  for (const auto& s : Model::kSoles) frames.push_back(s.frame);
  for (int h : Model::kHandFrames) frames.push_back(h);
  if (frames.empty()) frames = {Model::kNumBodies - 1, Model::kNumBodies / 2};
  return frames;
}

void BM_Ours_FkAllFrameJacobians(benchmark::State& state) {
  const States& s = TheStates();
  Dyn& dyn = TheDyn();
  static Dyn::Jacobian jac;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(dyn.ComputeKinematics(s.q[static_cast<std::size_t>(i)]));
    for (int f = 0; f < Model::kNumFrames; ++f) {
      benchmark::DoNotOptimize(dyn.FrameJacobian(f, &jac));
      benchmark::ClobberMemory();
    }
    i = (i + 1) % kStates;
  }
}

void BM_Ours_Rnea(benchmark::State& state) {
  const States& s = TheStates();
  Dyn& dyn = TheDyn();
  Dyn::TangentVector tau;
  int i = 0;
  for (auto _ : state) {
    const std::size_t k = static_cast<std::size_t>(i);
    benchmark::DoNotOptimize(dyn.InverseDynamics(s.q[k], s.v[k], s.a[k], &tau));
    benchmark::DoNotOptimize(tau.data());
    i = (i + 1) % kStates;
  }
}

void BM_Ours_Crba(benchmark::State& state) {
  const States& s = TheStates();
  Dyn& dyn = TheDyn();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(dyn.ComputeKinematics(s.q[static_cast<std::size_t>(i)]));
    dyn.ComputeMassMatrix();
    benchmark::DoNotOptimize(dyn.M().data());
    i = (i + 1) % kStates;
  }
}

void BM_Ours_Cmm(benchmark::State& state) {
  const States& s = TheStates();
  Dyn& dyn = TheDyn();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(dyn.ComputeKinematics(s.q[static_cast<std::size_t>(i)]));
    dyn.ComputeCentroidalMatrix();
    benchmark::DoNotOptimize(dyn.Cmm().data());
    i = (i + 1) % kStates;
  }
}

void BM_Ours_Tick(benchmark::State& state) {
  const States& s = TheStates();
  Dyn& dyn = TheDyn();
  const std::vector<int> frames = TickFrames();
  static std::array<Dyn::Jacobian, 8> jac;
  std::array<fw::Vec6, 8> jdot_v;
  static Dyn::ComJacobian jcom;
  int i = 0;
  for (auto _ : state) {
    const std::size_t k = static_cast<std::size_t>(i);
    benchmark::DoNotOptimize(dyn.Update(s.q[k], s.v[k]));
    for (std::size_t f = 0; f < frames.size() && f < jac.size(); ++f) {
      benchmark::DoNotOptimize(dyn.FrameJacobian(frames[f], &jac[f]));
      benchmark::DoNotOptimize(dyn.FrameJdotV(frames[f], &jdot_v[f]));
    }
    dyn.CoMJacobian(&jcom);
    benchmark::DoNotOptimize(dyn.M().data());
    benchmark::DoNotOptimize(dyn.h().data());
    benchmark::DoNotOptimize(dyn.Cmm().data());
    benchmark::DoNotOptimize(jcom.data());
    benchmark::ClobberMemory();
    i = (i + 1) % kStates;
  }
}

// MuJoCo: the states are written into mjData outside the timed region's arithmetic cost
// (a copy of nq + nv doubles, included in the timing as our functions include theirs).
void SetMujocoState(model_test::MujocoOracle& o, int i) {
  const States& s = TheStates();
  const std::size_t k = static_cast<std::size_t>(i);
  mjData* d = const_cast<mjData*>(o.data());
  for (int j = 0; j < Model::kNq; ++j) d->qpos[j] = s.q[k](j);  // joint order differs: any state will do
  for (int j = 0; j < Model::kNv; ++j) {
    d->qvel[j] = s.v[k](j);
    d->qacc[j] = s.a[k](j);
  }
}

void BM_Mujoco_FkAllFrameJacobians(benchmark::State& state) {
  model_test::MujocoOracle& o = TheOracle();
  const mjModel* m = o.model();
  mjData* d = const_cast<mjData*>(o.data());
  std::vector<mjtNum> jacp(3 * static_cast<std::size_t>(m->nv)), jacr(3 * static_cast<std::size_t>(m->nv));
  int i = 0;
  for (auto _ : state) {
    SetMujocoState(o, i);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    for (int b = 1; b < m->nbody; ++b) {
      mj_jac(m, d, jacp.data(), jacr.data(), d->xpos + 3 * b, b);
      benchmark::ClobberMemory();
    }
    i = (i + 1) % kStates;
  }
}

void BM_Mujoco_Rnea(benchmark::State& state) {
  model_test::MujocoOracle& o = TheOracle();
  const mjModel* m = o.model();
  mjData* d = const_cast<mjData*>(o.data());
  std::vector<mjtNum> tau(static_cast<std::size_t>(m->nv));
  int i = 0;
  for (auto _ : state) {
    SetMujocoState(o, i);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_comVel(m, d);
    mj_rne(m, d, 1, tau.data());
    benchmark::DoNotOptimize(tau.data());
    i = (i + 1) % kStates;
  }
}

void BM_Mujoco_Crba(benchmark::State& state) {
  model_test::MujocoOracle& o = TheOracle();
  const mjModel* m = o.model();
  mjData* d = const_cast<mjData*>(o.data());
  std::vector<mjtNum> full(static_cast<std::size_t>(m->nv * m->nv));
  int i = 0;
  for (auto _ : state) {
    SetMujocoState(o, i);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
    mj_fullM(m, full.data(), d->qM);
    benchmark::DoNotOptimize(full.data());
    i = (i + 1) % kStates;
  }
}

void BM_Mujoco_Tick(benchmark::State& state) {
  model_test::MujocoOracle& o = TheOracle();
  const mjModel* m = o.model();
  mjData* d = const_cast<mjData*>(o.data());
  const std::size_t nv = static_cast<std::size_t>(m->nv);
  std::vector<mjtNum> full(nv * nv), bias(nv), jacp(3 * nv), jacr(3 * nv), jcom(3 * nv);
  const int base_body = o.Body(Model::kBodies[0].name);
  std::vector<int> bodies;
  for (int f : TickFrames()) bodies.push_back(o.Body(Model::kFrames[static_cast<std::size_t>(f)].name));
  int i = 0;
  for (auto _ : state) {
    SetMujocoState(o, i);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
    mj_fullM(m, full.data(), d->qM);
    mj_comVel(m, d);
    mj_rne(m, d, 0, bias.data());
    for (int b : bodies) {
      mj_jac(m, d, jacp.data(), jacr.data(), d->xpos + 3 * b, b);
      benchmark::ClobberMemory();
    }
    mj_jacSubtreeCom(m, d, jcom.data(), base_body);
    benchmark::DoNotOptimize(full.data());
    benchmark::DoNotOptimize(bias.data());
    benchmark::ClobberMemory();
    i = (i + 1) % kStates;
  }
}

constexpr int kRepetitions = 9;
BENCHMARK(BM_Ours_FkAllFrameJacobians)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
BENCHMARK(BM_Mujoco_FkAllFrameJacobians)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
BENCHMARK(BM_Ours_Rnea)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
BENCHMARK(BM_Mujoco_Rnea)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
BENCHMARK(BM_Ours_Crba)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
BENCHMARK(BM_Mujoco_Crba)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
BENCHMARK(BM_Ours_Cmm)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
BENCHMARK(BM_Ours_Tick)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
BENCHMARK(BM_Mujoco_Tick)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);

// Console output plus the medians, kept for the side-by-side table.
class MedianReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        medians_ns_[r.run_name.function_name] = r.GetAdjustedCPUTime();  // default unit: ns
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  double Median(const std::string& name) const {
    const auto it = medians_ns_.find(name);
    return it == medians_ns_.end() ? 0.0 : it->second;
  }

 private:
  std::map<std::string, double> medians_ns_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  MedianReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\nmodel dynamics, robot %s (nv = %d, %d frames), medians of %d repetitions (CPU time):\n",
              Model::kRobotName, Model::kNv, Model::kNumFrames, kRepetitions);
  std::printf("  %-26s %12s %12s %10s\n", "quantity", "ours [us]", "MuJoCo [us]", "ours/MuJoCo");
  const char* rows[][2] = {{"FK + all frame Jacobians", "FkAllFrameJacobians"},
                           {"RNEA", "Rnea"},
                           {"CRBA", "Crba"},
                           {"CMM", "Cmm"},
                           {"tick (whole-body QP set)", "Tick"}};
  for (const auto& row : rows) {
    const double ours = reporter.Median(std::string("BM_Ours_") + row[1]) * 1e-3;
    const double theirs = reporter.Median(std::string("BM_Mujoco_") + row[1]) * 1e-3;
    if (ours == 0.0) continue;
    if (theirs > 0.0) {
      std::printf("  %-26s %12.3f %12.3f %10.2f\n", row[0], ours, theirs, ours / theirs);
    } else {
      std::printf("  %-26s %12.3f %12s %10s\n", row[0], ours, "-", "-");
    }
  }
  std::printf("  Pinocchio 3.7 anchor (drcsim Atlas, issue 3): RNEA 4.3 us, CRBA 3.6 us, all terms 11.5 us\n");
  return 0;
}
