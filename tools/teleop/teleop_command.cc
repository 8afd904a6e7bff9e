// teleop_command.cc: the fw-teleop command parser (fields by name, the project's strict numbers).
#include "tools/teleop/teleop_command.h"

#include <cmath>
#include <map>
#include <sstream>

#include "firmware/core/number_parse.h"

namespace fw::teleop {
namespace {

using op::MessageType;

bool Number(const std::string& cmd, const std::string& field, const std::string& text, double* out,
            std::string* error) {
  if (ParseFiniteReal(text, out) != Status::kOk) {
    *error = cmd + ": " + field + ": '" + text + "' is not a finite number";
    return false;
  }
  return true;
}

// key=value fields; every key must be in `allowed`; `required` must all be present.
bool Fields(const std::vector<std::string>& t, const std::vector<std::string>& allowed,
            const std::vector<std::string>& required, std::map<std::string, std::string>* out, std::string* error) {
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const std::size_t eq = t[i].find('=');
    if (eq == std::string::npos || eq == 0) {
      *error = t[0] + ": expected field=value, got '" + t[i] + "' (fields: " + list + ")";
      return false;
    }
    const std::string k = t[i].substr(0, eq);
    bool known = false;
    for (const std::string& a : allowed) known = known || a == k;
    if (!known) {
      *error = t[0] + ": unknown field '" + k + "' (" + list + ")";
      return false;
    }
    if (out->count(k) != 0) {
      *error = t[0] + ": field '" + k + "' given twice";
      return false;
    }
    (*out)[k] = t[i].substr(eq + 1);
  }
  for (const std::string& r : required) {
    if (out->count(r) == 0) {
      *error = t[0] + ": missing field " + r + "=";
      return false;
    }
  }
  return true;
}

bool Get(const std::map<std::string, std::string>& f, const std::string& cmd, const std::string& k, double* v,
         std::string* error) {
  const auto it = f.find(k);
  return it == f.end() || Number(cmd, k, it->second, v, error);
}

bool ParseFootstep(const std::string& tok, std::size_t index, op::WireFootstep* s, std::string* error) {
  std::vector<std::string> parts;
  std::stringstream ss(tok);
  std::string p;
  while (std::getline(ss, p, ':')) parts.push_back(p);
  const std::string where = "footsteps: step " + std::to_string(index + 1);
  if (parts.size() < 3 || parts.size() > 6) {
    *error = where + ": expected SIDE:X:Y[:YAW[:DURATION[:Z]]], got '" + tok + "'";
    return false;
  }
  if (parts[0] == "left" || parts[0] == "l") {
    s->side = 0;
  } else if (parts[0] == "right" || parts[0] == "r") {
    s->side = 1;
  } else {
    *error = where + ": side: '" + parts[0] + "' is neither left nor right";
    return false;
  }
  const char* names[] = {"", "x", "y", "yaw", "duration", "z"};
  double* dst[] = {nullptr, &s->x_m, &s->y_m, &s->yaw_rad, &s->duration_s, &s->z_m};
  for (std::size_t i = 1; i < parts.size(); ++i) {
    if (!Number(where, names[i], parts[i], dst[i], error)) return false;
  }
  if (s->duration_s < 0.0) {
    *error = where + ": duration: must be >= 0";
    return false;
  }
  return true;
}

}  // namespace

