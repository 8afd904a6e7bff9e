// summary_kv.cc: the push-recovery monitor and the "sim-kv:" summary line of `sim --summary-kv`.
#include "sim_host/summary_kv.h"

#include <charconv>
#include <cmath>

namespace fw::sim {

PushRecoveryMonitor::PushRecoveryMonitor(const LockstepRunner& runner, double push_t_s)
    : push_t_s_(push_t_s),
      pelvis_(runner.robot().root_link()),
      soles_{runner.robot().FindLink("l_sole"), runner.robot().FindLink("r_sole")},
      z0_m_(runner.world().LinkPose(runner.robot().root_link()).translation().z()) {}

void PushRecoveryMonitor::Observe(const LockstepRunner& r) {
  const double t = r.time_s();
  const Vec3 pp = r.world().LinkPose(pelvis_).translation();
  if (t < push_t_s_ - 1e-9) {  // before the push: remember where the robot stands
    pelvis0_ = pp.head<2>();
    for (int f = 0; f < 2; ++f) sole0_[f] = r.world().LinkPose(soles_[f]).translation();
    return;
  }
  const double d = (pp.head<2>() - pelvis0_).norm();
  max_dev_m_ = std::fmax(max_dev_m_, d);
  for (int f = 0; f < 2; ++f) {
    max_sole_m_ = std::fmax(max_sole_m_, (r.world().LinkPose(soles_[f]).translation() - sole0_[f]).norm());
  }
  if (pp.z() < kFallHeightFraction * z0_m_) fell_ = true;
  if (d > kBackWithin_m) {
    back_since_s_ = -1.0;
  } else if (back_since_s_ < 0.0) {
    back_since_s_ = t;
  }
}

const char* OutcomeKey(Outcome outcome) {
  switch (outcome) {
    case Outcome::kStanding: return "standing";
    case Outcome::kFloating: return "floating";
    case Outcome::kFell: return "fell";
    case Outcome::kLeftTheGround: return "left_the_ground";
    case Outcome::kDrifted: return "drifted";
  }
  return "unknown";
}

namespace {

class KvLine {
 public:
  void Text(const char* key, const std::string& value) { line_ += std::string(" ") + key + "=" + value; }
  void Real(const char* key, double value) {
    // The shortest text that reads back as the same double: a sweep's numbers are the run's.
    char buf[64];
    const std::to_chars_result r = std::to_chars(buf, buf + sizeof(buf), value);
    Text(key, std::string(buf, r.ptr));
  }
  void Int(const char* key, long long value) { Text(key, std::to_string(value)); }
  const std::string& line() const { return line_; }

 private:
  std::string line_ = "sim-kv:";
};

}  // namespace

std::string SummaryKvLine(const SimOptions& o, const LockstepRunner& runner, const Verdict& verdict,
                          const PushRecoveryMonitor* push, double wall_s, double cpu_s) {
  const RunStats& s = runner.stats();
  KvLine kv;
  const WalkScenario* walk = runner.walk();
  const bool walked = walk != nullptr && verdict.outcome == Outcome::kStanding && walk->figures().steps > 0;
  kv.Text("scenario", o.scenario);
  kv.Text("terrain", o.terrain);
  kv.Int("seed", static_cast<long long>(o.seed));
  kv.Real("sim_time_s", runner.time_s());
  kv.Text("outcome", walked ? "walked" : OutcomeKey(verdict.outcome));
  kv.Int("exit_status", verdict.exit_status);
  kv.Real("pelvis_z_start_m", s.pelvis_z_start_m);
  kv.Real("pelvis_z_min_m", s.pelvis_z_min_m);
  kv.Real("pelvis_z_final_m", s.pelvis_z_final_m);
  kv.Real("max_pelvis_tilt_rad", s.max_pelvis_tilt_rad);
  kv.Real("pelvis_drift_m", (s.pelvis_xy_final_m - s.pelvis_xy_start_m).norm());
  kv.Int("limit_hit_ticks", s.limit_hit_ticks);
  kv.Int("safety_trips", runner.runtime().safety().tripped() ? 1 : 0);
  if (IsBalanceScenario(o.scenario)) {
    const controller::ControllerStats& cs = runner.controller().stats();
    kv.Text("controller_mode", controller::ControllerModeName(runner.controller().mode()));
    kv.Int("qp_failure_ticks", static_cast<long long>(cs.qp_failure_ticks));
    kv.Int("fallbacks", static_cast<long long>(cs.fallbacks));
  }
  if (!o.pushes.empty()) {
    kv.Real("push_impulse_Ns", s.push_impulse_Ns.norm());
    kv.Real("push_impulse_x_Ns", s.push_impulse_Ns.x());
    kv.Real("push_impulse_y_Ns", s.push_impulse_Ns.y());
  }
  if (push != nullptr) {
    const bool fallback = runner.controller().mode() != controller::ControllerMode::kBalance;
    // Standing: the issue 6 criterion. Walking leaves its start and steps on purpose: there a
    // push is recovered when the robot neither fell nor left whole-body control.
    const bool recovered = walk != nullptr
                               ? !push->fell() && !fallback && verdict.exit_status == 0
                               : push->RecoveredStanding(fallback);
    kv.Real("push_t_s", push->push_t_s());
    kv.Real("push_max_pelvis_dev_m", push->max_pelvis_dev_m());
    kv.Real("push_recover_time_s", push->recover_time_s());
    kv.Real("push_max_sole_move_m", push->max_sole_move_m());
    kv.Int("push_fell", push->fell() ? 1 : 0);
    kv.Int("push_stepped", push->stepped() ? 1 : 0);
    kv.Int("push_fallback", fallback ? 1 : 0);
    kv.Int("push_recovered", recovered ? 1 : 0);
    if (walk == nullptr) {
      // Steps allowed (recovery steps, issue 15): no fall, still in whole-body control and back
      // with the standing balance at the end.
      const bool stood = !push->fell() && !fallback && verdict.exit_status == 0 &&
                         !runner.controller().recovering();
      kv.Int("push_stood", stood ? 1 : 0);
    }
  }
  if (runner.controller().config().recovery.enabled) {
    const controller::RecoveryStats& r = runner.controller().recovery_stats();
    kv.Int("recovery_triggers", r.triggers);
    kv.Int("recovery_started", r.started);
    kv.Int("recovery_completed", r.completed);
    kv.Int("recovery_steps", runner.controller().walking().gait().counters().steps);
    kv.Real("recovery_max_excursion_m", r.max_excursion_m);
  }
  if (walk != nullptr) {
    const WalkFigures& f = walk->figures();
    kv.Real("walk_distance_m", f.distance_m);
    kv.Real("walk_average_speed_mps", f.average_speed_mps);
    kv.Int("walk_steps", f.steps);
    kv.Int("walk_fell", f.fell ? 1 : 0);
    kv.Real("walk_max_placement_error_m", f.max_placement_error_m);
    kv.Real("walk_com_tracking_rms_m", f.com_tracking_rms_m);
  }
  kv.Real("wall_s", wall_s);
  kv.Real("cpu_s", cpu_s);
  return kv.line();
}

}  // namespace fw::sim
