// sim_options.cc: command-line parsing for the simulation (CLI11), with the checks and messages
// of every option in one table.
#include "sim_host/sim_options.h"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <sstream>

#include "firmware/core/number_parse.h"

namespace fw::sim {
namespace {

constexpr double kMaxPushForce_N = 1e6;


bool ToInt(const std::string& s, long long* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || end != s.c_str() + s.size()) return false;
  *out = v;
  return true;
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) parts.push_back(cur);
  return parts;
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// CLI11 validators return "" for a good value, else the message shown after the option name.
CLI::Validator RealIn(double lo, double hi, const char* what) {
  return CLI::Validator(
      [=](std::string& v) {
        double x = 0.0;
        if (Ok(ParseFiniteReal(v, &x)) && x >= lo && x <= hi) return std::string();
        std::ostringstream s;
        s << "needs " << what << " in [" << lo << ", " << hi << "], got '" << v << "'";
        return s.str();
      },
      "", "");
}

CLI::Validator IntIn(long long lo, long long hi, const char* what) {
  return CLI::Validator(
      [=](std::string& v) {
        long long x = 0;
        if (ToInt(v, &x) && x >= lo && x <= hi) return std::string();
        std::ostringstream s;
        s << "needs " << what << " in [" << lo << ", " << hi << "], got '" << v << "'";
        return s.str();
      },
      "", "");
}

CLI::Validator OneOf(std::vector<std::string> names, const char* what) {
  return CLI::Validator(
      [=](std::string& v) {
        for (const std::string& n : names) {
          if (n == v) return std::string();
        }
        return "unknown " + std::string(what) + " '" + v + "' (" + Join(names) + ")";
      },
      "", "");
}

CLI::Validator NonEmpty(const char* what) {
  return CLI::Validator([=](std::string& v) { return v.empty() ? std::string("needs ") + what : std::string(); }, "",
                        "");
}

// The scenario names of earlier releases that named a terrain (the behaviour was the hold
// posture); still accepted with a deprecation line.
const std::vector<std::string>& OldTerrainScenarios() {
  static const std::vector<std::string> names = {"flat", "slope", "stairs", "blocks", "space"};
  return names;
}

const char* kScenarioHelp = R"(scenarios (--scenario, the behaviour; default hold):
  hold     the hold posture (the controller's start-up mode) for ever
  stand    double-support standing balance (use with --push, --mass-scale)
  shift    CoM over the left foot and back (about 8 s)
  squat    CoM 10 cm down and back up (about 8 s)
  one_foot CoM over the left foot, right foot lifted 5 cm, 5 s on one foot, down and back
           (about 15 s)
  walk     walking (firmware/walking/): a velocity command or a footstep list (the walking
           options); --push and --mass-scale work while walking
  (all but hold run the whole-body controller: estimator -> behaviour -> ID QP -> joint law,
  after a hold-posture start-up of about 1.5 s)
terrains (--terrain, the world; default flat):
  flat     flat ground
  slope    flat ground, then a ramp ahead (--slope-deg, --slope-start, --slope-length)
  stairs   flat ground, then steps up ahead (--stair-height, --stair-depth, --stair-count,
           --stair-start)
  blocks   flat ground with loose dynamic boxes ahead (--block-count, --block-size, --block-mass)
  space    no ground and no gravity (the robot floats; use with --push)
The robot runs the robot's own loop (start-up gate, safety monitor with damping, controller)
over the simulated CAN buses; the plant steps when the loop sleeps until its next cycle.
Exit status: 0 the scenario's outcome was reached ("result: standing" or "walked", or floating
in space); 1 it was not (fell, left the ground, drifted), or the run could not start or write;
2 bad usage.
)";

struct RawOptions {
  ManipulationArgs manipulation;
  ModelErrorArgs model_error;
  std::vector<std::string> pushes, mass_scales, faults;
  std::string force_comp = "on";
  std::string seed = "1";
  std::string delay_comp = "off";
  int delay_comp_ticks = -1;  // -1: not given
};