bool ParseTeleopCommand(const std::vector<std::string>& t, TeleopStep* step, std::string* error) {
  *step = TeleopStep{};
  if (t.empty()) {
    *error = "no command";
    return false;
  }
  const std::string& name = t[0];
  op::Command& c = step->command;
  std::map<std::string, std::string> f;
  const struct {
    const char* name;
    MessageType type;
  } plain[] = {{"heartbeat", MessageType::kHeartbeat}, {"stand", MessageType::kStand}, {"stop", MessageType::kStop},
               {"estop", MessageType::kEstop},         {"reset", MessageType::kReset}};
  for (const auto& p : plain) {
    if (name == p.name) {
      if (t.size() > 1) {
        *error = name + ": takes no fields, got '" + t[1] + "'";
        return false;
      }
      c.type = p.type;
      return true;
    }
  }
  if (name == "wait") {
    if (t.size() != 2) {
      *error = "wait: expected one duration in seconds";
      return false;
    }
    step->is_wait = true;
    if (!Number("wait", "seconds", t[1], &step->wait_s, error)) return false;
    if (step->wait_s < 0.0 || step->wait_s > 3600.0) {
      *error = "wait: seconds: '" + t[1] + "' outside [0, 3600]";
      return false;
    }
    return true;
  }
  if (name == "until") {
    if (t.size() != 2 && t.size() != 3) {
      *error = "until: expected FIELD=VALUE [TIMEOUT_S]";
      return false;
    }
    const std::size_t eq = t[1].find('=');
    const std::string field = eq == std::string::npos ? t[1] : t[1].substr(0, eq);
    bool known = false;
    for (const char* known_field : {"mode", "behaviour", "walk", "startup", "channel", "stop", "trip", "estimate"}) known = known || field == known_field;
    if (!known || eq == std::string::npos || eq + 1 == t[1].size()) {
      *error = "until: '" + t[1] + "' is not FIELD=VALUE with FIELD one of mode, behaviour, walk, startup, channel, stop, trip, estimate";
      return false;
    }
    step->is_until = true;
    step->until_field = field;
    step->until_value = t[1].substr(eq + 1);
    step->wait_s = 30.0;
    if (t.size() == 3) {
      if (!Number("until", "timeout", t[2], &step->wait_s, error)) return false;
      if (step->wait_s <= 0.0 || step->wait_s > 3600.0) {
        *error = "until: timeout: '" + t[2] + "' outside (0, 3600]";
        return false;
      }
    }
    return true;
  }
  if (name == "walk") {
    c.type = MessageType::kWalkVelocity;
    if (!Fields(t, {"vx", "vy", "wz", "step_time", "distance"}, {}, &f, error)) return false;
    if (!Get(f, name, "vx", &c.vx_mps, error) || !Get(f, name, "vy", &c.vy_mps, error) ||
        !Get(f, name, "wz", &c.wz_radps, error) || !Get(f, name, "step_time", &c.step_time_s, error) ||
        !Get(f, name, "distance", &c.distance_m, error)) {
      return false;
    }
    if (c.step_time_s < 0.0) return *error = "walk: step_time: must be >= 0 (0: the default)", false;
    if (c.distance_m < 0.0) return *error = "walk: distance: must be >= 0 (0: no limit)", false;
    return true;
  }
  if (name == "footsteps") {
    c.type = MessageType::kFootsteps;
    if (t.size() < 2 || t.size() - 1 > op::kMaxWireFootsteps) {
      *error = "footsteps: expected 1 to " + std::to_string(op::kMaxWireFootsteps) + " steps, got " +
               std::to_string(t.size() - 1);
      return false;
    }
    for (std::size_t i = 1; i < t.size(); ++i) {
      if (!ParseFootstep(t[i], i - 1, &c.steps[i - 1], error)) return false;
    }
    c.num_steps = static_cast<std::uint8_t>(t.size() - 1);
    return true;
  }
  if (name == "reach") {
    c.type = MessageType::kReach;
    if (!Fields(t, {"hand", "x", "y", "z", "qw", "qx", "qy", "qz", "orient", "duration"}, {"hand", "x", "y", "z"}, &f,
                error)) {
      return false;
    }
    op::ReachTarget& r = c.reach;
    if (f["hand"] == "left") {
      r.hand = 0;
    } else if (f["hand"] == "right") {
      r.hand = 1;
    } else {
      *error = "reach: hand: '" + f["hand"] + "' is neither left nor right";
      return false;
    }
    if (f.count("orient") != 0) {
      const std::string& o = f["orient"];
      if (o != "yes" && o != "no") return *error = "reach: orient: '" + o + "' is neither yes nor no", false;
      r.track_orientation = o == "yes";
    }
    f.erase("hand");
    f.erase("orient");
    if (!Get(f, name, "x", &r.pos_m[0], error) || !Get(f, name, "y", &r.pos_m[1], error) ||
        !Get(f, name, "z", &r.pos_m[2], error) || !Get(f, name, "qw", &r.quat_wxyz[0], error) ||
        !Get(f, name, "qx", &r.quat_wxyz[1], error) || !Get(f, name, "qy", &r.quat_wxyz[2], error) ||
        !Get(f, name, "qz", &r.quat_wxyz[3], error) || !Get(f, name, "duration", &r.duration_s, error)) {
      return false;
    }
    const double n = std::sqrt(r.quat_wxyz[0] * r.quat_wxyz[0] + r.quat_wxyz[1] * r.quat_wxyz[1] +
                               r.quat_wxyz[2] * r.quat_wxyz[2] + r.quat_wxyz[3] * r.quat_wxyz[3]);
    if (std::fabs(n - 1.0) > 1e-6) {
      *error = "reach: qw,qx,qy,qz: the quaternion's norm is " + std::to_string(n) + ", not 1";
      return false;
    }
    return true;
  }
  *error = "unknown command '" + name + "' (heartbeat, stand, stop, estop, reset, walk, footsteps, reach, wait, until)";
  return false;
}

bool ParseTeleopScript(const std::string& text, const std::string& name, std::vector<TeleopStep>* steps,
                       std::string* error) {
  std::stringstream lines(text);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    ++n;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::stringstream ws(line);
    std::vector<std::string> tokens;
    std::string tok;
    while (ws >> tok) tokens.push_back(tok);
    if (tokens.empty()) continue;
    TeleopStep step;
    std::string why;
    if (!ParseTeleopCommand(tokens, &step, &why)) {
      *error = name + ":" + std::to_string(n) + ": " + why;
      return false;
    }
    step.line = n;
    steps->push_back(step);
  }
  return true;
}

}  // namespace fw::teleop
