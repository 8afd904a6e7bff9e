// lipm_walking_sim.cc: LIPM plant + DDP replanning + stepping controller loop.
#include "tools/experiments/lipm_walking_sim.h"

#include <cmath>

#include "firmware/middle/lipm_transition.h"

namespace experiments {

using fw::Status;
using fw::Vec2;
using fw::Vec4;
using fw::planner::FootSide;

LipmWalkingSim::LipmWalkingSim(const WalkingConfig& config)
    : config_(config),
      planner_(std::make_unique<fw::planner::LipmPlanner>()),
      plan_(std::make_unique<fw::planner::LipmPlanner::Plan>()),
      controller_(std::make_unique<fw::middle::SteppingController>()) {
  omega_ = std::sqrt(planner_->model.gravity_mps2 / config.com_height_m);
  planner_->model.com_height_m = config.com_height_m;
  config_.stepping.omega_radps = omega_;
  controller_->config = config_.stepping;
}

LipmWalkingSim::LipmWalkingSim(const LipmWalkingSim& o)
    : config_(o.config_),
      omega_(o.omega_),
      t_s_(o.t_s_),
      com_(o.com_),
      stance_(o.stance_),
      planner_(std::make_unique<fw::planner::LipmPlanner>(*o.planner_)),
      plan_(std::make_unique<fw::planner::LipmPlanner::Plan>(*o.plan_)),
      controller_(std::make_unique<fw::middle::SteppingController>(*o.controller_)),
      steps_(o.steps_),
      ticks_(),
      log_ticks_(o.log_ticks_),
      controller_failures_(o.controller_failures_) {}

Vec2 LipmWalkingSim::NominalNext(const fw::planner::Footstep& from, int k) const {
  // k-th foothold after `from` (k >= 1), each relative to the previous (5.2.4: the next desired
  // footstep is always updated with respect to the current stance foot).
  Vec2 p = from.pos_m.head<2>();
  bool left = from.side == FootSide::kLeft;
  for (int i = 0; i < k; ++i) {
    if (config_.gait == Gait::kForwardX) {
      p(0) += config_.forward_step_m;
    } else {
      p(1) += left ? -config_.lateral_step_m : config_.lateral_step_m;
    }
    left = !left;
  }
  return p;
}

Status LipmWalkingSim::Replan() {
  fw::planner::PlanRequest r;
  r.t0_s = t_s_;
  r.dt_s = planner_->model.dt_s;
  r.horizon_s = config_.cycle_s * config_.plan_steps;
  r.com_height_m = config_.com_height_m;
  (void)r.footsteps.PushBack(stance_);
  bool left = stance_.side == FootSide::kLeft;
  for (int k = 1; k < config_.plan_steps; ++k) {
    left = !left;
    fw::planner::Footstep f;
    f.side = left ? FootSide::kLeft : FootSide::kRight;
    f.pos_m.head<2>() = NominalNext(stance_, k);
    f.touchdown_s = stance_.touchdown_s + config_.cycle_s * k;
    (void)r.footsteps.PushBack(f);
  }
  const Status st = planner_->MakePlan(r, com_, *plan_);
  return st == Status::kIterationLimit ? Status::kOk : st;
}

Status LipmWalkingSim::Start(const Vec4& com) {
  t_s_ = 0.0;
  com_ = com;
  stance_ = fw::planner::Footstep{};
  stance_.side = FootSide::kLeft;
  stance_.touchdown_s = 0.0;
  stance_.pos_m = config_.gait == Gait::kInPlaceY
                      ? fw::Vec3(0.0, 0.5 * config_.lateral_step_m, 0.0)
                      : fw::Vec3(0.0, 0.0, 0.0);
  steps_.clear();
  ticks_.clear();
  controller_failures_ = 0;
  const Status st = Replan();
  controller_->BeginSwing(t_s_, config_.cycle_s);
  return st;
}

Status LipmWalkingSim::Tick() {
  const auto& req = plan_->request;
  fw::middle::SteppingInput in;
  in.now_s = t_s_;
  in.com = com_;
  in.stance = stance_;
  in.planned_next_xy_m = req.footsteps[1].pos_m.head<2>();
  in.planned_touchdown_s = req.footsteps[1].touchdown_s;
  in.next_stance_s = req.footsteps[2].touchdown_s - req.footsteps[1].touchdown_s;
  in.plan = plan_.get();
  fw::middle::SteppingCommand cmd;
  Status st = controller_->Update(in, cmd);
  if (st != Status::kOk) ++controller_failures_;
  if (cmd.time_to_touchdown_s < 0.5 * config_.sim_dt_s) {
    // Touchdown: the swing foot lands exactly at the commanded foothold (5.2.2: the leg swings
    // perfectly), becomes the stance foot, and the plan is rebuilt from the current state.
    StepRecord rec;
    rec.time_s = t_s_;
    rec.foot_xy_m = cmd.foot_xy_m;
    rec.com = com_;
    rec.offset_m = cmd.foot_xy_m - stance_.pos_m.head<2>();
    rec.duration_s = t_s_ - stance_.touchdown_s;
    rec.side = stance_.side == FootSide::kLeft ? FootSide::kRight : FootSide::kLeft;
    steps_.push_back(rec);
    stance_.pos_m.head<2>() = cmd.foot_xy_m;
    stance_.side = rec.side;
    stance_.touchdown_s = t_s_;
    const Status rp = Replan();
    if (rp != Status::kOk) return rp;
    controller_->BeginSwing(t_s_, config_.cycle_s);
    in.stance = stance_;
    in.planned_next_xy_m = plan_->request.footsteps[1].pos_m.head<2>();
    in.planned_touchdown_s = plan_->request.footsteps[1].touchdown_s;
    in.next_stance_s = plan_->request.footsteps[2].touchdown_s - in.planned_touchdown_s;
    st = controller_->Update(in, cmd);
    if (st != Status::kOk) ++controller_failures_;
  }
  if (log_ticks_) {
    ticks_.push_back(TickRecord{t_s_, com_, cmd.cop_xy_m, stance_.pos_m.head<2>(), cmd.foot_xy_m,
                                cmd.time_to_touchdown_s, cmd.cop_saturated});
  }
  com_ = fw::middle::LipmPropagate(omega_, com_, cmd.cop_xy_m, config_.sim_dt_s);
  t_s_ += config_.sim_dt_s;
  return Status::kOk;
}

Status LipmWalkingSim::RunUntil(double t_end_s) {
  while (t_s_ < t_end_s - 1e-9) {
    const Status st = Tick();
    if (st != Status::kOk) return st;
    if (Fallen()) return Status::kOk;
  }
  return Status::kOk;
}

bool LipmWalkingSim::Fallen() const {
  if (!com_.allFinite()) return true;
  return (com_.head<2>() - stance_.pos_m.head<2>()).norm() > 1.0;
}

StepShape ShapeOf(const std::vector<StepRecord>& steps, std::size_t i, Gait gait) {
  StepShape s;
  if (i == 0 || i >= steps.size()) return s;
  const StepRecord& r = steps[i];
  const Vec2 old_stance = steps[i - 1].foot_xy_m;
  s.rel_com.head<2>() = r.com.head<2>() - old_stance;
  s.rel_com.tail<2>() = r.com.tail<2>();
  s.offset = r.offset_m;
  s.duration_s = r.duration_s;
  if (gait == Gait::kInPlaceY && r.side == FootSide::kLeft) {
    // Mirror y so left and right touchdowns of the periodic gait coincide.
    s.rel_com(1) = -s.rel_com(1);
    s.rel_com(3) = -s.rel_com(3);
    s.offset(1) = -s.offset(1);
  }
  return s;
}

bool ShapesClose(const StepShape& a, const StepShape& b) {
  return (a.rel_com.head<2>() - b.rel_com.head<2>()).cwiseAbs().maxCoeff() < 0.01 &&
         (a.rel_com.tail<2>() - b.rel_com.tail<2>()).cwiseAbs().maxCoeff() < 0.02 &&
         (a.offset - b.offset).cwiseAbs().maxCoeff() < 0.01 &&
         std::fabs(a.duration_s - b.duration_s) < 0.01;
}

}  // namespace experiments