// The options of `sim`, bound to *o (and to *raw for the ones parsed after CLI11).
std::unique_ptr<CLI::App> MakeApp(SimOptions* o, RawOptions* raw) {
  auto app = std::make_unique<CLI::App>(
      "Runs the firmware's controller on the simulated robot: the firmware's commands leave as CAN\n"
      "frames through drivers/ and the in-memory bus (hal/sim), simulated actuators and sensors\n"
      "answer with the ODE plant behind them, in deterministic lockstep.",
      "sim");
  app->footer(kScenarioHelp + ManipulationHelpText());
  app->get_formatter()->column_width(30);
  std::vector<std::string> scenarios = ScenarioNames();
  for (const std::string& n : OldTerrainScenarios()) scenarios.push_back(n);
  const double big = 1e9;

  app->add_option("--scenario", o->scenario, "behaviour (see below)")->check(OneOf(scenarios, "scenario"))->group("run");
  app->add_option("--terrain", o->terrain, "world (see below)")->check(OneOf(TerrainNames(), "terrain"))->group("run");
  app->add_option("--duration", o->duration_s, "simulated time, s (default 10)")
      ->check(RealIn(1e-3, 1e6, "seconds"))
      ->group("run");
  app->add_option("--seed", raw->seed, "seed for ODE and every sensor/terrain random number (default 1)")
      ->check(CLI::Validator(
          [](std::string& v) {
            char* end = nullptr;
            errno = 0;
            const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
            static_cast<void>(x);
            if (v.empty() || v[0] == '-' || v[0] == '+' || errno != 0 || *end != '\0') {
              return "needs a non-negative integer, got '" + v + "'";
            }
            return std::string();
          },
          "", ""))
      ->group("run");
  app->add_option("--log", o->log_path, "write the CSV log (t, base pose, com, cop, foot forces, sole poses, q/qd/tau)")
      ->check(NonEmpty("a file name"))
      ->group("run");
  app->add_option("--log-rate", o->log_rate_Hz, "log rows per simulated second (default 200; at most --rate)")
      ->check(RealIn(1e-3, 1e6, "rows per second"))
      ->group("run");
  app->add_option("--log-precision", o->log_precision, "significant digits in the log (default 9, up to 17)")
      ->check(IntIn(3, 17, "digits"))
      ->group("run");
  app->add_option("--record", o->record_path,
                  "record every cycle's sensor frame, controller time and commands (tick file for fw-replay, "
                  "fw-robot --bench)")
      ->check(NonEmpty("a file name"))
      ->group("run");
  app->add_option("--replay-out", o->replay_path,
                  "write a replay file for the 3D viewer (tools/viewer/: link poses, terrain, forces, CoM, CoP, "
                  "footsteps at the log rate)")
      ->check(NonEmpty("a file name"))
      ->group("run");
  app->add_option("--urdf", o->urdf, "robot description (default: the robot the firmware was built for)")
      ->check(NonEmpty("a file name"))
      ->group("run");
  app->add_option("--config", o->config_path,
                  "robot configuration (buses, devices, loop, safety): the file fw-robot reads (default: the "
                  "robot's, firmware/app/config/<robot>.conf)")
      ->check(NonEmpty("a file name"))
      ->group("run");
  app->add_flag("--realtime", o->realtime, "pace the run to the wall clock (default: as fast as possible)")->group("run");
  app->add_flag("--quiet", o->quiet, "no progress line")->group("run");
  app->add_flag("--summary-kv", o->summary_kv,
                "also print the summary as one line 'sim-kv: key=value ...' (sweeps, tools/sweep/)")
      ->group("run");

  app->add_option("--slope-deg", o->slope_deg, "ramp angle, degrees (10)")->check(RealIn(-45, 45, "degrees"))->group("terrain");
  app->add_option("--slope-start", o->slope_start_m, "ramp start, m (1.0)")->check(RealIn(0.3, 100, "metres"))->group("terrain");
  app->add_option("--slope-length", o->slope_length_m, "ramp length, m (4.0)")->check(RealIn(0.1, 100, "metres"))->group("terrain");
  app->add_option("--stair-height", o->stair_height_m, "step height, m (0.15)")->check(RealIn(0.005, 0.5, "metres"))->group("terrain");
  app->add_option("--stair-depth", o->stair_depth_m, "step depth, m (0.30)")->check(RealIn(0.05, 5, "metres"))->group("terrain");
  app->add_option("--stair-count", o->stair_count, "steps (5)")->check(IntIn(1, 100, "steps"))->group("terrain");
  app->add_option("--stair-start", o->stair_start_m, "first step, m (1.0)")->check(RealIn(0.3, 100, "metres"))->group("terrain");
  app->add_option("--block-count", o->block_count, "loose blocks (20)")->check(IntIn(0, 500, "blocks"))->group("terrain");
  app->add_option("--block-size", o->block_size_m, "block edge, m (0.20)")->check(RealIn(0.02, 1.0, "metres"))->group("terrain");
  app->add_option("--block-mass", o->block_mass_kg, "block mass, kg (3.0)")->check(RealIn(0.01, 1000, "kg"))->group("terrain");
  app->add_option("--mu", o->mu, "ground friction coefficient (default 1.0)")->check(RealIn(0, 10, "a friction coefficient"))->group("terrain");
  app->add_option("--gravity", o->gravity_mps2, "m/s^2 along -z (default 9.81; 0 for terrain space)")
      ->check(RealIn(0, 100, "m/s^2 (>= 0: gravity pulls down)"))
      ->group("terrain");

  app->add_option("--fault", raw->faults,
                  "t=T,kind=bus_off|silent|drop|corrupt|sensor_nan|sensor_stuck|sensor_clamp,target=BUS_OR_DEVICE"
                  "[,dur=D][,rate=R]: a device or bus fault from T for D s (default: to the end), through the "
                  "simulated wire (repeatable; sim_host/fault_spec.h)")
      ->group("disturbances and model mismatch");
  app->add_option("--push", raw->pushes, "t=T,body=LINK,fx=FX,fy=FY,fz=FZ,dur=D: force in world axes (N) on LINK's body during [T, T+D) s (repeatable)")
      ->group("disturbances and model mismatch");
  app->add_option("--mass-scale", raw->mass_scales, "LINK=F: scale LINK's mass and inertia in the plant by F; the firmware keeps the nominal model (repeatable)")
      ->group("disturbances and model mismatch");
  app->add_option("--force-comp", raw->force_comp, "on|off: CoM offset / external force compensation (thesis 3.7, Eq. 3.45; default on)")
      ->check(CLI::Validator(
          [](std::string& v) { return v == "on" || v == "off" ? std::string() : "needs on or off, got '" + v + "'"; }, "",
          ""))
      ->group("disturbances and model mismatch");

  app->add_option("--rate", o->rate_Hz, "control and bus-cycle rate, Hz (default 1000: the --config loop rate)")
      ->check(RealIn(10, 100000, "Hz"))
      ->group("timing and solver");
  app->add_option("--substeps", o->substeps, "physics steps per control tick (default 1)")->check(IntIn(1, 100, "steps"))->group("timing and solver");
  app->add_option("--ode-iterations", o->ode_iterations, "QuickStep iterations (default 20)")
      ->check(IntIn(1, 10000, "iterations"))
      ->group("timing and solver");
  app->add_option("--ode-sor", o->ode_sor, "QuickStep over-relaxation (default 1.3)")->check(RealIn(0.1, 2.0, "a factor"))->group("timing and solver");
  app->add_option("--min-inertia", o->min_inertia_kgm2, "smallest body inertia in the plant, kg m^2 (default 0.01; 0 = URDF)")
      ->check(RealIn(0, 10, "kg m^2"))
      ->group("timing and solver");
  app->add_flag("--exact-solver", o->exact_solver, "dWorldStep instead of QuickStep (about 10x slower)")->group("timing and solver");

  app->add_option("--actuator-law", o->actuator_law, "implicit (default: the impedance law with the joint state at the end of each physics step) or explicit")
      ->check(OneOf({"implicit", "explicit"}, "actuator law"))
      ->group("devices");
  app->add_option("--latency-ticks", o->latency_ticks, "0..8 (default 0): actuators apply a command this many ticks late")
      ->check(IntIn(0, 8, "ticks"))
      ->group("devices");
  app->add_option("--delay-comp", raw->delay_comp,
                  "on|off: fixed-delay compensation, the ID on the state predicted T ticks ahead (thesis 6.2.4; default off)")
      ->check(OneOf({"on", "off"}, "delay compensation"))
      ->group("devices");
  app->add_option("--delay-comp-ticks", raw->delay_comp_ticks, "T in 0..8: the delay compensated (default: --latency-ticks)")
      ->check(IntIn(0, 8, "ticks"))
      ->group("devices");
  app->add_option("--coulomb", o->coulomb_Nm, "joint Coulomb friction for every joint, N m (default: URDF friction)")
      ->check(RealIn(0, big, "N m"))
      ->group("devices");
  app->add_option("--viscous", o->viscous_Nms, "joint viscous friction for every joint, N m s/rad (default: URDF damping)")
      ->check(RealIn(0, big, "N m s/rad"))
      ->group("devices");
  app->add_option("--encoder-bits", o->encoder_bits, "encoder counts per revolution = 2^N (default 18)")
      ->check(IntIn(8, 32, "bits"))
      ->group("devices");
  app->add_option("--sensor-noise", o->sensor_noise, "scale of IMU/F-T noise and bias (default 1; 0 = ideal)")
      ->check(RealIn(0, 1000, "a scale"))
      ->group("devices");
  AddModelErrorOptions(app.get(), &raw->model_error);
  AddManipulationOptions(app.get(), &raw->manipulation);
  AddWalkOptions(app.get(), &o->walk);
  AddOperatorOptions(app.get(), &o->operator_link);
  return app;
}

