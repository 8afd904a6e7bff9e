// estimator_accuracy.h: runs the lockstep simulation with the state estimator alongside the
// hold-posture firmware and compares the estimate with the ODE ground truth (test support).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "firmware/estimation/state_estimator.h"
#include "sim_host/lockstep_runner.h"

namespace fw::estimation::testing {

struct AccuracyFigures {
  int samples = 0;                 // ticks compared (after the settle time)
  Vec3 vel_rms_mps = Vec3::Zero(); // RMS of (estimated - true) pelvis velocity, world axes
  double vel_rms_norm_mps = 0.0;   // RMS of |error|
  Vec3 true_vel_rms_mps = Vec3::Zero();  // RMS of the true velocity (how much it moved)
  Vec3 pos_error_start_m = Vec3::Zero();  // estimated - true position at the settle time
  Vec3 pos_drift_end_m = Vec3::Zero();    // error at the end minus error at the settle time
  double pos_drift_max_m = 0.0;     // max |error(t) - error(settle)|
  double true_travel_max_m = 0.0;   // max |p_true(t) - p_true(settle)| (how far it swayed)
  int invalid_ticks = 0;            // ticks after settling whose health was not valid
  int contact_changes = 0;
  Vec3 com_offset_end_m = Vec3::Zero();   // estimate at the end
  Vec3 com_offset_true_end_m = Vec3::Zero();  // true CoM (plant) - model CoM at the true state
  Vec3 com_force_end_N = Vec3::Zero();
  Vec2 cop_error_mean_m = Vec2::Zero();   // estimator CoP - plant CoP, mean over samples with both
  Vec2 com_fk_error_mean_m = Vec2::Zero();  // estimator model CoM - plant CoM (position error included)
  double sole_travel_max_m = 0.0;   // max horizontal slide of either sole in the plant since settle
};

// Runs `options` (duration, pushes, ...) with `config`; figures over t >= settle_s.
// Returns false with *error when the simulation does not start.
// trace_every_s > 0 prints one line of estimate and truth every that many seconds.
bool RunEstimatorAgainstTruth(const sim::SimOptions& options, const EstimatorConfig& config, double settle_s,
                              AccuracyFigures* figures, std::string* error, double trace_every_s = 0.0);

void PrintFigures(const char* label, const AccuracyFigures& f);

}  // namespace fw::estimation::testing
