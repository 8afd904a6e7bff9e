// sim_options.h: everything a simulation run is configured with, and the command-line parser
// (behaviour scenarios, terrains, pushes, model mismatch, device and solver options).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/core/types.h"
#include "sim_host/fault_spec.h"
#include "sim_host/manipulation_options.h"
#include "sim_host/model_error_options.h"
#include "sim_host/operator_options.h"
#include "sim_host/walk_options.h"

namespace fw::sim {

// --push t=2.0,body=pelvis,fx=0,fy=200,fz=0,dur=0.1 : a force (world axes, N) on the CoM of the
// body that carries link `body`, applied during [t, t + dur) in whole physics steps.
struct PushSpec {
  double t_s = 0.0;
  double dur_s = 0.1;
  std::string body = "pelvis";
  Vec3 force_N = Vec3::Zero();
};

// --mass-scale LINK=FACTOR : multiplies the link's mass and inertia in the plant only (the
// firmware keeps the nominal model).
struct MassScale {
  std::string link;
  double factor = 1.0;
};

struct SimOptions {
  // Scenario and run.
  std::string scenario = "hold";  // the behaviour: hold (hold posture); stand | shift | squat |
                                  // one_foot | walk (whole-body controller); reach | keyframes |
                                  // wall_press (manipulation, IK -> ID)
  std::string terrain = "flat";   // the world: flat | slope | stairs | blocks | space
  double duration_s = 10.0;
  std::uint64_t seed = 1;
  std::string log_path;           // empty: no log
  std::string record_path;        // empty: no tick recording (firmware/app/tick_record.h)
  std::string replay_path;        // empty: no replay file (sim_host/replay_writer.h, tools/viewer/)
  double log_rate_Hz = 200.0;     // rows per second of sim time (<= control rate)
  int log_precision = 9;          // significant digits in the CSV
  std::string urdf;               // robot description; empty: the built-in default
  std::string config_path;        // robot configuration (fw-robot's file); empty: the default
  bool realtime = false;          // pace to the wall clock
  bool quiet = false;             // no progress line
  bool summary_kv = false;        // print the "sim-kv: key=value ..." line (sim_host/summary_kv.h)

  // Terrain.
  double slope_deg = 10.0, slope_start_m = 1.0, slope_length_m = 4.0;
  double stair_height_m = 0.15, stair_depth_m = 0.30, stair_start_m = 1.0;
  int stair_count = 5;
  int block_count = 20;
  double block_size_m = 0.20, block_mass_kg = 3.0;
  double mu = 1.0;                // ground friction coefficient
  double gravity_mps2 = 9.81;     // scenario "space" defaults to 0

  // Disturbances and model mismatch.
  std::vector<PushSpec> pushes;
  std::vector<MassScale> mass_scales;
  std::vector<FaultSpec> faults;  // --fault (sim_host/fault_spec.h)
  ModelErrorOptions model_error;  // --torque-offset, --mass-add, --model-error-comp (model_error_options.h)

  // Timing and solver.
  double rate_Hz = 1000.0;        // control (bus cycle) rate
  int substeps = 1;               // physics steps per control tick
  int ode_iterations = 20;
  double ode_sor = 1.3;
  double min_inertia_kgm2 = 0.01;
  bool exact_solver = false;

  // Whole-body controller (scenarios stand, shift, squat, one_foot, walk).
  bool force_compensation = true;  // CoM offset / external force compensation (thesis 3.7)
  WalkOptions walk;                // scenario walk (--walk-*, --footsteps, ...)

  // Manipulation scenarios (sim_host/manipulation_options.h).
  ManipulationOptions manipulation;

  // The operator channel (sim_host/operator_options.h; applied to the --config operator line).
  OperatorOptions operator_link;

  // Devices.
  std::string actuator_law = "implicit";  // implicit | explicit
  int latency_ticks = 0;          // 0..8: ticks between a command's arrival and the tick it acts in
  // Fixed-delay compensation (thesis 6.2.4, firmware/estimation/delay_predictor.h): --delay-comp
  // on|off (default off), --delay-comp-ticks T in [0, 8] (default: --latency-ticks).
  bool delay_comp = false;
  int delay_comp_ticks = 0;
  double coulomb_Nm = -1.0;       // joint Coulomb friction; < 0: the URDF value
  double viscous_Nms = -1.0;      // joint viscous friction; < 0: the URDF damping
  int encoder_bits = 18;          // counts per revolution = 2^bits
  double sensor_noise = 1.0;      // scale of IMU and F/T noise and bias (0: ideal sensors)
};

// Parses argv[1..argc) (CLI11). Returns 0 to run, 1 when --help was put in *help_text (no run),
// -1 on an error with a one-line message in *error naming the option and the bad value. The
// scenario names of earlier releases that were terrains (flat, slope, stairs, blocks, space)
// still work for one release: they mean --scenario hold --terrain NAME, with a deprecation
// line on stderr.
int ParseSimArgs(int argc, const char* const* argv, SimOptions* options, std::string* error,
                 std::string* help_text);
// Parses one --push value; false with *error on a malformed spec.
bool ParsePushSpec(const std::string& text, PushSpec* push, std::string* error);
// Parses one --mass-scale value.
bool ParseMassScale(const std::string& text, MassScale* scale, std::string* error);
std::string SimHelpText();
// The behaviours --scenario names, and the worlds --terrain names.
const std::vector<std::string>& ScenarioNames();
const std::vector<std::string>& TerrainNames();
// True for the scenarios run by the whole-body controller, manipulation included.
bool IsBalanceScenario(const std::string& scenario);

}  // namespace fw::sim
