// manipulation.h: the manipulation controller of thesis 4.3: IK solves the desired full state
// and ID stabilises it (Eq. 4.4 and 4.5 replace the Cartesian and joint targets of Eq. 3.19 and
// 3.27 by the IK's internal state), driven by interpolated hand targets with nudging (4.3.1),
// key-frame trajectories timed by a centroidal momentum bound (4.3.2) and hand force servoing
// (4.3.3), with fall prevention (4.3.4): when the corrected capture point comes near the edge of
// the support the behaviour stops every trajectory, holds the posture it has and refuses motion
// commands (kNotReady) until ResetFallPrevention.
//
// It is the controller's behaviour BehaviourKind::kManipulate (behaviour::WholeBodyBehaviour):
// the controller configures it, starts it at the hand-over and steps it every whole-body tick;
// hand targets reach it through Controller::manipulation().
//
//   static fw::manipulation::ManipulationBehaviour m;   // ~0.4 MB static state
//   m.Configure(config);  m.Start(ctx);                  // at the hand-over to whole-body control
//   commands: m.MoveHand(...), m.NudgeHand(...), m.PlayKeyframes(...), m.PressHand(...), m.Stop(...)
//   every tick: m.Step(ctx, &id_targets);  // or the explicit form (tests): m.Step(est, dyn, wrist, offset, t, &t)
#pragma once

#include <array>
#include <cstdint>

#include "hal/status.h"
#include "firmware/behaviour/behaviour.h"
#include "firmware/core/types.h"
#include "firmware/estimation/estimator_output.h"
#include "firmware/ik/inverse_kinematics.h"
#include "firmware/manipulation/force_servo.h"
#include "firmware/manipulation/hand_trajectory.h"
#include "firmware/manipulation/keyframe_trajectory.h"
#include "firmware/model/robot.h"
#include "firmware/probe/tick_probe.h"
#include "firmware/safety/fall_prevention.h"
#include "firmware/wbc/id_params.h"
#include "firmware/wbc/id_targets.h"

