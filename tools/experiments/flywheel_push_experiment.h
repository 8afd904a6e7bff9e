// flywheel_push_experiment.h: balancing on one foot with the LIPFM and a horizontal push
// (thesis 5.3.2, Fig. 5.9): DDP's clamped linear policy versus the flywheel QP.
#pragma once

#include <vector>

#include "firmware/middle/flywheel_qp.h"

namespace experiments {

enum class FlywheelController { kDdpPolicy, kFlywheelQp };

struct FlywheelPushOptions {
  int axis = 1;                  // 0: sagittal (x, I_s = 11), 1: coronal (y, I_c = 23)
  double force_N = 200.0;        // constant push on the CoM (5.3.2: -350 N in x, +200 N in y)
  double push_start_s = 1.0;
  double push_duration_s = 0.1;  // 5.3.2
  double end_s = 6.0;
  double sim_dt_s = 0.002;       // the combined controller runs at 500 Hz (5.3.2)
  FlywheelController controller = FlywheelController::kFlywheelQp;
  fw::middle::FlywheelLimits limits{};  // CoP half size set from the axis by MakeFlywheelPush
};

struct FlywheelTick {
  double t_s;
  fw::Vec4 x;   // (x, theta, xd, thetad) relative to the foot centre
  fw::Vec2 u;   // applied (p relative to the foot centre, tau)
};

struct FlywheelPushResult {
  bool recovered = false;          // back at rest over the foot, flywheel within its limit
  bool fell = false;               // CoM left the +-0.5 m neighbourhood of the foot
  bool angle_limit_exceeded = false;
  double max_abs_angle_rad = 0.0;
  double max_com_offset_m = 0.0;
  double final_com_offset_m = 0.0;
  double final_angle_rad = 0.0;
  int qp_failures = 0;
  std::vector<FlywheelTick> ticks;
};

// The experiment's options for a plane: thesis 5.3.2 masses and inertias, CoP bounded by the
// foot (+-0.12 m sagittal, +-0.04 m coronal), the given torque and angle limits.
FlywheelPushOptions MakeFlywheelPush(int axis, double force_N, FlywheelController controller,
                                     double torque_max_Nm, double angle_max_rad);
FlywheelPushResult RunFlywheelPush(const FlywheelPushOptions& options);

}  // namespace experiments
