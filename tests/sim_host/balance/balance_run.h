// balance_run.h: runs a whole-body balance scenario in the lockstep simulation and records what
// the scenario tests assert: ground truth per tick, the controller's modes, every ID solution
// checked against its constraints, command continuity and allocations in the firmware half.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "sim_host/lockstep_runner.h"
#include "tests/support/alloc_counter.h"

namespace fw::sim::balance_test {

struct Sample {
  double t = 0.0;
  Vec3 pelvis = Vec3::Zero();        // plant pelvis origin, world
  Vec3 com = Vec3::Zero();           // plant CoM, world
  std::array<Vec3, 2> sole{};        // plant sole origins, world (left, right)
  std::array<double, 2> fz_N{};      // measured (F/T) normal force per sole
  controller::ControllerMode mode = controller::ControllerMode::kUnconfigured;
  std::array<double, 2> support{};   // ID support factors
  Vec2 com_target_err = Vec2::Zero();  // estimator-frame model CoM minus the ID CoM target
  Vec2 comp_offset = Vec2::Zero();     // applied CoM target offset (force compensation)
  // Feet midpoint, world xy.
  Vec2 feet_mid() const { return 0.5 * (sole[0].head<2>() + sole[1].head<2>()); }
};

struct RunRecord {
  std::vector<Sample> samples;
  RunStats stats;
  controller::ControllerStats controller;
  controller::ControllerMode final_mode = controller::ControllerMode::kUnconfigured;
  std::int64_t checked_solutions = 0;      // ID solutions checked against their constraints
  std::int64_t constraint_violations = 0;  // rows violated by more than the tolerance
  double worst_violation = 0.0;            // N, N m (the most negative margin)
  double max_tau_step_Nm = 0.0;            // max per-tick change of a commanded tau_ff (balance)
  double max_tau_step_blend_Nm = 0.0;      // the same while a support factor is in (0, 1)
  double max_tau_change_blend_Nm = 0.0;    // largest total change of one tau_ff over a blend
  std::int64_t firmware_allocations = 0;   // heap allocations inside FirmwareStep
  std::int64_t firmware_ticks = 0;
  double first_balance_t_s = -1.0;
  // Index of the first sample at or after t.
  std::size_t At(double t) const {
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (samples[i].t >= t - 1e-9) return i;
    }
    return samples.empty() ? 0 : samples.size() - 1;
  }
};

// Margin of every constraint of the solution (friction Eq. 3.30, CoP Eq. 3.31, Fz >= 0 Eq. 3.32,
// torque limits Eq. 3.15) straight from the output wrenches and torques; returns the most
// negative margin (N or N m; >= 0 when all hold) and counts rows below -tol.
inline double ConstraintMargin(const wbc::IdOutput& out, const wbc::IdParams& p, double tol, std::int64_t* violations) {
  double worst = 0.0;
  auto check = [&](double margin) {
    worst = std::fmin(worst, margin);
    if (margin < -tol) ++*violations;
  };
  for (int c = 0; c < wbc::kNumContacts; ++c) {
    const Vec6& w = out.wrench_sole[static_cast<std::size_t>(c)];
    const wbc::ContactParams& cp = p.contacts[static_cast<std::size_t>(c)];
    check(w(2));
    check(p.mu * w(2) - std::fabs(w(0)));
    check(p.mu * w(2) - std::fabs(w(1)));
    check(-w(4) - cp.x_min_m * w(2));
    check(cp.x_max_m * w(2) + w(4));
    check(w(3) - cp.y_min_m * w(2));
    check(cp.y_max_m * w(2) - w(3));
  }
  for (int j = 0; j < wbc::kNumJoints; ++j) check(p.tau_max_Nm[j] - std::fabs(out.tau_Nm[j]));
  return worst;
}

