// model_error_options.cc: the modelling-error options of `sim` (torque offsets, mass added to
// plant links, the Eq. 6.4 compensation switch) and their checks.
#include "sim_host/model_error_options.h"

#include <CLI/CLI.hpp>
#include <cmath>

#include "firmware/core/number_parse.h"

namespace fw::sim {
namespace {

// Bounds the plant takes without trouble: 1000 N m is above every joint's effort limit, 1000 kg
// is six robots.
constexpr double kMaxTorqueOffset_Nm = 1000.0;
constexpr double kMaxMassAdd_kg = 1000.0;

}  // namespace

bool ParseNamedReal(const std::string& text, double limit, std::string* name, double* value, std::string* error) {
  const auto eq = text.find('=');
  double v = 0.0;
  if (eq == std::string::npos || eq == 0 || !Ok(ParseFiniteReal(text.substr(eq + 1), &v)) || std::fabs(v) > limit) {
    *error = "expected NAME=VALUE with a finite VALUE within +-" + std::to_string(static_cast<int>(limit)) +
             ", got '" + text + "'";
    return false;
  }
  *name = text.substr(0, eq);
  *value = v;
  return true;
}

void AddModelErrorOptions(CLI::App* app, ModelErrorArgs* a) {
  const char* group = "disturbances and model mismatch";
  app->add_option("--torque-offset", a->command_offsets,
                  "JOINT=NM: the actuator adds NM to every command's feed-forward torque (repeatable; thesis 6.2.3)")
      ->group(group);
  app->add_option("--torque-sensor-offset", a->sensor_offsets,
                  "JOINT=NM: the actuator reports its applied torque plus NM (repeatable)")
      ->group(group);
  app->add_option("--mass-add", a->mass_adds,
                  "LINK=KG: add KG (negative: remove) to LINK's mass in the plant, inertia scaled alike; the firmware "
                  "keeps the nominal model (repeatable)")
      ->group(group);
  app->add_option("--imu-gyro-bias", a->imu_gyro_bias,
                  "X,Y,Z: rad/s added to the IMU's gyro bias (IMU axes; the drawn one has sigma 1e-3 x --sensor-noise)")
      ->group(group);
  app->add_option("--model-error-comp", a->compensation,
                  "on|off: the generalised modelling-error force (thesis Eq. 6.4) added to h in the ID QP (default off)")
      ->check(CLI::Validator(
          [](std::string& v) { return v == "on" || v == "off" ? std::string() : "needs on or off, got '" + v + "'"; }, "",
          ""))
      ->group(group);
  app->add_option("--model-error-comp-start", a->compensation_start,
                  "S: with --model-error-comp on, estimate from the hand-over and ramp the compensation in from S s "
                  "(default 0)")
      ->group(group);
}

bool ApplyModelErrorOptions(const ModelErrorArgs& a, ModelErrorOptions* o, std::string* error) {
  ModelErrorOptions r;
  struct List {
    const char* option;
    const std::vector<std::string>* raw;
    std::vector<JointTorqueOffset>* out;
  };
  for (const List& l : {List{"--torque-offset", &a.command_offsets, &r.command_offsets},
                        List{"--torque-sensor-offset", &a.sensor_offsets, &r.sensor_offsets}}) {
    for (const std::string& v : *l.raw) {
      JointTorqueOffset t;
      if (!ParseNamedReal(v, kMaxTorqueOffset_Nm, &t.joint, &t.tau_Nm, error)) {
        *error = std::string(l.option) + ": " + *error + " (JOINT=N m)";
        return false;
      }
      l.out->push_back(t);
    }
  }
  for (const std::string& v : a.mass_adds) {
    LinkMassAdd m;
    if (!ParseNamedReal(v, kMaxMassAdd_kg, &m.link, &m.mass_kg, error)) {
      *error = "--mass-add: " + *error + " (LINK=kg)";
      return false;
    }
    r.mass_adds.push_back(m);
  }
  if (!a.imu_gyro_bias.empty()) {
    std::size_t start = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      const std::size_t comma = a.imu_gyro_bias.find(',', start);
      const bool last = i == 2;
      const std::string part = a.imu_gyro_bias.substr(start, last ? std::string::npos : comma - start);
      double v = 0.0;
      // 1 rad/s is far beyond any gyro's bias (and the estimator's stillness limit).
      if ((!last && comma == std::string::npos) || !Ok(ParseFiniteReal(part, &v)) || std::fabs(v) > 1.0) {
        *error = "--imu-gyro-bias: expected X,Y,Z in rad/s, each finite within +-1, got '" + a.imu_gyro_bias + "'";
        return false;
      }
      r.imu_gyro_bias_radps[i] = v;
      start = comma + 1;
    }
  }
  r.compensation = a.compensation == "on";
  if (!a.compensation_start.empty()) {
    double s = 0.0;
    if (!Ok(ParseFiniteReal(a.compensation_start, &s)) || s < 0.0 || s > 1e6) {
      *error = "--model-error-comp-start: needs seconds in [0, 1e6], got '" + a.compensation_start + "'";
      return false;
    }
    if (!r.compensation) {
      *error = "--model-error-comp-start " + a.compensation_start + " needs --model-error-comp on";
      return false;
    }
    r.compensation_start_s = s;
  }
  *o = r;
  return true;
}

}  // namespace fw::sim