namespace fw::manipulation {

inline constexpr int kLeftHand = 0;
inline constexpr int kRightHand = 1;

struct ManipulationConfig {
  ik::IkParams ik;
  HandMotionLimits hand_limits;
  KeyframeLimits keyframe_limits;
  ForceServoConfig force;
  // Whether Step receives wrist force/torque measurements; without them PressHand is refused
  // (kUnavailable): the servo would push blindly.
  bool wrist_ft_available = false;
  safety::FallPreventionConfig fall;
  bool fall_prevention_enabled = true;
  // CoM offset compensation (thesis 3.7) through the IK: the IK's CoM target leans into the
  // estimated offset x_err (Eq. 3.43), ramped in over com_offset_ramp_s (s) once the estimate is
  // valid, as the controller ramps its own. The controller's ID-level CoM offset is off for this
  // behaviour (MakeControllerConfig), since the ID's CoM target is the IK's CoM (Eq. 4.4).
  bool lean_into_com_offset = true;
  double com_offset_ramp_s = 1.0;
  // Thesis 4.3.2: during key frames the IK tracks the interpolated configuration but weights the
  // Cartesian targets (hands, CoM, pelvis, torso) higher: these scale IkWeights.
  double keyframe_hand_weight_scale = 2.0;
  double keyframe_joint_weight_scale = 1.0;
  // ID joint tracking of Eq. 4.5 while manipulating (the 3.5.4 values, 5 / 2 with w_qdd 0.1, are
  // the walking controller's, where the legs' joint targets are loose): the IK's configuration is
  // consistent with every other ID target, so it can be tracked stiffly; chosen in the ODE
  // simulation (with 5 / 2 the legs sagged 0.05 rad at the knees and the pelvis yawed 0.02 rad
  // under a one-arm reach: 1.4 cm at the palm).
  double id_joint_kp = 30.0;
  double id_joint_kd = 11.0;
  double id_joint_weight = 0.3;
  // Outer loop on the palm position (the thesis's visual servoing nudges the Cartesian targets
  // the same way, 4.3.1): while a hand holds a goal, its IK target is offset by the integral of
  // gain * (goal - palm of the estimated state), |offset| <= max; the offset is kept through
  // later motions and cleared at Start and on a freeze; it integrates only while the IK palm is
  // within 5 mm of its target (no wind-up against a limit or a capsule pair). It removes the steady difference between
  // the IK's state and the robot's (measured in the ODE simulation: 1.1 cm at the palm from a
  // 20 mrad pelvis pitch the whole-body controller leaves, present when standing too).
  double hand_servo_gain_per_s = 1.0;
  double hand_servo_max_offset_m = 0.05;
  // Joints of each arm (their references follow the IK while the hand has a target: the posture
  // pulls only on the other joints).
  std::array<std::array<bool, kNumJoints>, 2> arm_joint{};
};

// Defaults for fw::RobotModel: MakeDefaultIkParams, the limits' defaults, arms = joints named
// l_arm_* / r_arm_*, fall prevention on. kNotFound / kInvalidInput from the IK parameters.
Status MakeDefaultManipulationConfig(ManipulationConfig* config);
// kOk when every part is valid.
Status ValidateManipulationConfig(const ManipulationConfig& config);
// The ID parameters while manipulating: *id with the joint tracking of the configuration.
void ApplyManipulationIdParams(const ManipulationConfig& config, wbc::IdParams* id);

enum class ManipulationMode : std::uint8_t { kIdle = 0, kHold, kHands, kKeyframes, kFrozen };
const char* ManipulationModeName(ManipulationMode mode);

// What happened in the last tick (logs, the simulation summary).
struct ManipulationStatus {
  ManipulationMode mode = ManipulationMode::kIdle;
  Status ik_status = Status::kNotReady;
  std::array<Vec3, 2> hand_target_pos_m{{Vec3::Zero(), Vec3::Zero()}};  // what the IK was asked
  std::array<Mat3, 2> hand_target_rot{{Mat3::Identity(), Mat3::Identity()}};
  std::array<double, 2> hand_ik_error_m{{0.0, 0.0}};  // |IK palm - target| after this tick
  std::array<Vec3, 2> hand_servo_offset_m{{Vec3::Zero(), Vec3::Zero()}};  // outer palm loop
  safety::FallCheck fall;
  bool frozen = false;
  double frozen_t_s = -1.0;
  int keyframe_segment = -1;
  bool pressing = false;
  double press_force_N = 0.0;     // filtered measured normal force
  double press_depth_m = 0.0;
  std::uint32_t refused_commands = 0;  // commands refused while frozen
};

class ManipulationBehaviour final : public behaviour::WholeBodyBehaviour {
 public:
  // ---- the behaviour slot (behaviour::WholeBodyBehaviour) -----------------------------------
  const char* name() const override { return "manipulate"; }
  // Start(ctx.est, ctx.t_s).
  Status Start(const behaviour::BehaviourContext& ctx) override;
  // The explicit Step with no wrist forces (the robot's wrist F/T sensors are not wired:
  // wrist_ft_available is false), the ramped CoM offset of lean_into_com_offset, and the IK
  // marked on ctx.probe (component inverse_kinematics, counter ik_qp_iterations).
  Status Step(const behaviour::BehaviourContext& ctx, wbc::IdTargets* targets) override;

  Status Configure(const ManipulationConfig& config);
  const ManipulationConfig& config() const { return config_; }

  // Starts at the estimated state: IK state = est.q, every target holds what is there now.
  // kNotReady (unconfigured), kInvalidInput (a bad estimate).
  Status Start(const estimation::EstimatorOutput& est, double t_s);
  bool started() const { return started_; }

