// spatial.h: 6D spatial algebra, [linear; angular] order, for the fixed-size rigid-body dynamics.
//
// Motion vectors V = [v; w] (v: velocity of the body point at the reference point, w: angular
// velocity) and force vectors F = [f; n] (n: moment about the reference point). The dynamics use
// one reference frame for every body: world axes with the origin at the base origin (see
// firmware/model/dynamics.h), so no transforms are needed between bodies.
#pragma once

#include "firmware/core/types.h"

namespace fw::model {

// Motion cross product V x M = [w x m_v + v x m_w; w x m_w] (Featherstone's crm, reordered).
inline Vec6 CrossMotion(const Vec6& vel, const Vec6& m) {
  const Vec3 v = vel.head<3>(), w = vel.tail<3>();
  const Vec3 mv = m.head<3>(), mw = m.tail<3>();
  Vec6 out;
  out.head<3>() = w.cross(mv) + v.cross(mw);
  out.tail<3>() = w.cross(mw);
  return out;
}

// Force cross product V x* F = [w x f; w x n + v x f] (Featherstone's crf, reordered).
inline Vec6 CrossForce(const Vec6& vel, const Vec6& f) {
  const Vec3 v = vel.head<3>(), w = vel.tail<3>();
  const Vec3 ff = f.head<3>(), fn = f.tail<3>();
  Vec6 out;
  out.head<3>() = w.cross(ff);
  out.tail<3>() = w.cross(fn) + v.cross(ff);
  return out;
}

// Moves a force's reference point by r (new point = old point + r): n' = n - r x f.
inline Vec6 ShiftForce(const Vec6& f, const Vec3& r) {
  Vec6 out;
  out.head<3>() = f.head<3>();
  out.tail<3>() = f.tail<3>() - r.cross(f.head<3>());
  return out;
}

// Spatial inertia about the reference point in reference axes: mass m (kg), first moment
// h = m c (kg*m, c = CoM relative to the reference point) and rotational inertia about the
// reference point rot (kg*m^2). As a 6x6 matrix: [[m 1, -[h]x], [[h]x, rot]].
struct SpatialInertia {
  double mass = 0.0;
  Vec3 h = Vec3::Zero();
  Mat3 rot = Mat3::Zero();

  // Momentum of a body moving with V: [m v - h x w; rot w + h x v].
  Vec6 Apply(const Vec6& vel) const {
    const Vec3 v = vel.head<3>(), w = vel.tail<3>();
    Vec6 out;
    out.head<3>() = mass * v - h.cross(w);
    out.tail<3>() = rot * w + h.cross(v);
    return out;
  }

  void Add(const SpatialInertia& o) {
    mass += o.mass;
    h += o.h;
    rot += o.rot;
  }
};

// Spatial inertia of a body of mass m_kg whose CoM is at com (relative to the reference point)
// and whose rotational inertia about the CoM is i_com, all in reference axes.
inline SpatialInertia MakeSpatialInertia(double m_kg, const Vec3& com, const Mat3& i_com) {
  SpatialInertia out;
  out.mass = m_kg;
  out.h = m_kg * com;
  // Parallel-axis theorem: rot = i_com + m ((c.c) 1 - c c^T).
  out.rot = i_com;
  const double cc = com.squaredNorm();
  out.rot.diagonal().array() += m_kg * cc;
  out.rot.noalias() -= (m_kg * com) * com.transpose();
  return out;
}

}  // namespace fw::model
