// sim_options.cc: command-line parsing for the simulation.
#include "sim_host/sim_options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <sstream>

namespace fw::sim {
namespace {

bool ToDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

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

}  // namespace

const std::vector<std::string>& ScenarioNames() {
  static const std::vector<std::string> names = {"flat",  "slope", "stairs", "blocks",   "space",
                                                 "stand", "shift", "squat",  "one_foot", "walk"};
  return names;
}

bool IsBalanceScenario(const std::string& scenario) {
  return scenario == "stand" || scenario == "shift" || scenario == "squat" || scenario == "one_foot" ||
         scenario == "walk";
}

std::string TerrainOf(const SimOptions& o) {
  if (!o.terrain.empty()) return o.terrain;
  return IsBalanceScenario(o.scenario) ? "flat" : o.scenario;
}

std::string SimHelpText() {
  return R"(usage: sim [--scenario NAME] [--duration S] [--seed N] [--log FILE.csv] [options]

Runs the firmware's controller on the simulated robot: the firmware's commands leave as CAN
frames through drivers/ and the in-memory bus (hal/sim), simulated actuators and sensors answer
as CAN frames, ODE is the plant. Same options and seed -> identical log bytes.

scenarios (--scenario, default flat):
  flat     flat ground
  slope    flat ground, then a ramp ahead (--slope-deg, --slope-start, --slope-length)
  stairs   flat ground, then steps up ahead (--stair-height, --stair-depth, --stair-count,
           --stair-start)
  blocks   flat ground with loose dynamic boxes ahead (--block-count, --block-size,
           --block-mass)
  space    no ground and no gravity (the robot floats; use with --push)
  (the five above run the hold-posture behaviour; the four below the whole-body controller:
  estimator -> balance behaviour -> ID QP -> joint law, after a hold-posture start-up of about
  1.5 s; flat ground)
  stand    double-support standing balance (use with --push, --mass-scale)
  shift    CoM over the left foot and back (about 8 s)
  squat    CoM 10 cm down and back up (about 8 s)
  one_foot CoM over the left foot, right foot lifted 5 cm, 5 s on one foot, down and back
           (about 15 s)
  walk     walking (firmware/walking/): a velocity command or a footstep list, see below
  --terrain flat|slope|stairs|blocks   the world under any scenario (default: the scenario's
           own, flat for the whole-body ones)

run:
  --duration S          simulated time, s (default 10)
  --seed N              seed for ODE and every sensor/terrain random number (default 1)
  --log FILE.csv        write the CSV log (header row; t, base pose, com, cop, foot forces,
                        sole poses, q/qd/tau of every joint)
  --log-rate HZ         log rows per simulated second (default 200; at most --rate)
  --log-precision N     significant digits in the log (default 9, up to 17)
  --record FILE         record every tick's decoded sensor frame, controller time and the
                        firmware's commands (binary tick file for tools/replay, fw-robot --bench)
  --urdf FILE           robot description (default: the robot the firmware was built for)
  --realtime            pace the run to the wall clock (default: as fast as possible)
  --quiet               no progress line
terrain:
  --slope-deg A (10)  --slope-start X m (1.0)  --slope-length L m (4.0)
  --stair-height H m (0.15)  --stair-depth D m (0.30)  --stair-count N (5)  --stair-start X m (1.0)
  --block-count N (20)  --block-size S m (0.20)  --block-mass M kg (3.0)
  --mu MU               ground friction coefficient (default 1.0)
  --gravity G           m/s^2 along -z (default 9.81; 0 for scenario space)
disturbances and model mismatch (repeatable):
  --push t=T,body=LINK,fx=FX,fy=FY,fz=FZ,dur=D
                        force in world axes (N) on LINK's body during [T, T+D) s
  --mass-scale LINK=F   scale LINK's mass and inertia in the plant by F (the firmware keeps
                        the nominal model)
  --force-comp on|off   whole-body controller: CoM offset / external force compensation
                        (thesis 3.7, Eq. 3.45; default on)
)" + std::string(WalkHelpText()) + R"(timing and solver:
  --rate HZ             control and bus-cycle rate (default 1000)
  --substeps N          physics steps per control tick (default 1)
  --ode-iterations N    QuickStep iterations (default 20)
  --ode-sor W           QuickStep over-relaxation (default 1.3)
  --min-inertia I       smallest body inertia in the plant, kg m^2 (default 0.01; 0 = URDF)
  --exact-solver        dWorldStep instead of QuickStep (about 10x slower)
devices:
  --actuator-law L      implicit (default: the impedance law with the joint state at the end
                        of each physics step) or explicit (state at its start)
  --latency-ticks N     0 (default) or 1: actuators apply a command one tick late
  --coulomb NM          joint Coulomb friction for every joint (default: URDF friction)
  --viscous NMS         joint viscous friction for every joint (default: URDF damping)
  --encoder-bits N      encoder counts per revolution = 2^N (default 18)
  --sensor-noise S      scale of IMU/F-T noise and bias (default 1; 0 = ideal)
  --help                this text
)";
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
    if (!ToDouble(value, &v)) {
      *error = "" + key + " needs a number, got '" + value + "'";
      return false;
    }
    if (key == "t") {
      if (v < 0) {
        *error = "t must be >= 0";
        return false;
      }
      p.t_s = v;
      have_t = true;
    } else if (key == "dur") {
      if (v <= 0) {
        *error = "dur must be > 0";
        return false;
      }
      p.dur_s = v;
    } else if (key == "fx") {
      p.force_N.x() = v;
    } else if (key == "fy") {
      p.force_N.y() = v;
    } else if (key == "fz") {
      p.force_N.z() = v;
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
  if (eq == std::string::npos || eq == 0 || !ToDouble(text.substr(eq + 1), &f) || f <= 0) {
    *error = "expected LINK=FACTOR with FACTOR > 0, got '" + text + "'";
    return false;
  }
  scale->link = text.substr(0, eq);
  scale->factor = f;
  return true;
}