// CLI11's message, as "OPTION: what is wrong" where it names one.
std::string Message(const CLI::ParseError& e) {
  std::string m = e.what();
  // CLI::ExtrasError: "The following argument was (arguments were) not expected: ..."
  if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::ExtrasError)) m += " (see sim --help)";
  return m;
}

}  // namespace

const std::vector<std::string>& ScenarioNames() {
  static const std::vector<std::string> names = {"hold",     "stand", "shift",     "squat",     "one_foot",
                                                 "walk",     "reach", "keyframes", "wall_press"};
  return names;
}

const std::vector<std::string>& TerrainNames() {
  static const std::vector<std::string> names = {"flat", "slope", "stairs", "blocks", "space"};
  return names;
}

bool IsBalanceScenario(const std::string& scenario) {
  return scenario == "stand" || scenario == "shift" || scenario == "squat" || scenario == "one_foot" ||
         scenario == "walk" || IsManipulationScenario(scenario);
}

std::string SimHelpText() {
  SimOptions o;
  RawOptions raw;
  return MakeApp(&o, &raw)->help();
}

bool ParsePushSpec(const std::string& text, PushSpec* push, std::string* error) {
  PushSpec p;
  bool have_t = false;
  for (const std::string& field : Split(text, ',')) {
    const auto eq = field.find('=');
    if (eq == std::string::npos) {
      *error = "expected key=value, got '" + field + "'";
      return false;
    }
    const std::string key = field.substr(0, eq), value = field.substr(eq + 1);
    if (key == "body") {
      if (value.empty()) {
        *error = "body needs a link name";
        return false;
      }
      p.body = value;
      continue;
    }
    double v = 0.0;
    if (!Ok(ParseFiniteReal(value, &v))) {
      *error = "" + key + " needs a number, got '" + value + "'";
      return false;
    }
    // Bounds the plant can take (ODE asserts on forces of 1e150 N): 1e6 N is 600 robot weights.
    if (key == "t") {
      if (v < 0 || v > 1e6) {
        *error = "t must be in [0, 1e6] s";
        return false;
      }
      p.t_s = v;
      have_t = true;
    } else if (key == "dur") {
      if (v <= 0 || v > 1e6) {
        *error = "dur must be in (0, 1e6] s";
        return false;
      }
      p.dur_s = v;
    } else if (key == "fx" || key == "fy" || key == "fz") {
      if (std::fabs(v) > kMaxPushForce_N) {
        *error = key + " must be within +-1e6 N, got '" + value + "'";
        return false;
      }
      p.force_N[key == "fx" ? 0 : key == "fy" ? 1 : 2] = v;
    } else {
      *error = "unknown key '" + key + "' (t, body, fx, fy, fz, dur)";
      return false;
    }
  }
  if (!have_t) {
    *error = "t=SECONDS is required";
    return false;
  }
  *push = p;
  return true;
}

