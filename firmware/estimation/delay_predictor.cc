// delay_predictor.cc: fixed-delay compensation by forward simulation (see the header).
#include "firmware/estimation/delay_predictor.h"

#include <cmath>

#include "firmware/model/configuration.h"

namespace fw::estimation {
namespace {

double Clamp(double x, double limit) { return x > limit ? limit : (x < -limit ? -limit : x); }

}  // namespace

Status MakeDefaultDelayPredictorConfig(DelayPredictorConfig* config) {
  DelayPredictorConfig c;
  c.sole_frames = {{model::FindFrame<RobotModel>("l_sole"), model::FindFrame<RobotModel>("r_sole")}};
  if (c.sole_frames[0] < 0 || c.sole_frames[1] < 0) return Status::kInvalidInput;
  *config = c;
  return Status::kOk;
}

DelayPredictor::DelayPredictor() {
  for (int j = 0; j < kNumJoints; ++j) effort_limit_Nm_[j] = RobotModel::kJoints[static_cast<std::size_t>(j)].effort_limit;
}

Status DelayPredictor::Configure(const DelayPredictorConfig& config) {
  configured_ = false;
  Reset();
  if (config.delay_ticks < 0 || config.delay_ticks > kMaxDelayTicks || !std::isfinite(config.dt_s) ||
      !(config.dt_s > 0.0) || !std::isfinite(config.armature_kgm2) || config.armature_kgm2 < 0.0) {
    return Status::kInvalidInput;
  }
  for (int f : config.sole_frames) {
    if (f < 0 || f >= RobotModel::kNumFrames) return Status::kInvalidInput;
  }
  config_ = config;
  configured_ = true;
  return Status::kOk;
}

void DelayPredictor::Reset() {
  stats_ = DelayPredictorStats{};
  head_ = 0;
  count_ = 0;
}

void DelayPredictor::Record(const hal::CommandFrame& sent) {
  if (!configured_ || config_.delay_ticks == 0) return;
  ring_[static_cast<std::size_t>(head_)] = sent;
  head_ = (head_ + 1) % config_.delay_ticks;
  if (count_ < config_.delay_ticks) ++count_;
}

// One tick of the plant: the impedance law of `cmd` on (q_, v_), Eq. 6.7, semi-implicit Euler.
Status DelayPredictor::StepOnce(const hal::CommandFrame& cmd, ContactState contact) {
  const double dt = config_.dt_s;
  Status s = dyn_.Update(q_, v_);
  if (!Ok(s)) return s;
  ForwardDynamics::Contacts contacts;
  for (std::size_t c = 0; c < hal::kNumFeet; ++c) {
    contacts.frame[c] = config_.sole_frames[c];
    contacts.active[c] = InContact(contact, c);
  }
  // tau = tau0 - D qdd_j: tau0 the law at the state after a step at zero acceleration, D its
  // implicit part (explicit law: D = 0 and tau0 the law now). Motors off or a joint beyond the
  // frame: no torque.
  Vec<kNumJoints> tau0 = Vec<kNumJoints>::Zero();
  Vec<kNumJoints> added = Vec<kNumJoints>::Constant(config_.armature_kgm2);
  const int n = cmd.motors_enabled ? static_cast<int>(cmd.num_joints) : 0;
  for (int j = 0; j < kNumJoints && j < n; ++j) {
    const hal::JointCommand& c = cmd.joints[static_cast<std::size_t>(j)];
    const double q = q_(7 + j), qd = v_(6 + j);
    if (config_.implicit_law) {
      tau0[j] = c.kp_Nm_per_rad * (c.q_rad - q - dt * qd) + c.kd_Nms_per_rad * (c.qd_radps - qd) + c.tau_ff_Nm;
      added[j] += (c.kd_Nms_per_rad + dt * c.kp_Nm_per_rad) * dt;
    } else {
      tau0[j] = Clamp(c.kp_Nm_per_rad * (c.q_rad - q) + c.kd_Nms_per_rad * (c.qd_radps - qd) + c.tau_ff_Nm,
                      effort_limit_Nm_[j]);
    }
  }
  Vec<kNv> qdd;
  ForwardDynamics::WrenchVector lambda;
  s = fd_.Solve(dyn_, contacts, tau0, added, &qdd, &lambda);
  if (!Ok(s)) return s;
  if (config_.implicit_law) {
    // Saturation: joints whose implicit torque exceeds the limit get the limit, re-solved once.
    bool saturated = false;
    for (int j = 0; j < kNumJoints; ++j) {
      const double tau = tau0[j] - (added[j] - config_.armature_kgm2) * qdd(6 + j);
      if (std::fabs(tau) > effort_limit_Nm_[j]) {
        tau0[j] = Clamp(tau, effort_limit_Nm_[j]);
        added[j] = config_.armature_kgm2;
        saturated = true;
      }
    }
    if (saturated) {
      ++stats_.saturated_steps;
      s = fd_.Solve(dyn_, contacts, tau0, added, &qdd, &lambda);
      if (!Ok(s)) return s;
    }
  }
  v_ += dt * qdd;
  Vec<kNq> q_next;
  s = model::Integrate<RobotModel>(q_, v_, dt, &q_next);
  if (!Ok(s)) return s;
  q_ = q_next;
  return Status::kOk;
}

Status DelayPredictor::PredictState(const Vec<kNq>& q, const Vec<kNv>& v, ContactState contact, Vec<kNq>* q_pred,
                                    Vec<kNv>* v_pred) {
  *q_pred = q;
  *v_pred = v;
  Status s = Status::kOk;
  if (!configured_) {
    s = Status::kNotReady;
  } else if (!q.allFinite() || !v.allFinite()) {
    s = Status::kInvalidInput;
  } else if (count_ < config_.delay_ticks) {
    s = Status::kNotReady;
    ++stats_.not_ready;
  }
  if (Ok(s) && config_.delay_ticks > 0) {
    q_ = q;
    v_ = v;
    // Oldest first: the ring's head is the oldest of the T slots once full.
    for (int k = 0; k < config_.delay_ticks && Ok(s); ++k) {
      s = StepOnce(ring_[static_cast<std::size_t>((head_ + k) % config_.delay_ticks)], contact);
    }
    if (Ok(s) && (!q_.allFinite() || !v_.allFinite())) s = Status::kNumericalFailure;
    if (Ok(s)) {
      *q_pred = q_;
      *v_pred = v_;
      ++stats_.predictions;
    }
  }
  if (!Ok(s)) ++stats_.fallbacks;
  stats_.last_status = s;
  return s;
}

Status DelayPredictor::Predict(const EstimatorOutput& est, EstimatorOutput* out) {
  *out = est;
  if (configured_ && config_.delay_ticks == 0) {
    stats_.last_status = Status::kOk;
    return Status::kOk;
  }
  Vec<kNq> q;
  Vec<kNv> v;
  const Status s = PredictState(est.q, est.v, est.contact, &q, &v);
  if (!Ok(s)) return s;
  // dyn_ holds the last predicted tick's start; the placements need only the kinematics of q.
  const Status ds = dyn_.ComputeKinematics(q);
  if (!Ok(ds)) {
    --stats_.predictions;
    ++stats_.fallbacks;
    stats_.last_status = ds;
    return ds;
  }
  out->q = q;
  out->v = v;
  out->base_pos_world_m = q.head<3>();
  out->base_rot_world = dyn_.BodyRotation(0);
  out->base_vel_world_mps = out->base_rot_world * v.head<3>();
  out->base_angvel_world_radps = out->base_rot_world * v.segment<3>(3);
  out->joint_q_rad = q.tail<kNumJoints>();
  for (std::size_t c = 0; c < hal::kNumFeet; ++c) {
    IgnoreStatus(dyn_.FramePlacement(config_.sole_frames[c], &out->sole_rot_world[c], &out->sole_pos_world_m[c]),
                 "the sole frames were checked in Configure");
  }
  return Status::kOk;
}

}  // namespace fw::estimation
