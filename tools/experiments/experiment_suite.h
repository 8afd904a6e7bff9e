// experiment_suite.h: the three reduced-model experiments as one callable suite: run, judge,
// write CSV data and the one-line summaries (used by the tool and by the tests).
#pragma once

#include <string>
#include <vector>

#include "tools/experiments/basin_experiment.h"
#include "tools/experiments/flywheel_push_experiment.h"
#include "tools/experiments/walk_push_experiment.h"

namespace experiments {

struct SuiteOptions {
  int basin_phase_points = 20;  // grid of Fig. 6.1 (time after touchdown) ...
  int basin_dv_points = 41;     // ... by perturbation magnitude
  double basin_dv_max_x_mps = 3.0;
  double basin_dv_max_y_mps = 2.0;
  double flywheel_torque_max_Nm = 100.0;  // our choice ("some arbitrary torque limits", 5.3.1)
  double flywheel_angle_max_rad = 0.5;    // our choice (the angle limit 5.3.1 asks for)
  std::string out_dir;                    // CSV files go here when not empty
};

struct BasinSet {
  BasinMap maps[2][3];  // [gait: x, y][strategy: placement, timing, both]
  bool pass = false;
};

struct FlywheelSet {
  FlywheelPushResult runs[2][2];  // [axis: sagittal, coronal][controller: ddp, qp]
  bool pass = false;
};

// Each returns the experiment's summary line "experiment: NAME result=PASS|FAIL key=value ...".
std::string WalkPushSummary(const WalkPushResult& r);
std::string BasinSummary(const BasinSet& b, const SuiteOptions& o);
std::string FlywheelSummary(const FlywheelSet& f, const SuiteOptions& o);

BasinSet RunBasins(const SuiteOptions& o);
FlywheelSet RunFlywheels(const SuiteOptions& o);

// CSV writers (return false when a file cannot be written).
bool WriteWalkPushCsv(const WalkPushResult& r, const std::string& dir);
bool WriteBasinCsv(const BasinSet& b, const std::string& dir);
bool WriteFlywheelCsv(const FlywheelSet& f, const std::string& dir);

}  // namespace experiments
