// min_jerk.h: the minimum-jerk blend s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 and its derivatives,
// the interpolation the balance scripts move their targets with (zero velocity and acceleration
// at both ends).
#pragma once

namespace fw::behaviour {

struct MinJerk {
  double s = 0.0;    // position fraction in [0, 1]
  double ds = 0.0;   // d s / d t, 1/s
  double dds = 0.0;  // d^2 s / d t^2, 1/s^2
};

// At time t_s into a blend of duration_s (> 0); clamped to [0, 1] outside.
inline MinJerk MinJerkAt(double t_s, double duration_s) {
  MinJerk m;
  if (!(duration_s > 0.0) || t_s >= duration_s) {
    m.s = 1.0;
    return m;
  }
  if (t_s <= 0.0) return m;
  const double u = t_s / duration_s, u2 = u * u, u3 = u2 * u;
  m.s = u3 * (10.0 - 15.0 * u + 6.0 * u2);
  m.ds = 30.0 * u2 * (1.0 - u) * (1.0 - u) / duration_s;
  m.dds = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (duration_s * duration_s);
  return m;
}

}  // namespace fw::behaviour