// Runs options to the end. Every tick: firmware half under an allocation count, plant half,
// one sample, the constraint check of the tick's ID solution (kOk ticks), command continuity.
inline bool RunScenario(const SimOptions& options, RunRecord* rec, std::string* error) {
  LockstepRunner r;
  if (!r.Init(options, error)) return false;
  rec->samples.reserve(static_cast<std::size_t>(options.duration_s * options.rate_Hz) + 2);
  const RobotDescription& robot = r.robot();
  const int pelvis = robot.root_link();
  const int soles[2] = {robot.FindLink("l_sole"), robot.FindLink("r_sole")};
  std::array<double, wbc::kNumJoints> prev_tau{};
  std::array<double, wbc::kNumJoints> blend_start_tau{};
  bool have_prev = false, in_blend = false;
  while (!r.finished()) {
    const std::int64_t before = test_support::TotalAllocations();
    r.FirmwareStep();
    rec->firmware_allocations += test_support::TotalAllocations() - before;
    ++rec->firmware_ticks;
    r.PlantStep();
    const controller::Controller& c = r.controller();
    Sample s;
    s.t = r.time_s();
    s.pelvis = r.world().LinkPose(pelvis).translation();
    s.com = r.world().CenterOfMass();
    for (int f = 0; f < 2; ++f) {
      s.sole[static_cast<std::size_t>(f)] = r.world().LinkPose(soles[f]).translation();
      s.fz_N[static_cast<std::size_t>(f)] = r.last_sensors().foot_wrench[static_cast<std::size_t>(f)].force_N[2];
    }
    s.mode = c.mode();
    s.support = c.id_output().support;
    const bool wbc = s.mode == controller::ControllerMode::kHandover || s.mode == controller::ControllerMode::kBalance;
    if (wbc) {
      s.com_target_err = c.dynamics().CoM().head<2>() - c.targets().com_pos_m.head<2>();
      s.comp_offset = c.applied_com_offset_m().head<2>();
      if (rec->first_balance_t_s < 0.0 && s.mode == controller::ControllerMode::kBalance) rec->first_balance_t_s = s.t;
      if (c.id_output().status == Status::kOk) {
        ++rec->checked_solutions;
        const double m = ConstraintMargin(c.id_output(), c.config().id, 1e-6, &rec->constraint_violations);
        rec->worst_violation = std::fmin(rec->worst_violation, m);
      }
    }
    if (s.mode == controller::ControllerMode::kBalance) {
      const hal::CommandFrame& cmd = r.last_commands();
      const bool blending = (s.support[0] > 0.0 && s.support[0] < 1.0) || (s.support[1] > 0.0 && s.support[1] < 1.0);
      for (int j = 0; j < wbc::kNumJoints; ++j) {
        const double tau = cmd.joints[static_cast<std::size_t>(j)].tau_ff_Nm;
        if (have_prev) {
          const double step = std::fabs(tau - prev_tau[static_cast<std::size_t>(j)]);
          rec->max_tau_step_Nm = std::fmax(rec->max_tau_step_Nm, step);
          if (blending) rec->max_tau_step_blend_Nm = std::fmax(rec->max_tau_step_blend_Nm, step);
        }
        if (blending && !in_blend) blend_start_tau[static_cast<std::size_t>(j)] = prev_tau[static_cast<std::size_t>(j)];
        if (blending) {
          rec->max_tau_change_blend_Nm = std::fmax(rec->max_tau_change_blend_Nm,
                                                   std::fabs(tau - blend_start_tau[static_cast<std::size_t>(j)]));
        }
        prev_tau[static_cast<std::size_t>(j)] = tau;
      }
      in_blend = blending;
      have_prev = true;
    }
    rec->samples.push_back(s);
  }
  rec->stats = r.stats();
  rec->controller = r.controller().stats();
  rec->final_mode = r.controller().mode();
  return r.Finish(error);
}

// Is point p (world xy) inside the support of the given soles, shrunk by margin_m? The soles
// are level, side by side and aligned with x (the scenarios start so, and they slide by
// millimetres only), so the hull of their rectangles (half sizes 0.13 x 0.067 m, the model's
// contact points) is their bounding box.
inline bool InsideSupport(const Vec2& p, const std::array<Vec3, 2>& sole, bool left, bool right, double margin_m) {
  const double hx = 0.13 - margin_m, hy = 0.067 - margin_m;
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (int f = 0; f < 2; ++f) {
    if ((f == 0 && !left) || (f == 1 && !right)) continue;
    const Vec3& c = sole[static_cast<std::size_t>(f)];
    xmin = std::fmin(xmin, c.x() - hx);
    xmax = std::fmax(xmax, c.x() + hx);
    ymin = std::fmin(ymin, c.y() - hy);
    ymax = std::fmax(ymax, c.y() + hy);
  }
  return p.x() >= xmin && p.x() <= xmax && p.y() >= ymin && p.y() <= ymax;
}

}  // namespace fw::sim::balance_test
