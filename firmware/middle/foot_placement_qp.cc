// foot_placement_qp.cc: Eq. 5.1-5.3 assembled as a bounded 2-variable QP.
#include "firmware/middle/foot_placement_qp.h"

#include <cmath>

#include "firmware/middle/lipm_transition.h"

namespace fw::middle {

bool FootPlacementInputValid(const FootPlacementInput& in) {
  if (in.samples == nullptr) return false;
  if (!in.com.allFinite() || !in.stance_xy_m.allFinite() || !std::isfinite(in.stance_yaw_rad) ||
      !in.planned_xy_m.allFinite() || !std::isfinite(in.time_to_touchdown_s) ||
      !std::isfinite(in.double_support_s) || !std::isfinite(in.placement_weight) ||
      !std::isfinite(in.omega_radps)) {
    return false;
  }
  if (in.time_to_touchdown_s < 0.0 || in.double_support_s < 0.0 || in.placement_weight < 0.0 ||
      !(in.omega_radps > 0.0)) {
    return false;
  }
  const SteppingRegion& r = in.region;
  if (!(r.forward_min_m <= r.forward_max_m) || !(r.lateral_min_m <= r.lateral_max_m)) return false;
  for (int i = 0; i < kNumValueSamples; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!in.samples->x_nom[k].allFinite() || !in.samples->vxx[k].allFinite() ||
        !std::isfinite(in.samples->t_after_liftoff_s[k])) {
      return false;
    }
  }
  return true;
}

Status FootPlacementQp::Build(const FootPlacementInput& in, FootPlacementOutput& out) {
  if (!FootPlacementInputValid(in)) {
    Vec2 safe = in.stance_xy_m;
    if (in.planned_xy_m.allFinite() && in.stance_xy_m.allFinite() &&
        std::isfinite(in.stance_yaw_rad)) {
      safe = ProjectIntoRegion(in.region, in.stance_xy_m, in.stance_yaw_rad, in.stance_side,
                               in.planned_xy_m);
    }
    out = FootPlacementOutput{};
    out.foot_xy_m = safe.allFinite() ? safe : Vec2::Zero();
    return Status::kInvalidInput;
  }
  // Touchdown and liftoff states (Eq. 5.1 with the stance CoP; zero acceleration in DS).
  const PlanarTransition td = LipmPlanarTransition(in.omega_radps, in.time_to_touchdown_s);
  out.com_touchdown = td.a * in.com + td.b * in.stance_xy_m;
  out.com_liftoff = out.com_touchdown;
  out.com_liftoff.head<2>() += in.double_support_s * out.com_touchdown.tail<2>();
  rot_ = YawRotation(in.stance_yaw_rad);
  for (int i = 0; i < kNumValueSamples; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const PlanarTransition tr =
        LipmPlanarTransition(in.omega_radps, in.samples->t_after_liftoff_s[k]);
    r0_[k] = tr.a * out.com_liftoff + tr.b * in.stance_xy_m - in.samples->x_nom[k];
    m_[k] = tr.b * rot_;
  }
  return Status::kOk;
}

double FootPlacementQp::CostAt(const FootPlacementInput& in, const Vec2& q) const {
  double c = 0.0;
  for (int i = 0; i < kNumValueSamples; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vec4 r = r0_[k] + m_[k] * q;
    c += r.dot(in.samples->vxx[k] * r);
  }
  const Vec2 dp = in.stance_xy_m + rot_ * q - in.planned_xy_m;
  return c + in.placement_weight * dp.squaredNorm();
}

Status FootPlacementQp::Evaluate(const FootPlacementInput& in, const Vec2& foot_xy_m,
                                 FootPlacementOutput& out) {
  const Status st = Build(in, out);
  if (st != Status::kOk) return st;
  if (!foot_xy_m.allFinite()) return Status::kInvalidInput;
  const Vec2 q = rot_.transpose() * (foot_xy_m - in.stance_xy_m);
  out.foot_xy_m = foot_xy_m;
  out.offset_stance_m = q;
  out.cost = CostAt(in, q);
  out.qp_iterations = 0;
  Vec2 lo, hi;
  RegionBounds(in.region, in.stance_side, lo, hi);
  out.on_region_boundary = (q.array() <= lo.array()).any() || (q.array() >= hi.array()).any();
  return Status::kOk;
}

Status FootPlacementQp::Solve(const FootPlacementInput& in, FootPlacementOutput& out) {
  const Status st = Build(in, out);
  if (st != Status::kOk) return st;
  // cost(q) = sum (r0 + M q)' V (r0 + M q) + w |s + R q - p*|^2 = 0.5 q'G q + g'q + c.
  Mat2 h = 2.0 * in.placement_weight * Mat2::Identity();
  Vec2 g = 2.0 * in.placement_weight * (rot_.transpose() * (in.stance_xy_m - in.planned_xy_m));
  for (int i = 0; i < kNumValueSamples; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Mat<2, 4> mt_v = m_[k].transpose() * in.samples->vxx[k];
    h += 2.0 * mt_v * m_[k];
    g += 2.0 * mt_v * r0_[k];
  }
  problem_.n = 2;
  problem_.me = 0;
  problem_.mi = 0;
  problem_.G = 0.5 * (h + h.transpose());
  problem_.g = g;
  Vec2 lo, hi;
  RegionBounds(in.region, in.stance_side, lo, hi);
  problem_.lower = lo;
  problem_.upper = hi;
  qp::Options options;
  options.max_iterations = 8;  // 2 variables, 4 bounds: at most 2 active, few changes
  const Status qs = solver_.Solve(problem_, options, &result_);
  out.qp_iterations = result_.iterations;
  if (qs != Status::kOk) {
    out.foot_xy_m = ProjectIntoRegion(in.region, in.stance_xy_m, in.stance_yaw_rad, in.stance_side,
                                      in.planned_xy_m);
    out.offset_stance_m = rot_.transpose() * (out.foot_xy_m - in.stance_xy_m);
    out.cost = CostAt(in, out.offset_stance_m);
    return qs;
  }
  const Vec2 q = result_.x;
  out.offset_stance_m = q;
  out.foot_xy_m = in.stance_xy_m + rot_ * q;
  out.cost = CostAt(in, q);
  out.on_region_boundary = !result_.active.empty();
  return Status::kOk;
}

}  // namespace fw::middle
