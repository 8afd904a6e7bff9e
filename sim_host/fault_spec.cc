// fault_spec.cc: parsing of `sim --fault` values.
#include "sim_host/fault_spec.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "firmware/core/number_parse.h"

namespace fw::sim {
namespace {

struct KindName {
  FaultKind kind;
  const char* name;
};
constexpr KindName kKinds[] = {
    {FaultKind::kBusOff, "bus_off"},         {FaultKind::kSilent, "silent"},
    {FaultKind::kDrop, "drop"},              {FaultKind::kCorrupt, "corrupt"},
    {FaultKind::kSensorNan, "sensor_nan"},   {FaultKind::kSensorStuck, "sensor_stuck"},
    {FaultKind::kSensorClamp, "sensor_clamp"},
};


}  // namespace

const char* FaultKindName(FaultKind kind) {
  for (const KindName& k : kKinds) {
    if (k.kind == kind) return k.name;
  }
  return "?";
}

bool ParseFaultSpec(const std::string& text, FaultSpec* fault, std::string* error) {
  FaultSpec f;
  bool have_t = false, have_kind = false, have_rate = false;
  std::stringstream fields(text);
  std::string field;
  while (std::getline(fields, field, ',')) {
    const std::size_t eq = field.find('=');
    if (eq == std::string::npos) {
      *error = "expected key=value, got '" + field + "'";
      return false;
    }
    const std::string key = field.substr(0, eq), value = field.substr(eq + 1);
    if (key == "kind") {
      have_kind = false;
      for (const KindName& k : kKinds) {
        if (value == k.name) {
          f.kind = k.kind;
          have_kind = true;
        }
      }
      if (!have_kind) {
        *error = "kind '" + value + "' is not one of bus_off, silent, drop, corrupt, sensor_nan, sensor_stuck, sensor_clamp";
        return false;
      }
      continue;
    }
    if (key == "target") {
      if (value.empty()) {
        *error = "target needs a bus or device name";
        return false;
      }
      f.target = value;
      continue;
    }
    double v = 0.0;
    if (!Ok(ParseFiniteReal(value, &v))) {
      *error = key + " needs a finite number, got '" + value + "'";
      return false;
    }
    if (key == "t") {
      if (v < 0.0 || v > 1e6) {
        *error = "t must be in [0, 1e6] s, got '" + value + "'";
        return false;
      }
      f.t_s = v;
      have_t = true;
    } else if (key == "dur") {
      if (v <= 0.0 || v > 1e6) {
        *error = "dur must be in (0, 1e6] s, got '" + value + "'";
        return false;
      }
      f.dur_s = v;
    } else if (key == "rate") {
      if (v < 0.0 || v > 1.0) {
        *error = "rate must be in [0, 1], got '" + value + "'";
        return false;
      }
      f.rate = v;
      have_rate = true;
    } else {
      *error = "unknown key '" + key + "' (t, kind, target, dur, rate)";
      return false;
    }
  }
  if (!have_t || !have_kind || f.target.empty()) {
    *error = "needs t=, kind= and target=, got '" + text + "'";
    return false;
  }
  if (have_rate && f.kind != FaultKind::kDrop && f.kind != FaultKind::kCorrupt) {
    *error = std::string("rate= is for kind=drop or corrupt, not ") + FaultKindName(f.kind);
    return false;
  }
  *fault = f;
  return true;
}

}  // namespace fw::sim
