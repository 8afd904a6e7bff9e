// quintic.h: the quintic polynomial between two states (position, velocity, acceleration) over a
// duration: the swing-foot splines (thesis 4.1.2, 4.2) and the hand splines (4.3.1).
#pragma once

#include <array>

namespace fw {

struct QuinticSample {
  double p = 0.0;  // position (any unit u)
  double v = 0.0;  // velocity, u/s
  double a = 0.0;  // acceleration, u/s^2
};

// p(t) = sum c_k t^k on [0, T] with p(0), p'(0), p''(0) = (p0, v0, a0) and p(T), p'(T), p''(T)
// = (p1, v1, a1). Outside [0, T] the end states are held exactly (no extrapolation: before 0
// the start state, from T on the end state).
class Quintic {
 public:
  Quintic() = default;
  // A T that is not > 0 (zero, negative, NaN) makes the polynomial its end state: callers
  // validate durations.
  Quintic(double p0, double v0, double a0, double p1, double v1, double a1, double T);
  QuinticSample At(double t) const;
  double duration_s() const { return T_; }

 private:
  std::array<double, 6> c_{};
  double T_ = 0.0;
  QuinticSample start_, end_;
};

inline Quintic::Quintic(double p0, double v0, double a0, double p1, double v1, double a1, double T)
    : T_(T) {
  start_ = {p0, v0, a0};
  end_ = {p1, v1, a1};
  if (!(T > 0.0)) {
    T_ = 0.0;
    return;
  }
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const double dp = p1 - p0 - v0 * T - 0.5 * a0 * T2;  // what the cubic..quintic terms must add
  const double dv = v1 - v0 - a0 * T;
  const double da = a1 - a0;
  c_ = {p0,
        v0,
        0.5 * a0,
        (10.0 * dp - 4.0 * dv * T + 0.5 * da * T2) / T3,
        (-15.0 * dp + 7.0 * dv * T - da * T2) / T4,
        (6.0 * dp - 3.0 * dv * T + 0.5 * da * T2) / T5};
}

inline QuinticSample Quintic::At(double t) const {
  if (!(T_ > 0.0) || t >= T_) return end_;
  if (!(t > 0.0)) return start_;  // also a NaN t
  const auto& c = c_;
  QuinticSample s;
  s.p = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
  s.v = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
  s.a = 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
  return s;
}

}  // namespace fw