int ParseSimArgs(int argc, const char* const* argv, SimOptions* o, std::string* error, std::string* help) {
  SimOptions opt;
  bool gravity_given = false;
  using Handler = std::function<bool(const std::string&)>;
  auto real = [&](double* dst, double lo, double hi, const char* what) -> Handler {
    return [=](const std::string& v) {
      double x = 0.0;
      if (!ToDouble(v, &x) || x < lo || x > hi) {
        std::ostringstream s;
        s << "needs " << what << " in [" << lo << ", " << hi << "], got '" << v << "'";
        *error = s.str();
        return false;
      }
      *dst = x;
      return true;
    };
  };
  auto integer = [&](int* dst, long long lo, long long hi, const char* what) -> Handler {
    return [=](const std::string& v) {
      long long x = 0;
      if (!ToInt(v, &x) || x < lo || x > hi) {
        std::ostringstream s;
        s << "needs " << what << " in [" << lo << ", " << hi << "], got '" << v << "'";
        *error = s.str();
        return false;
      }
      *dst = static_cast<int>(x);
      return true;
    };
  };
  const double big = 1e9;
  std::map<std::string, Handler> with_value = {
      {"--scenario",
       [&](const std::string& v) {
         for (const std::string& n : ScenarioNames()) {
           if (n == v) {
             opt.scenario = v;
             return true;
           }
         }
         *error = "unknown scenario '" + v + "' (flat, slope, stairs, blocks, space, stand, shift, squat, one_foot, walk)";
         return false;
       }},
      {"--terrain",
       [&](const std::string& v) {
         if (v != "flat" && v != "slope" && v != "stairs" && v != "blocks") {
           *error = "unknown terrain '" + v + "' (flat, slope, stairs, blocks)";
           return false;
         }
         opt.terrain = v;
         return true;
       }},
      {"--duration", real(&opt.duration_s, 1e-3, 1e6, "seconds")},
      {"--seed",
       [&](const std::string& v) {
         long long x = 0;
         if (!ToInt(v, &x) || x < 0) {
           *error = "needs a non-negative integer, got '" + v + "'";
           return false;
         }
         opt.seed = static_cast<std::uint64_t>(x);
         return true;
       }},
      {"--log",
       [&](const std::string& v) {
         if (v.empty()) {
           *error = "needs a file name";
           return false;
         }
         opt.log_path = v;
         return true;
       }},
      {"--record",
       [&](const std::string& v) {
         opt.record_path = v;
         return !v.empty() || (*error = "needs a file name", false);
       }},
      {"--log-rate", real(&opt.log_rate_Hz, 1e-3, 1e6, "rows per second")},
      {"--log-precision", integer(&opt.log_precision, 3, 17, "digits")},
      {"--urdf",
       [&](const std::string& v) {
         opt.urdf = v;
         return !v.empty() || (*error = "needs a file name", false);
       }},
      {"--slope-deg", real(&opt.slope_deg, -45, 45, "degrees")},
      {"--slope-start", real(&opt.slope_start_m, 0.3, 100, "metres")},
      {"--slope-length", real(&opt.slope_length_m, 0.1, 100, "metres")},
      {"--stair-height", real(&opt.stair_height_m, 0.005, 0.5, "metres")},
      {"--stair-depth", real(&opt.stair_depth_m, 0.05, 5, "metres")},
      {"--stair-count", integer(&opt.stair_count, 1, 100, "steps")},
      {"--stair-start", real(&opt.stair_start_m, 0.3, 100, "metres")},
      {"--block-count", integer(&opt.block_count, 0, 500, "blocks")},
      {"--block-size", real(&opt.block_size_m, 0.02, 1.0, "metres")},
      {"--block-mass", real(&opt.block_mass_kg, 0.01, 1000, "kg")},
      {"--mu", real(&opt.mu, 0, 10, "a friction coefficient")},
      {"--gravity",
       [&](const std::string& v) {
         gravity_given = true;
         return real(&opt.gravity_mps2, -100, 100, "m/s^2")(v);
       }},
      {"--push",
       [&](const std::string& v) {
         PushSpec p;
         if (!ParsePushSpec(v, &p, error)) return false;
         opt.pushes.push_back(p);
         return true;
       }},
      {"--mass-scale",
       [&](const std::string& v) {
         MassScale m;
         if (!ParseMassScale(v, &m, error)) return false;
         opt.mass_scales.push_back(m);
         return true;
       }},
      {"--rate", real(&opt.rate_Hz, 10, 100000, "Hz")},
      {"--substeps", integer(&opt.substeps, 1, 100, "steps")},
      {"--ode-iterations", integer(&opt.ode_iterations, 1, 10000, "iterations")},
      {"--ode-sor", real(&opt.ode_sor, 0.1, 2.0, "a factor")},
      {"--min-inertia", real(&opt.min_inertia_kgm2, 0, 10, "kg m^2")},
      {"--actuator-law",
       [&](const std::string& v) {
         if (v != "implicit" && v != "explicit") {
           *error = "needs implicit or explicit, got '" + v + "'";
           return false;
         }
         opt.actuator_law = v;
         return true;
       }},
      {"--latency-ticks", integer(&opt.latency_ticks, 0, 1, "ticks")},
      {"--force-comp",
       [&](const std::string& v) {
         if (v != "on" && v != "off") {
           *error = "needs on or off, got '" + v + "'";
           return false;
         }
         opt.force_compensation = v == "on";
         return true;
       }},
      {"--coulomb", real(&opt.coulomb_Nm, 0, big, "N m")},
      {"--viscous", real(&opt.viscous_Nms, 0, big, "N m s/rad")},
      {"--encoder-bits", integer(&opt.encoder_bits, 8, 32, "bits")},
      {"--sensor-noise", real(&opt.sensor_noise, 0, 1000, "a scale")},
  };
  AddWalkOptions(&with_value, &opt.walk, error);
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    std::string value;
    bool inline_value = false;
    const auto eq = arg.find('=');
    if (arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      inline_value = true;
    }
    if (arg == "--help" || arg == "-h") {
      *help = SimHelpText();
      return 1;
    }
    if (arg == "--realtime" || arg == "--quiet" || arg == "--exact-solver") {
      if (inline_value) {
        *error = arg + " takes no value";
        return -1;
      }
      if (arg == "--realtime") opt.realtime = true;
      if (arg == "--quiet") opt.quiet = true;
      if (arg == "--exact-solver") opt.exact_solver = true;
      continue;
    }
    const auto it = with_value.find(arg);
    if (it == with_value.end()) {
      *error = "unknown option '" + arg + "' (see sim --help)";
      return -1;
    }
    if (!inline_value) {
      if (i + 1 >= argc) {
        *error = arg + " needs a value";
        return -1;
      }
      value = argv[++i];
    }
    if (!it->second(value)) {
      *error = arg + ": " + *error;
      return -1;
    }
  }
  if (opt.scenario == "space" && !gravity_given) opt.gravity_mps2 = 0.0;
  if (opt.log_rate_Hz > opt.rate_Hz) opt.log_rate_Hz = opt.rate_Hz;
  *o = opt;
  return 0;
}

}  // namespace fw::sim