bool ParseMassScale(const std::string& text, MassScale* scale, std::string* error) {
  const auto eq = text.find('=');
  double f = 0.0;
  // Factors beyond [1e-3, 1e3] break the plant's solver (ODE asserts at 1e300).
  if (eq == std::string::npos || eq == 0 || !Ok(ParseFiniteReal(text.substr(eq + 1), &f)) || f < 1e-3 || f > 1e3) {
    *error = "expected LINK=FACTOR with FACTOR in [0.001, 1000], got '" + text + "'";
    return false;
  }
  scale->link = text.substr(0, eq);
  scale->factor = f;
  return true;
}

int ParseSimArgs(int argc, const char* const* argv, SimOptions* o, std::string* error, std::string* help) {
  SimOptions opt;
  RawOptions raw;
  std::unique_ptr<CLI::App> app = MakeApp(&opt, &raw);
  try {
    app->parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    *help = app->help();
    return 1;
  } catch (const CLI::ParseError& e) {
    *error = Message(e);
    return -1;
  }
  opt.seed = std::strtoull(raw.seed.c_str(), nullptr, 10);
  opt.force_compensation = raw.force_comp == "on";
  opt.delay_comp = raw.delay_comp == "on";
  if (raw.delay_comp_ticks >= 0 && !opt.delay_comp) {
    *error = "--delay-comp-ticks " + std::to_string(raw.delay_comp_ticks) + " needs --delay-comp on";
    return -1;
  }
  opt.delay_comp_ticks = raw.delay_comp_ticks >= 0 ? raw.delay_comp_ticks : opt.latency_ticks;
  for (const std::string& v : raw.pushes) {
    PushSpec p;
    if (!ParsePushSpec(v, &p, error)) {
      *error = "--push: " + *error;
      return -1;
    }
    opt.pushes.push_back(p);
  }
  for (const std::string& v : raw.faults) {
    FaultSpec f;
    if (!ParseFaultSpec(v, &f, error)) {
      *error = "--fault: " + *error;
      return -1;
    }
    opt.faults.push_back(f);
  }
  for (const std::string& v : raw.mass_scales) {
    MassScale m;
    if (!ParseMassScale(v, &m, error)) {
      *error = "--mass-scale: " + *error;
      return -1;
    }
    opt.mass_scales.push_back(m);
  }
  if (!ApplyModelErrorOptions(raw.model_error, &opt.model_error, error)) return -1;
  for (const std::string& t : OldTerrainScenarios()) {
    if (opt.scenario != t) continue;
    if (app->count("--terrain") > 0) {
      *error = "--scenario " + t + " is a terrain: use --scenario hold --terrain " + t;
      return -1;
    }
    std::fprintf(stderr, "sim: --scenario %s is deprecated: use --scenario hold --terrain %s\n", t.c_str(), t.c_str());
    opt.scenario = "hold";
    opt.terrain = t;
  }
  if (!opt.log_path.empty() && opt.log_path == opt.record_path) {
    *error = "--log and --record name the same file '" + opt.log_path + "'";
    return -1;
  }
  if (!opt.replay_path.empty() && (opt.replay_path == opt.log_path || opt.replay_path == opt.record_path)) {
    *error = "--replay-out names the same file as --log or --record: '" + opt.replay_path + "'";
    return -1;
  }
  if (!ApplyManipulationOptions(raw.manipulation, opt.scenario, &opt.manipulation, error)) return -1;
  if (opt.walk.middle == "flywheel" && opt.scenario != "stand" && opt.scenario != "one_foot") {
    *error = "--middle flywheel: built for --scenario stand and one_foot only, not " + opt.scenario;
    return -1;
  }
  if ((opt.walk.middle == "timing" || opt.walk.middle == "all") && opt.scenario != "walk") {
    *error = "--middle " + opt.walk.middle + ": built for --scenario walk only, not " + opt.scenario;
    return -1;
  }
  if (opt.walk.middle == "placement" && opt.scenario != "walk" && opt.scenario != "stand") {
    *error = "--middle placement: built for --scenario walk and stand only, not " + opt.scenario;
    return -1;
  }
  if (opt.terrain == "space" && app->count("--gravity") == 0) opt.gravity_mps2 = 0.0;
  if (opt.log_rate_Hz > opt.rate_Hz) opt.log_rate_Hz = opt.rate_Hz;
  *o = opt;
  return 0;
}

}  // namespace fw::sim
