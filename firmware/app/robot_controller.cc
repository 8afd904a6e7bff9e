// robot_controller.cc: the robot's controller behind the fw::app::Controller seam, its variants
// and the translation of its stage hook into tick probe marks.
#include "firmware/app/robot_controller.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "firmware/app/tick_record.h"

namespace fw::app {
namespace {

bool Is(const char* s, std::size_t n, const char* word) { return std::strlen(word) == n && std::strncmp(s, word, n) == 0; }

bool ParseOnOff(const char* s, std::size_t n, bool* out) {
  if (Is(s, n, "on")) {
    *out = true;
    return true;
  }
  if (Is(s, n, "off")) {
    *out = false;
    return true;
  }
  return false;
}

}  // namespace

Status ParseControllerVariant(const char* text, ControllerVariant* variant) {
  ControllerVariant v;
  const char* p = text == nullptr ? "" : text;
  for (int guard = 0; guard < 64; ++guard) {  // at most 64 fields
    while (*p == ' ') ++p;
    if (*p == '\0') {
      *variant = v;
      return Status::kOk;
    }
    const char* key = p;
    while (*p != '\0' && *p != ' ' && *p != '=') ++p;
    if (*p != '=') return Status::kParseError;
    const std::size_t key_n = static_cast<std::size_t>(p - key);
    const char* val = ++p;
    while (*p != '\0' && *p != ' ') ++p;
    const std::size_t val_n = static_cast<std::size_t>(p - val);
    if (Is(key, key_n, "task")) {
      bool found = false;
      for (behaviour::BalanceTask t : {behaviour::BalanceTask::kStand, behaviour::BalanceTask::kShiftLeft,
                                       behaviour::BalanceTask::kSquat, behaviour::BalanceTask::kStandOnLeft}) {
        if (Is(val, val_n, behaviour::BalanceTaskName(t))) {
          v.task = t;
          found = true;
        }
      }
      if (!found) return Status::kParseError;
    } else if (Is(key, key_n, "balance")) {
      if (!ParseOnOff(val, val_n, &v.balance_enabled)) return Status::kParseError;
    } else if (Is(key, key_n, "fcomp")) {
      if (!ParseOnOff(val, val_n, &v.force_compensation)) return Status::kParseError;
    } else if (Is(key, key_n, "gravity")) {
      char buf[40] = {};
      if (val_n == 0 || val_n >= sizeof(buf)) return Status::kParseError;
      std::memcpy(buf, val, val_n);
      char* end = nullptr;
      const double g = std::strtod(buf, &end);
      if (end != buf + val_n || !std::isfinite(g) || g < 0.0) return Status::kParseError;
      v.gravity_mps2 = g;
    } else if (Is(key, key_n, "walk")) {
      char buf[40] = {};
      if (val_n == 0 || val_n >= sizeof(buf)) return Status::kParseError;
      std::memcpy(buf, val, val_n);
      char* end = nullptr;
      const double w = std::strtod(buf, &end);
      if (end != buf + val_n || !std::isfinite(w) || w < 0.0) return Status::kParseError;
      v.walk_speed_mps = w;
    } else {
      return Status::kParseError;
    }
  }
  return Status::kParseError;
}

bool FormatControllerVariant(const ControllerVariant& v, char* out, std::size_t n) {
  if (n == 0) return false;
  // The shortest of 15..17 significant digits that reads back as the same double.
  char g[40] = {};
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(g, sizeof(g), "%.*g", digits, v.gravity_mps2);
    if (std::strtod(g, nullptr) == v.gravity_mps2) break;
  }
  const int len = std::snprintf(out, n, "task=%s balance=%s fcomp=%s gravity=%s", behaviour::BalanceTaskName(v.task),
                                v.balance_enabled ? "on" : "off", v.force_compensation ? "on" : "off", g);
  if (len < 0 || static_cast<std::size_t>(len) >= n) return false;
  if (v.walk_speed_mps < 0.0) return true;
  char w[40] = {};
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(w, sizeof(w), "%.*g", digits, v.walk_speed_mps);
    if (std::strtod(w, nullptr) == v.walk_speed_mps) break;
  }
  const std::size_t used = static_cast<std::size_t>(len);
  const int more = std::snprintf(out + used, n - used, " walk=%s", w);
  return more >= 0 && used + static_cast<std::size_t>(more) < n;
}

