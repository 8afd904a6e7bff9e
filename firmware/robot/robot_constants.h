// robot_constants.h: the physical constant and the robot's nominal figures that several parts
// take as their defaults, in one place (a configuration may still set each part's own value).
#pragma once

namespace fw::robot {

// Gravity, m/s^2: the magnitude the whole project uses (the ODE plant's default too); the
// estimator's and the fall detector's may be set per run (`gravity=` of the controller variant).
inline constexpr double kGravity_mps2 = 9.81;

// Atlas v5 walking: the nominal CoM height above the stance foot, m (thesis 5.2.2), and the LIPM
// natural frequency sqrt(g / z) of that height, rad/s (3.3389 = sqrt(9.81 / 0.88) to 5 digits).
inline constexpr double kNominalComHeight_m = 0.88;
inline constexpr double kNominalOmega_radps = 3.3389;

}  // namespace fw::robot
