// experiment_suite.cc: judging, summaries and CSV output of the reduced-model experiments.
#include "tools/experiments/experiment_suite.h"

#include <cstdio>
#include <fstream>

namespace experiments {

namespace {

const char* const kGaitName[2] = {"x", "y"};
const char* const kStrategyName[3] = {"placement", "timing", "both"};
const char* const kAxisName[2] = {"sagittal", "coronal"};
const char* const kControllerName[2] = {"ddp", "qp"};

std::string Fmt(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

const char* Outcome(const FlywheelPushResult& r) {
  if (r.recovered) return "recovered";
  if (r.fell) return "fell";
  if (r.angle_limit_exceeded) return "angle_limit_exceeded";
  return "not_settled";
}

}  // namespace

std::string WalkPushSummary(const WalkPushResult& r) {
  return std::string("experiment: walk_push result=") + (r.pass ? "PASS" : "FAIL") +
         " steps_to_recover=" + std::to_string(r.steps_to_recover) +
         " first_step_width_m=" + Fmt("%.3f", r.first_step_width_m) +
         " second_step_width_m=" + Fmt("%.3f", r.second_step_width_m) +
         " nominal_step_width_m=" + Fmt("%.3f", r.nominal_step_width_m) +
         " two_step_pattern=" + (r.two_step_pattern ? "yes" : "no") +
         " cop_saturated=" + (r.cop_saturated_after_push ? "yes" : "no") +
         " fell=" + (r.fell ? "yes" : "no");
}

BasinSet RunBasins(const SuiteOptions& o) {
  BasinSet b;
  bool pass = true;
  for (int g = 0; g < 2; ++g) {
    for (int s = 0; s < 3; ++s) {
      BasinOptions bo;
      bo.gait = g == 0 ? Gait::kForwardX : Gait::kInPlaceY;
      bo.strategy = static_cast<fw::middle::SteppingStrategy>(s);
      bo.phase_points = o.basin_phase_points;
      bo.dv_points = o.basin_dv_points;
      bo.dv_max_mps = g == 0 ? o.basin_dv_max_x_mps : o.basin_dv_max_y_mps;
      b.maps[g][s] = RunBasin(bo);
      pass = pass && b.maps[g][s].warmup_periodic;
    }
    // Thesis 6.1.1 / Fig. 6.1: combining both strategies enlarges the basin beyond either.
    pass = pass && b.maps[g][2].recovered_fraction > b.maps[g][0].recovered_fraction &&
           b.maps[g][2].recovered_fraction > b.maps[g][1].recovered_fraction;
  }
  b.pass = pass;
  return b;
}

std::string BasinSummary(const BasinSet& b, const SuiteOptions& o) {
  std::string line = std::string("experiment: basins result=") + (b.pass ? "PASS" : "FAIL");
  for (int g = 0; g < 2; ++g) {
    for (int s = 0; s < 3; ++s) {
      line += std::string(" ") + kGaitName[g] + "_" + kStrategyName[s] + "=" +
              Fmt("%.3f", b.maps[g][s].recovered_fraction);
    }
  }
  line += " grid=" + std::to_string(o.basin_phase_points) + "x" + std::to_string(o.basin_dv_points);
  line += " dv_max_x_mps=" + Fmt("%.2f", o.basin_dv_max_x_mps) +
          " dv_max_y_mps=" + Fmt("%.2f", o.basin_dv_max_y_mps);
  return line;
}

FlywheelSet RunFlywheels(const SuiteOptions& o) {
  FlywheelSet f;
  for (int axis = 0; axis < 2; ++axis) {
    for (int c = 0; c < 2; ++c) {
      // 5.3.2: 350 N backwards (sagittal), 200 N to the left (coronal), 0.1 s each.
      const double force = axis == 0 ? -350.0 : 200.0;
      f.runs[axis][c] = RunFlywheelPush(MakeFlywheelPush(
          axis, force, static_cast<FlywheelController>(c), o.flywheel_torque_max_Nm,
          o.flywheel_angle_max_rad));
    }
  }
  // The flywheel QP recovers both pushes; DDP's clamped policy fails the sideways one.
  f.pass = f.runs[0][1].recovered && f.runs[1][1].recovered && !f.runs[1][0].recovered;
  return f;
}

std::string FlywheelSummary(const FlywheelSet& f, const SuiteOptions& o) {
  std::string line = std::string("experiment: flywheel_push result=") + (f.pass ? "PASS" : "FAIL");
  for (int axis = 0; axis < 2; ++axis) {
    for (int c = 0; c < 2; ++c) {
      const FlywheelPushResult& r = f.runs[axis][c];
      const std::string key = std::string(kAxisName[axis]) + "_" + kControllerName[c];
      line += " " + key + "=" + Outcome(r) + " " + key + "_max_angle_rad=" +
              Fmt("%.3f", r.max_abs_angle_rad) + " " + key + "_max_com_offset_m=" +
              Fmt("%.3f", r.max_com_offset_m);
    }
  }
  line += " torque_max_Nm=" + Fmt("%.0f", o.flywheel_torque_max_Nm) +
          " angle_max_rad=" + Fmt("%.2f", o.flywheel_angle_max_rad);
  return line;
}

bool WriteWalkPushCsv(const WalkPushResult& r, const std::string& dir) {
  std::ofstream t(dir + "/walk_push_ticks.csv");
  t << "t_s,com_y_m,com_yd_mps,cop_y_m,stance_y_m,next_foot_y_m,time_to_touchdown_s,cop_saturated\n";
  for (const TickRecord& k : r.ticks) {
    t << k.t_s << ',' << k.com(1) << ',' << k.com(3) << ',' << k.cop(1) << ',' << k.stance(1)
      << ',' << k.next_foot(1) << ',' << k.time_to_touchdown_s << ',' << (k.cop_saturated ? 1 : 0)
      << '\n';
  }
  std::ofstream s(dir + "/walk_push_steps.csv");
  s << "t_s,foot_y_m,offset_y_m\n";
  for (const StepRecord& k : r.steps) s << k.time_s << ',' << k.foot_xy_m(1) << ',' << k.offset_m(1) << '\n';
  return t.good() && s.good();
}

bool WriteBasinCsv(const BasinSet& b, const std::string& dir) {
  bool ok = true;
  for (int g = 0; g < 2; ++g) {
    for (int s = 0; s < 3; ++s) {
      const BasinMap& m = b.maps[g][s];
      std::ofstream f(dir + "/basin_" + kGaitName[g] + "_" + kStrategyName[s] + ".csv");
      f << "phase_s,dv_mps,steps\n";
      for (std::size_t i = 0; i < m.phases_s.size(); ++i) {
        for (std::size_t j = 0; j < m.dvs_mps.size(); ++j) {
          f << m.phases_s[i] << ',' << m.dvs_mps[j] << ',' << m.steps[i * m.dvs_mps.size() + j] << '\n';
        }
      }
      ok = ok && f.good();
    }
  }
  return ok;
}

bool WriteFlywheelCsv(const FlywheelSet& fs, const std::string& dir) {
  bool ok = true;
  for (int axis = 0; axis < 2; ++axis) {
    for (int c = 0; c < 2; ++c) {
      std::ofstream f(dir + "/flywheel_" + kAxisName[axis] + "_" + kControllerName[c] + ".csv");
      f << "t_s,x_m,theta_rad,xd_mps,thetad_radps,cop_m,tau_Nm\n";
      for (const FlywheelTick& k : fs.runs[axis][c].ticks) {
        f << k.t_s << ',' << k.x(0) << ',' << k.x(1) << ',' << k.x(2) << ',' << k.x(3) << ','
          << k.u(0) << ',' << k.u(1) << '\n';
      }
      ok = ok && f.good();
    }
  }
  return ok;
}

}  // namespace experiments
