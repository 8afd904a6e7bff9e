// quintic.h: the quintic polynomial between two states (position, velocity, acceleration) over a
// duration, the spline of thesis 4.3.1 for hand positions (per axis) and the orientation blend.
#pragma once

#include <array>

namespace fw::manipulation {

struct QuinticSample {
  double x = 0.0;    // position
  double xd = 0.0;   // velocity, per second
  double xdd = 0.0;  // acceleration, per second^2
};

// x(t) = sum c_k t^k on [0, T] with x(0), x'(0), x''(0) = (x0, v0, a0) and x(T), x'(T), x''(T)
// = (x1, v1, a1). Outside [0, T] the end states are held (constant velocity is not
// extrapolated: before 0 the start state, after T the end state).
class Quintic {
 public:
  Quintic() = default;
  // T must be > 0 (the caller checks); a T <= 0 makes the polynomial the end state.
  Quintic(double x0, double v0, double a0, double x1, double v1, double a1, double T);
  QuinticSample At(double t) const;
  double duration() const { return T_; }

 private:
  std::array<double, 6> c_{};
  double T_ = 0.0;
  QuinticSample start_, end_;
};

inline Quintic::Quintic(double x0, double v0, double a0, double x1, double v1, double a1, double T) : T_(T) {
  start_ = {x0, v0, a0};
  end_ = {x1, v1, a1};
  if (!(T > 0.0)) {
    T_ = 0.0;
    return;
  }
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const double dx = x1 - x0 - v0 * T - 0.5 * a0 * T2;  // what the cubic..quintic terms must add
  const double dv = v1 - v0 - a0 * T;
  const double da = a1 - a0;
  c_ = {x0, v0, 0.5 * a0,
        (10.0 * dx - 4.0 * dv * T + 0.5 * da * T2) / T3,
        (-15.0 * dx + 7.0 * dv * T - da * T2) / T4,
        (6.0 * dx - 3.0 * dv * T + 0.5 * da * T2) / T5};
}

inline QuinticSample Quintic::At(double t) const {
  if (!(T_ > 0.0) || t >= T_) return end_;
  if (t <= 0.0) return start_;
  const auto& c = c_;
  QuinticSample s;
  s.x = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
  s.xd = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
  s.xdd = 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
  return s;
}

}  // namespace fw::manipulation
