// walk_planner.cc: the two CoM planners behind one hand-off face, and plan sampling.
#include "firmware/walking/walk_planner.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "firmware/planner/reference_trajectory.h"
#include "firmware/probe/tick_probe.h"

namespace fw::walking {

bool ValueFunctionTerm(const ComPlanPoint& p, bool planar, Mat6* value_sqrt, Vec6* setpoint) {
  static constexpr int kAll[6] = {0, 1, 2, 3, 4, 5};
  static constexpr int kPlanar[4] = {0, 1, 3, 4};
  const int n = planar ? 4 : 6;
  const int* rows = planar ? kPlanar : kAll;
  Mat6 vxx = Mat6::Identity();  // identity on the unused rows keeps the factorisation defined
  Vec6 vx = Vec6::Zero();
  for (int i = 0; i < n; ++i) {
    vx(i) = p.vx(rows[i]);
    for (int j = 0; j < n; ++j) vxx(i, j) = p.vxx(rows[i], rows[j]);
  }
  if (!vxx.allFinite() || !vx.allFinite()) return false;
  const Eigen::LLT<Mat6> llt(vxx);
  if (llt.info() != Eigen::Success) return false;
  const Mat6 u = llt.matrixU();
  const Vec6 step = llt.solve(vx);
  value_sqrt->setZero();
  *setpoint = p.x_nom;
  for (int i = 0; i < n; ++i) {
    (*setpoint)(rows[i]) -= step(i);
    for (int j = 0; j < n; ++j) (*value_sqrt)(rows[i], rows[j]) = u(i, j);
  }
  return true;
}

Status WalkPlanner::Configure(PlannerModel model, const HandoffConfig& handoff, const planner::DdpConfig& ddp,
                              double mass_kg, double gravity_mps2, double lipm_height_m) {
  if (!(mass_kg > 0.0) || !(gravity_mps2 > 0.0) || !(lipm_height_m > 0.0) || !std::isfinite(mass_kg) ||
      !std::isfinite(gravity_mps2) || !std::isfinite(lipm_height_m) ||
      (model != PlannerModel::kPointMass && model != PlannerModel::kLipm)) {
    return Status::kInvalidInput;
  }
  HandoffConfig deferred = handoff;
  deferred.synchronous = false;  // a synchronous request is solved by Request below, marked
  Status s = point_mass_.Configure(deferred);
  if (Ok(s)) s = lipm_.Configure(deferred);
  if (!Ok(s)) return s;
  synchronous_ = handoff.synchronous;
  model_ = model;
  WalkPointMassPlanner& pm = point_mass_.planner();
  pm.model.mass_kg = mass_kg;
  pm.model.gravity_mps2 = gravity_mps2;
  pm.model.dt_s = kKnot_s;
  pm.config = ddp;
  WalkLipmPlanner& lp = lipm_.planner();
  lp.model.com_height_m = lipm_height_m;
  lp.model.gravity_mps2 = gravity_mps2;
  lp.model.dt_s = kKnot_s;
  lp.config = ddp;
  published_ = 0;
  return Status::kOk;
}

void WalkPlanner::Reset() {
  point_mass_.Reset();
  lipm_.Reset();
  published_ = 0;
}

Status WalkPlanner::Request(const probe::Probe& probe, std::uint64_t tick, const planner::PlanRequest& request, const Vec6& x0,
                            double ground_z_m) {
  if (!std::isfinite(ground_z_m)) return Status::kInvalidInput;
  if (in_flight()) return model_ == PlannerModel::kPointMass ? point_mass_.Request(tick, request, x0)
                                                             : lipm_.Request(tick, request, Vec4::Zero());
  shifted_ = request;
  for (planner::Footstep& f : shifted_.footsteps) f.pos_m.z() -= ground_z_m;
  Vec6 x = x0;
  x(2) -= ground_z_m;
  Status s;
  if (model_ == PlannerModel::kPointMass) {
    s = point_mass_.Request(tick, shifted_, x);
  } else {
    Vec4 xl;
    xl << x(0), x(1), x(3), x(4);
    s = lipm_.Request(tick, shifted_, xl);
  }
  if (Ok(s)) {
    pending_ground_z_ = ground_z_m;
    if (synchronous_) RunPending(probe);
  }
  return s;
}

bool WalkPlanner::WorkPending() const {
  return model_ == PlannerModel::kPointMass ? point_mass_.WorkPending() : lipm_.WorkPending();
}

void WalkPlanner::RunPending(const probe::Probe& probe) {
  if (!WorkPending()) return;
  const probe::Scope mark(probe, probe::Component::kPlanner);
  if (model_ == PlannerModel::kPointMass) {
    point_mass_.RunPending();
  } else {
    lipm_.RunPending();
  }
  probe.Count(probe::Counter::kDdpIterations,
               model_ == PlannerModel::kPointMass ? point_mass_.last_iterations() : lipm_.last_iterations());
}

bool WalkPlanner::Update(std::uint64_t tick) {
  if (model_ == PlannerModel::kPointMass) {
    (void)point_mass_.Update(tick);
  } else {
    (void)lipm_.Update(tick);
  }
  const std::uint64_t n = stats().published;
  const bool fresh = n != published_;
  published_ = n;
  if (fresh) ground_z_ = pending_ground_z_;
  return fresh;
}

bool WalkPlanner::has_plan() const {
  return model_ == PlannerModel::kPointMass ? point_mass_.active() != nullptr : lipm_.active() != nullptr;
}

bool WalkPlanner::in_flight() const {
  return model_ == PlannerModel::kPointMass ? point_mass_.in_flight() : lipm_.in_flight();
}

const HandoffStats& WalkPlanner::stats() const {
  return model_ == PlannerModel::kPointMass ? point_mass_.stats() : lipm_.stats();
}

const planner::PlanRequest* WalkPlanner::active_request() const {
  if (model_ == PlannerModel::kPointMass) {
    return point_mass_.active() != nullptr ? &point_mass_.active()->request : nullptr;
  }
  return lipm_.active() != nullptr ? &lipm_.active()->request : nullptr;
}

Status WalkPlanner::Policy(double t_s, const Vec6& x, Vec3* acc, Vec2* cop) const {
  if (!x.allFinite()) return Status::kInvalidInput;
  if (model_ == PlannerModel::kPointMass) {
    const auto* plan = point_mass_.active();
    if (plan == nullptr) return Status::kNotReady;
    const planner::PointMassModel& m = point_mass_.planner().model;
    Vec6 xg = x;
    xg(2) -= ground_z_;
    if (!m.StateAdmissible(xg)) return Status::kInvalidInput;
    planner::PointMassModel::Control u;
    const Status st = plan->Policy(t_s, xg, u);
    if (!Ok(st)) return st;
    const double fz = u(2) > 0.0 ? u(2) : 0.0;  // the ground only pushes
    const double fz_over_mz = fz / (m.mass_kg * xg(2));
    *acc = Vec3((xg(0) - u(0)) * fz_over_mz, (xg(1) - u(1)) * fz_over_mz, fz / m.mass_kg - m.gravity_mps2);
    *cop = u.head<2>();
    return Status::kOk;
  }
  const auto* plan = lipm_.active();
  if (plan == nullptr) return Status::kNotReady;
  planner::LipmModel::State xl;
  xl << x(0), x(1), x(3), x(4);
  planner::LipmModel::Control u;
  const Status st = plan->Policy(t_s, xl, u);
  if (!Ok(st)) return st;
  const double w2 = lipm_.planner().model.OmegaSquared();
  *acc = Vec3(w2 * (x(0) - u(0)), w2 * (x(1) - u(1)), 0.0);
  *cop = u;
  return Status::kOk;
}

Status WalkPlanner::Sample(double t_s, ComPlanPoint* out) const {
  if (model_ == PlannerModel::kPointMass) {
    const auto* plan = point_mass_.active();
    if (plan == nullptr) return Status::kNotReady;
    planner::PlanSample<planner::PointMassModel> s;
    const Status st = plan->Sample(t_s, s);
    if (!Ok(st)) return st;
    const planner::PointMassModel& m = point_mass_.planner().model;
    const double fz_over_mz = s.u(2) / (m.mass_kg * s.x(2));
    out->com_m = s.x.head<3>() + Vec3(0.0, 0.0, ground_z_);
    out->com_vel_mps = s.x.tail<3>();
    out->com_acc_mps2 = Vec3((s.x(0) - s.u(0)) * fz_over_mz, (s.x(1) - s.u(1)) * fz_over_mz,
                             s.u(2) / m.mass_kg - m.gravity_mps2);
    out->cop_m = s.u.head<2>();
    out->x_nom << out->com_m, out->com_vel_mps;
    out->vx = s.vx;
    out->vxx = s.vxx;
    return Status::kOk;
  }
  const auto* plan = lipm_.active();
  if (plan == nullptr) return Status::kNotReady;
  planner::PlanSample<planner::LipmModel> s;
  const Status st = plan->Sample(t_s, s);
  if (!Ok(st)) return st;
  const planner::LipmModel& m = lipm_.planner().model;
  const double w2 = m.OmegaSquared();
  const double z = planner::ReferenceAt(plan->request, t_s).com_z_m + ground_z_;
  out->com_m = Vec3(s.x(0), s.x(1), z);
  out->com_vel_mps = Vec3(s.x(2), s.x(3), 0.0);
  out->com_acc_mps2 = Vec3(w2 * (s.x(0) - s.u(0)), w2 * (s.x(1) - s.u(1)), 0.0);
  out->cop_m = s.u;
  out->x_nom << out->com_m, out->com_vel_mps;
  // LIPM state (x, y, xd, yd) -> X rows (0, 1, 3, 4).
  static constexpr int kRow[4] = {0, 1, 3, 4};
  out->vx.setZero();
  out->vxx.setZero();
  for (int i = 0; i < 4; ++i) {
    out->vx(kRow[i]) = s.vx(i);
    for (int j = 0; j < 4; ++j) out->vxx(kRow[i], kRow[j]) = s.vxx(i, j);
  }
  return Status::kOk;
}

}  // namespace fw::walking
