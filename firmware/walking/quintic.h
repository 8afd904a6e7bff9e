// quintic.h: a fifth-order polynomial segment with position, velocity and acceleration given at
// both ends (thesis 4.1.2 / 4.2: swing foot quintic splines).
#pragma once

#include <array>
#include <cmath>

namespace fw::walking {

struct QuinticSample {
  double p = 0.0;  // position
  double v = 0.0;  // d p / d t
  double a = 0.0;  // d^2 p / d t^2
};

// p(t) = sum c_i t^i on [0, T]. Outside it the nearer end value is held with zero rates.
class Quintic {
 public:
  Quintic() = default;
  // Boundary values at t = 0 and t = duration_s. A non-positive or non-finite duration gives the
  // constant p1 (a jump; callers validate durations).
  Quintic(double p0, double v0, double a0, double p1, double v1, double a1, double duration_s) {
    if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
      c_ = {p1, 0.0, 0.0, 0.0, 0.0, 0.0};
      t_ = 0.0;
      return;
    }
    const double t = duration_s, t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
    const double h = p1 - p0;
    c_[0] = p0;
    c_[1] = v0;
    c_[2] = 0.5 * a0;
    c_[3] = (20.0 * h - (8.0 * v1 + 12.0 * v0) * t - (3.0 * a0 - a1) * t2) / (2.0 * t3);
    c_[4] = (-30.0 * h + (14.0 * v1 + 16.0 * v0) * t + (3.0 * a0 - 2.0 * a1) * t2) / (2.0 * t4);
    c_[5] = (12.0 * h - 6.0 * (v1 + v0) * t + (a1 - a0) * t2) / (2.0 * t5);
    t_ = t;
  }

  double duration_s() const { return t_; }

  QuinticSample At(double t_s) const {
    QuinticSample s;
    if (!(t_s > 0.0)) {
      s.p = c_[0];
      return s;
    }
    if (t_s >= t_) {
      const double t = t_;
      s.p = c_[0] + t * (c_[1] + t * (c_[2] + t * (c_[3] + t * (c_[4] + t * c_[5]))));
      return s;
    }
    const double t = t_s;
    s.p = c_[0] + t * (c_[1] + t * (c_[2] + t * (c_[3] + t * (c_[4] + t * c_[5]))));
    s.v = c_[1] + t * (2.0 * c_[2] + t * (3.0 * c_[3] + t * (4.0 * c_[4] + t * 5.0 * c_[5])));
    s.a = 2.0 * c_[2] + t * (6.0 * c_[3] + t * (12.0 * c_[4] + t * 20.0 * c_[5]));
    return s;
  }

 private:
  std::array<double, 6> c_{};
  double t_ = 0.0;
};

}  // namespace fw::walking
