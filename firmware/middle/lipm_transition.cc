// lipm_transition.cc: Eq. 5.1 matrices from cosh/sinh.
#include "firmware/middle/lipm_transition.h"

#include <cmath>

namespace fw::middle {

AxisTransition LipmAxisTransition(double omega_radps, double t_s) {
  const double c = std::cosh(omega_radps * t_s);
  const double s = std::sinh(omega_radps * t_s);
  AxisTransition tr;
  tr.a << c, s / omega_radps, omega_radps * s, c;
  tr.b << 1.0 - c, -omega_radps * s;
  return tr;
}

PlanarTransition LipmPlanarTransition(double omega_radps, double t_s) {
  const AxisTransition ax = LipmAxisTransition(omega_radps, t_s);
  PlanarTransition tr;
  tr.a.setZero();
  tr.b.setZero();
  for (int axis = 0; axis < 2; ++axis) {
    tr.a(axis, axis) = ax.a(0, 0);
    tr.a(axis, axis + 2) = ax.a(0, 1);
    tr.a(axis + 2, axis) = ax.a(1, 0);
    tr.a(axis + 2, axis + 2) = ax.a(1, 1);
    tr.b(axis, axis) = ax.b(0);
    tr.b(axis + 2, axis) = ax.b(1);
  }
  return tr;
}

Vec4 LipmPropagate(double omega_radps, const Vec4& x, const Vec2& cop_xy_m, double t_s) {
  const PlanarTransition tr = LipmPlanarTransition(omega_radps, t_s);
  return tr.a * x + tr.b * cop_xy_m;
}

}  // namespace fw::middle
