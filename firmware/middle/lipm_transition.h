// lipm_transition.h: closed-form LIPM state transition of thesis Eq. 5.1 (per axis and in x-y).
#pragma once

#include "firmware/core/types.h"

namespace fw::middle {

// One axis, state (x, xd) [m, m/s], constant CoP p over a duration t [s], w = sqrt(g / z):
//   X(t) = A(t) X0 + B(t) p,  A = [cosh, sinh/w; w sinh, cosh],  B = [1 - cosh; -w sinh].
struct AxisTransition {
  Mat2 a;
  Vec2 b;
};
AxisTransition LipmAxisTransition(double omega_radps, double t_s);

// Both axes with the planner's LIPM state order (x, y, xd, yd) and CoP (px, py):
//   X(t) = A(t) X0 + B(t) p  with A 4x4, B 4x2 (the axes do not couple).
struct PlanarTransition {
  Mat4 a;
  Mat<4, 2> b;
};
PlanarTransition LipmPlanarTransition(double omega_radps, double t_s);

// Propagates the planar state over t_s with a constant CoP (exact LIPM; used as the plant of the
// reduced-model experiments and by the step-timing search).
Vec4 LipmPropagate(double omega_radps, const Vec4& x, const Vec2& cop_xy_m, double t_s);

}  // namespace fw::middle
