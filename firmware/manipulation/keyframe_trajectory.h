// keyframe_trajectory.h: full-body key-frame trajectories of thesis 4.3.2: a list of joint
// configurations (a planner's key frames) becomes Cartesian targets by forward kinematics (CoM,
// pelvis and torso orientation, both palms), linear interpolation between frames for the joints
// and every Cartesian target (slerp for orientations), and the minimum duration between two
// frames from a bound on the centroidal momentum (Eq. 3.8): with the finite-difference velocity
// dq / T between the frames, |C dq| / T <= bound gives T >= |C dq| / bound (linear and angular
// parts separately, C evaluated at both frames), so heavy whole-body motions slow down.
//
// Each frame's floating base is placed so that the mean of its two sole poses coincides with the
// mean of the given contact anchors (the IK's anchors): key frames then describe motions with the
// feet where they are. The current configuration is prepended as frame 0.
#pragma once

#include <array>

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/model/robot.h"

namespace fw::manipulation {

inline constexpr int kNumJoints = RobotModel::kNumJoints;
inline constexpr int kMaxKeyframes = 32;  // the thesis's plans have 15 to 30
using JointConfig = Vec<kNumJoints>;

struct KeyframeLimits {
  // Bounds on the centroidal momentum of the finite-difference velocity (thesis 4.3.2; the thesis
  // gives no values). Chosen for slow manipulation: the 174 kg robot's CoM at 3.4 cm/s, about
  // 0.1 rad/s of whole-body rotation (I_G ~ 20 kg m^2 about a horizontal axis); an arm of ~10 kg
  // swinging at 0.6 m/s reaches the linear bound.
  double max_linear_momentum_kgmps = 6.0;
  double max_angular_momentum_kgm2ps = 2.0;
  double min_segment_s = 0.2;   // floor per segment (a frame that barely moves)
};

// The targets at one time, world axes.
struct KeyframeSample {
  JointConfig q_rad = JointConfig::Zero();
  JointConfig qd_radps = JointConfig::Zero();
  Vec3 com_m = Vec3::Zero();
  Vec3 com_vel_mps = Vec3::Zero();
  Mat3 pelvis_rot = Mat3::Identity();
  Vec3 pelvis_angvel_radps = Vec3::Zero();
  Mat3 torso_rot = Mat3::Identity();
  Vec3 torso_angvel_radps = Vec3::Zero();
  std::array<Vec3, 2> hand_pos_m{{Vec3::Zero(), Vec3::Zero()}};
  std::array<Mat3, 2> hand_rot{{Mat3::Identity(), Mat3::Identity()}};
  std::array<Vec3, 2> hand_vel_mps{{Vec3::Zero(), Vec3::Zero()}};
  std::array<Vec3, 2> hand_angvel_radps{{Vec3::Zero(), Vec3::Zero()}};
  int segment = 0;       // index of the segment playing (frame segment -> segment + 1)
  bool finished = false; // past the last frame (its targets are held)
};

struct KeyframeFrames {
  std::array<int, 2> sole{{-1, -1}};  // model frames
  std::array<int, 2> hand{{-1, -1}};
  int pelvis = 0;
  int torso = -1;
};

class KeyframeTrajectory {
 public:
  // Plans from q_now (the IK state) through frames[0..n) starting at t_s. Statuses: kOk;
  // kInvalidInput (n < 1, non-finite values, a joint outside its URDF limits, a bad limit or
  // frame index: *bad_frame names the first offending frame, -1 for the other arguments);
  // kCapacityExceeded (n > kMaxKeyframes). On error the previous plan is kept.
  Status Plan(const Vec<RobotModel::kNq>& q_now, const std::array<Vec3, 2>& anchor_pos,
              const std::array<Mat3, 2>& anchor_rot, const JointConfig* frames, int n, const KeyframeFrames& ids,
              const KeyframeLimits& limits, double t_s, int* bad_frame);
  bool planned() const { return num_frames_ > 0; }
  void Clear() { num_frames_ = 0; }
  KeyframeSample Sample(double t_s) const;
  // Duration of segment k (frame k -> k + 1; frame 0 is the start configuration), s.
  double segment_duration(int k) const { return duration_[static_cast<std::size_t>(k)]; }
  int num_segments() const { return num_frames_ - 1; }
  double total_duration() const;

 private:
  struct Frame {
    Vec<RobotModel::kNq> q = Vec<RobotModel::kNq>::Zero();
    Vec3 com = Vec3::Zero();
    Mat3 pelvis_rot = Mat3::Identity();
    Mat3 torso_rot = Mat3::Identity();
    std::array<Vec3, 2> hand_pos{{Vec3::Zero(), Vec3::Zero()}};
    std::array<Mat3, 2> hand_rot{{Mat3::Identity(), Mat3::Identity()}};
  };
  void Evaluate(const JointConfig& joints, const std::array<Vec3, 2>& anchor_pos, const std::array<Mat3, 2>& anchor_rot,
                Frame* f);
  double MinDuration(const Frame& a, const Frame& b);

  RobotDynamics dyn_;
  KeyframeFrames ids_;
  KeyframeLimits limits_;
  std::array<Frame, kMaxKeyframes + 1> frame_{};
  std::array<double, kMaxKeyframes> duration_{};
  int num_frames_ = 0;
  double t0_s_ = 0.0;
};

}  // namespace fw::manipulation