Status RobotController::Configure(const ControllerVariant& variant) {
  controller::ControllerConfig c;
  const Status s = controller::MakeDefaultControllerConfig(variant.task, &c);
  if (s != Status::kOk) return s;
  // As the simulation configures its scenarios (sim_host/lockstep_runner.cc).
  c.balance_enabled = variant.balance_enabled;
  c.force_compensation = c.offset_com_target = variant.force_compensation;
  if (variant.gravity_mps2 > 0.0) c.estimator.gravity_mps2 = variant.gravity_mps2;
  if (max_qp_iterations_ >= 0) c.id.max_qp_iterations = max_qp_iterations_;
  if (variant.walk_speed_mps >= 0.0) {
    // As sim_host/walk_scenario.cc configures scenario walk.
    c.walking_enabled = true;
    walking::ApplyWalkingIdWeights(&c.id);
    c.joint.alpha = walking::kWalkingVelocityAlpha;
    c.walking.handoff.synchronous = !deferred_planner_;
  }
  walk_sent_ = false;
  config_ = c;
  variant_ = variant;
  controller_.SetStageHook(&RobotController::OnStage, this);
  return controller_.Configure(config_);
}

void RobotController::Mark(probe::Component next) {
  probe::Sink* sink = probe::CurrentSink();
  if (sink == nullptr) {
    open_ = probe::Component::kCount;
    return;
  }
  if (open_ != probe::Component::kCount) sink->Leave(open_);
  open_ = next;
  if (next != probe::Component::kCount) sink->Enter(next);
}

void RobotController::OnStage(void* self, controller::ControllerStage stage) {
  RobotController* rc = static_cast<RobotController*>(self);
  using S = controller::ControllerStage;
  using C = probe::Component;
  switch (stage) {
    case S::kTickStart: rc->Mark(C::kEstimator); break;
    case S::kEstimatorDone: {
      const controller::ControllerMode m = rc->controller_.mode();
      const bool whole_body = m == controller::ControllerMode::kHandover || m == controller::ControllerMode::kBalance;
      rc->Mark(whole_body ? C::kModelTerms : C::kBehaviour);
      break;
    }
    case S::kModelDone: rc->Mark(C::kCostAssembly); break;
    case S::kAssemblyDone: rc->Mark(C::kQpSolve); break;
    case S::kSolveDone: rc->Mark(C::kJointLaw); break;
    case S::kTickEnd: rc->Mark(C::kCount); break;
  }
}

Status ConfigureFromRecording(const char* recording_path, RobotController* controller) {
  TickReader reader;
  const Status r = reader.Open(recording_path);
  if (r != Status::kOk) return r;
  ControllerVariant v;
  const Status p = ParseControllerVariant(reader.header().controller.data(), &v);
  if (p != Status::kOk) return p;
  return controller->Configure(v);
}

Status RobotController::Step(const hal::SensorFrame& sensors, double t_s, hal::CommandFrame* out) {
  constexpr double kMaxTime_s = 1e9;  // ~30 years: t_s * 1e9 stays far inside int64
  const bool time_ok = std::isfinite(t_s) && std::fabs(t_s) < kMaxTime_s;
  const hal::TimeNs t_ns = time_ok ? static_cast<hal::TimeNs>(std::llround(t_s * 1e9)) : last_t_ns_;
  last_t_ns_ = t_ns;
  const std::uint64_t wbc_before = controller_.stats().wbc_ticks;
  if (variant_.walk_speed_mps >= 0.0 && !walk_sent_ && controller_.mode() == controller::ControllerMode::kBalance) {
    walking::MotionCommand cmd;
    cmd.kind = walking::MotionKind::kWalkVelocity;
    cmd.velocity.vx_mps = variant_.walk_speed_mps;
    walking::CommandCheck check;
    walk_sent_ = controller_.SetMotionCommand(cmd, &check) != Status::kNotReady;
  }
  Status s = controller_.Step(sensors, t_ns, *out);
  if (!time_ok && s == Status::kOk) s = Status::kInvalidInput;
  if (open_ != probe::Component::kCount) Mark(probe::Component::kCount);  // a hook left open
  if (controller_.stats().wbc_ticks != wbc_before) {
    probe::Count(probe::Counter::kQpIterations, controller_.id_output().qp_iterations);
  }
  return s;
}

}  // namespace fw::app