  // ---- motion commands (kNotReady while frozen by fall prevention or before Start) ----------
  // Hand `hand` to the palm pose (pos, rot), world, over duration_s (<= 0: shortest within the
  // limits). kInvalidInput for a bad hand index, non-finite values or a non-rotation. A target
  // the robot cannot reach is tracked as closely as the IK's constraints allow (see status()).
  Status MoveHand(int hand, const Vec3& pos_m, const Mat3& rot, bool track_orientation, double duration_s, double t_s);
  // Nudging (4.3.1): shifts that hand's goal by dp (m) and a rotation vector drot (rad, world).
  Status NudgeHand(int hand, const Vec3& dp_m, const Vec3& drot_rad, double t_s);
  // Key frames (4.3.2): joint configurations in the model's joint order. *bad_frame names the
  // first rejected frame (-1 when the problem is elsewhere).
  Status PlayKeyframes(const JointConfig* frames, int n, double t_s, int* bad_frame);
  // Force servoing (4.3.3): press hand `hand` along -normal (world, unit, out of the surface)
  // with force_N from its current target. kUnavailable without wrist F/T measurements.
  Status PressHand(int hand, const Vec3& normal, double force_N, double t_s);
  // Ends every motion: the hands hold their current IK poses.
  Status Stop(double t_s);
  // The operator's reset after a fall-prevention freeze: commands are accepted again.
  void ResetFallPrevention();

  // One tick. est: the estimate; dyn: updated at the estimate; wrist_force_world_N: force of the
  // environment on each hand (world, N; from the wrist F/T sensors, zero without them);
  // com_offset_m: the CoM offset (thesis 3.7, Eq. 3.43; ramped) the IK's CoM target leans
  // into. Writes the ID targets of Eq. 4.4-4.5. Returns the IK status (kOk; its failure
  // statuses, the targets then hold the IK's unchanged state) or kNotReady. probe: where the IK
  // step is marked (null: nowhere).
  Status Step(const estimation::EstimatorOutput& est, const RobotDynamics& dyn,
              const std::array<Vec3, 2>& wrist_force_world_N, const Vec3& com_offset_m, double t_s,
              wbc::IdTargets* targets, const probe::Probe* probe = nullptr);

  ManipulationMode mode() const { return status_.mode; }
  bool frozen() const { return status_.frozen; }
  const ManipulationStatus& status() const { return status_; }
  const ik::IkOutput& ik_output() const { return ik_out_; }
  const ik::InverseKinematicsQp& ik() const { return ik_; }
  const KeyframeTrajectory& keyframes() const { return keyframes_; }
  const ForceServo& force_servo(int hand) const { return force_[static_cast<std::size_t>(hand)]; }

 private:
  bool Accepting(double t_s);
  // The CoM offset the IK leans into this tick (lean_into_com_offset, ramped).
  Vec3 RampedComOffset(const estimation::EstimatorOutput& est, double t_s);
  void Freeze(const estimation::EstimatorOutput& est, double t_s);
  void HoldHere(double t_s);
  void FillFallInput(const estimation::EstimatorOutput& est, const RobotDynamics& dyn, double t_s,
                     safety::FallInput* in) const;
  void BuildIkTargets(const RobotDynamics& dyn, const std::array<Vec3, 2>& wrist_force_world_N, const Vec3& com_offset_m,
                      double t_s);
  void WriteIdTargets(wbc::IdTargets* t) const;

  ManipulationConfig config_;
  bool configured_ = false;
  bool started_ = false;
  ik::InverseKinematicsQp ik_;
  ik::IkTargets ik_targets_;
  ik::IkOutput ik_out_;
  std::array<HandTrajectory, 2> hand_{};
  std::array<bool, 2> track_orientation_{{true, true}};
  std::array<Vec3, 2> servo_offset_{{Vec3::Zero(), Vec3::Zero()}};  // outer palm loop
  std::array<ForceServo, 2> force_{};
  KeyframeTrajectory keyframes_;
  safety::FallPrevention fall_;
  ManipulationStatus status_;
  // Held references captured at Start (posture of the joints no motion drives, upright frames).
  JointConfig posture_rad_ = JointConfig::Zero();
  Mat3 pelvis_rot_ = Mat3::Identity();
  Mat3 torso_rot_ = Mat3::Identity();
  double offset_valid_since_s_ = -1.0;  // first tick of the current valid CoM offset estimate, s
};

}  // namespace fw::manipulation
