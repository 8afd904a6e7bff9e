// model_error_options.h: the simulation options that create and compensate modelling errors
// (thesis 6.2.3, Fig. 6.3): joint torque offsets on the command and on the measurement, mass
// added to plant links, and the firmware's generalised modelling-error force (Eq. 6.4) on/off.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace fw::sim {

// JOINT=NM: a constant torque on one joint, N m (joint axis, URDF sign).
struct JointTorqueOffset {
  std::string joint;
  double tau_Nm = 0.0;
};

// LINK=KG: mass added to (or, negative, removed from) one plant link at its CoM, kg; its
// inertia scales with its mass. The firmware keeps the nominal model.
struct LinkMassAdd {
  std::string link;
  double mass_kg = 0.0;
};

struct ModelErrorOptions {
  // --torque-offset JOINT=NM (repeatable): the actuator adds NM to every command's
  // feed-forward torque (the thesis's "offset to the torque command given to the simulator").
  std::vector<JointTorqueOffset> command_offsets;
  // --torque-sensor-offset JOINT=NM (repeatable): the actuator's reported torque is the torque
  // it applied plus NM.
  std::vector<JointTorqueOffset> sensor_offsets;
  // --mass-add LINK=KG (repeatable).
  std::vector<LinkMassAdd> mass_adds;
  // --imu-gyro-bias X,Y,Z: rad/s added to the IMU's drawn gyro bias (IMU axes).
  std::array<double, 3> imu_gyro_bias_radps{};
  // --model-error-comp on|off: the firmware's Eq. 6.4 estimate added to h in the ID QP (off:
  // not estimated). Default off.
  bool compensation = false;
  // --model-error-comp-start S: the estimate runs from the hand-over, its compensation ramps in
  // from S s of simulated time (the thesis's Fig. 6.3 enables it at 7.2 s).
  double compensation_start_s = 0.0;
};

// Raw strings as CLI11 collects them.
struct ModelErrorArgs {
  std::vector<std::string> command_offsets, sensor_offsets, mass_adds;
  std::string compensation = "off";
  std::string compensation_start;
  std::string imu_gyro_bias;
};

// Adds the options above to `app` (group "disturbances and model mismatch").
void AddModelErrorOptions(CLI::App* app, ModelErrorArgs* args);
// After the parse: the values into *o. false with *error naming the option and the value.
bool ApplyModelErrorOptions(const ModelErrorArgs& args, ModelErrorOptions* o, std::string* error);
// One NAME=VALUE with a finite VALUE within +-limit; false with *error naming the text.
bool ParseNamedReal(const std::string& text, double limit, std::string* name, double* value, std::string* error);

}  // namespace fw::sim
