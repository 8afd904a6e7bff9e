// keyframe_trajectory.cc: key frames -> FK targets, momentum-bounded timing, linear interpolation
// (thesis 4.3.2).
#include "firmware/manipulation/keyframe_trajectory.h"

#include <cmath>

namespace fw::manipulation {
namespace {

using Model = RobotModel;
// The frame queries cannot fail: Plan checked every frame id before storing ids_.
constexpr const char* kFramesChecked = "frame ids checked by Plan";

Mat3 MeanRotation(const Mat3& a, const Mat3& b) {
  const Quat qa(a), qb(b);
  return qa.normalized().slerp(0.5, qb.normalized()).toRotationMatrix();
}

// Rotation vector of r (axis * angle, rad).
Vec3 Log(const Mat3& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

Mat3 SlerpRotation(const Mat3& a, const Mat3& b, double s) {
  Quat qa(a), qb(b);
  qa.normalize();
  qb.normalize();
  return qa.slerp(s, qb).toRotationMatrix();
}

}  // namespace

void KeyframeTrajectory::Evaluate(const JointConfig& joints, const std::array<Vec3, 2>& anchor_pos,
                                  const std::array<Mat3, 2>& anchor_rot, Frame* f) {
  // FK with the base at the origin, then the rigid motion that puts the mean sole pose on the
  // mean anchor pose.
  Vec<Model::kNq> q = model::NeutralConfiguration<Model>();
  q.tail<kNumJoints>() = joints;
  IgnoreStatus(dyn_.ComputeKinematics(q), "joints checked finite by Plan, base unit quaternion");
  std::array<Mat3, 2> r;
  std::array<Vec3, 2> p;
  for (std::size_t c = 0; c < 2; ++c)
    IgnoreStatus(dyn_.FramePlacement(ids_.sole[c], &r[c], &p[c]), kFramesChecked);
  const Mat3 r_base = MeanRotation(anchor_rot[0], anchor_rot[1]) * MeanRotation(r[0], r[1]).transpose();
  const Vec3 p_base = 0.5 * (anchor_pos[0] + anchor_pos[1]) - r_base * (0.5 * (p[0] + p[1]));
  const Quat qb(r_base);
  q.head<3>() = p_base;
  q(3) = qb.w();
  q(4) = qb.x();
  q(5) = qb.y();
  q(6) = qb.z();
  IgnoreStatus(dyn_.ComputeKinematics(q), "joints checked finite by Plan, base unit quaternion");
  dyn_.ComputeCentroidalMatrix();
  f->q = q;
  f->com = dyn_.CoM();
  Vec3 tmp;
  IgnoreStatus(dyn_.FramePlacement(ids_.pelvis, &f->pelvis_rot, &tmp), kFramesChecked);
  if (ids_.torso >= 0)
    IgnoreStatus(dyn_.FramePlacement(ids_.torso, &f->torso_rot, &tmp), kFramesChecked);
  for (int h = 0; h < 2; ++h) {
    const std::size_t k = static_cast<std::size_t>(h);
    IgnoreStatus(dyn_.FramePlacement(ids_.hand[k], &f->hand_rot[k], &f->hand_pos[k]),
                 kFramesChecked);
  }
}

// The finite-difference generalised velocity for a unit duration, dv (model convention: base
// twist in base axes), and its centroidal momentum at both frames: T >= |C dv| / bound.
double KeyframeTrajectory::MinDuration(const Frame& a, const Frame& b) {
  Vec<Model::kNv> dv = Vec<Model::kNv>::Zero();
  const Quat qa(a.q(3), a.q(4), a.q(5), a.q(6)), qb(b.q(3), b.q(4), b.q(5), b.q(6));
  const Mat3 ra = qa.normalized().toRotationMatrix(), rb = qb.normalized().toRotationMatrix();
  dv.head<3>() = ra.transpose() * (b.q.head<3>() - a.q.head<3>());
  dv.segment<3>(3) = Log(ra.transpose() * rb);
  dv.tail<kNumJoints>() = b.q.tail<kNumJoints>() - a.q.tail<kNumJoints>();
  double t = limits_.min_segment_s;
  for (const Frame* f : {&a, &b}) {
    IgnoreStatus(dyn_.ComputeKinematics(f->q),
                 "frame_[] holds Evaluate's finite, normalised configurations");
    dyn_.ComputeCentroidalMatrix();
    const Vec6 h = dyn_.Cmm() * dv;
    t = std::fmax(t, h.head<3>().norm() / limits_.max_linear_momentum_kgmps);
    t = std::fmax(t, h.tail<3>().norm() / limits_.max_angular_momentum_kgm2ps);
  }
  return t;
}

Status KeyframeTrajectory::Plan(const Vec<Model::kNq>& q_now, const std::array<Vec3, 2>& anchor_pos,
                                const std::array<Mat3, 2>& anchor_rot, const JointConfig* frames, int n,
                                const KeyframeFrames& ids, const KeyframeLimits& limits, double t_s, int* bad_frame) {
  *bad_frame = -1;
  if (n > kMaxKeyframes) return Status::kCapacityExceeded;
  if (n < 1 || frames == nullptr || !q_now.allFinite() || !std::isfinite(t_s) || !anchor_pos[0].allFinite() ||
      !anchor_pos[1].allFinite() || !anchor_rot[0].allFinite() || !anchor_rot[1].allFinite()) {
    return Status::kInvalidInput;
  }
  if (!(limits.max_linear_momentum_kgmps > 0.0) || !(limits.max_angular_momentum_kgm2ps > 0.0) ||
      !std::isfinite(limits.max_linear_momentum_kgmps) || !std::isfinite(limits.max_angular_momentum_kgm2ps) ||
      !std::isfinite(limits.min_segment_s) || !(limits.min_segment_s > 0.0)) {
    return Status::kInvalidInput;
  }
  for (int f : {ids.sole[0], ids.sole[1], ids.hand[0], ids.hand[1], ids.pelvis}) {
    if (f < 0 || f >= Model::kNumFrames) return Status::kInvalidInput;
  }
  if (ids.torso < -1 || ids.torso >= Model::kNumFrames) return Status::kInvalidInput;
  for (int i = 0; i < n; ++i) {
    const JointConfig& f = frames[i];
    bool ok = f.allFinite();
    for (int j = 0; ok && j < kNumJoints; ++j) {
      const model::JointInfo& info = Model::kJoints[static_cast<std::size_t>(j)];
      ok = f[j] >= info.lower && f[j] <= info.upper;
    }
    if (!ok) {
      *bad_frame = i;
      return Status::kInvalidInput;
    }
  }
  ids_ = ids;
  limits_ = limits;
  // Frame 0: the current configuration (joints from q_now, placed like the others so the
  // interpolation starts where the IK stands).
  Evaluate(q_now.tail<kNumJoints>(), anchor_pos, anchor_rot, &frame_[0]);
  for (int i = 0; i < n; ++i) Evaluate(frames[i], anchor_pos, anchor_rot, &frame_[static_cast<std::size_t>(i + 1)]);
  num_frames_ = n + 1;
  for (int k = 0; k < n; ++k) {
    duration_[static_cast<std::size_t>(k)] = MinDuration(frame_[static_cast<std::size_t>(k)], frame_[static_cast<std::size_t>(k + 1)]);
  }
  t0_s_ = t_s;
  return Status::kOk;
}

double KeyframeTrajectory::total_duration() const {
  double t = 0.0;
  for (int k = 0; k + 1 < num_frames_; ++k) t += duration_[static_cast<std::size_t>(k)];
  return t;
}

KeyframeSample KeyframeTrajectory::Sample(double t_s) const {
  KeyframeSample out;
  if (num_frames_ < 1) {
    out.finished = true;
    return out;
  }
  // Segment k and the fraction s in it.
  double t = t_s - t0_s_;
  int k = 0;
  const int segments = num_frames_ - 1;
  while (k < segments && t >= duration_[static_cast<std::size_t>(k)]) {
    t -= duration_[static_cast<std::size_t>(k)];
    ++k;
  }
  const bool finished = k >= segments;
  const Frame& a = frame_[static_cast<std::size_t>(finished ? num_frames_ - 1 : k)];
  const Frame& b = frame_[static_cast<std::size_t>(finished ? num_frames_ - 1 : k + 1)];
  const double T = finished ? 1.0 : duration_[static_cast<std::size_t>(k)];
  const double s = finished ? 0.0 : (t < 0.0 ? 0.0 : t / T);
  const double rate = finished || t < 0.0 ? 0.0 : 1.0 / T;  // ds/dt
  out.segment = finished ? segments : k;
  out.finished = finished;
  const JointConfig dq = b.q.tail<kNumJoints>() - a.q.tail<kNumJoints>();
  out.q_rad = a.q.tail<kNumJoints>() + s * dq;
  out.qd_radps = rate * dq;
  out.com_m = a.com + s * (b.com - a.com);
  out.com_vel_mps = rate * (b.com - a.com);
  out.pelvis_rot = SlerpRotation(a.pelvis_rot, b.pelvis_rot, s);
  out.pelvis_angvel_radps = rate * Log(b.pelvis_rot * a.pelvis_rot.transpose());
  out.torso_rot = SlerpRotation(a.torso_rot, b.torso_rot, s);
  out.torso_angvel_radps = rate * Log(b.torso_rot * a.torso_rot.transpose());
  for (int h = 0; h < 2; ++h) {
    const std::size_t i = static_cast<std::size_t>(h);
    out.hand_pos_m[i] = a.hand_pos[i] + s * (b.hand_pos[i] - a.hand_pos[i]);
    out.hand_vel_mps[i] = rate * (b.hand_pos[i] - a.hand_pos[i]);
    out.hand_rot[i] = SlerpRotation(a.hand_rot[i], b.hand_rot[i], s);
    out.hand_angvel_radps[i] = rate * Log(b.hand_rot[i] * a.hand_rot[i].transpose());
  }
  return out;
}

}  // namespace fw::manipulation
