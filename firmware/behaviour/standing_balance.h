// standing_balance.h: the standing balance behaviour: turns a timed script of keyframes (CoM
// over the support centre / a sole, CoM height, which feet support, swing foot lift) into the
// inverse dynamics targets of every tick (thesis 3.5.2 inputs: Eq. 3.19 CoM and frame motions,
// contact plan, Eq. 3.27 joint references).
//
// Start() captures the references from the current estimate (sole poses, pelvis and torso
// orientation, CoM height); keyframes are then interpolated with minimum jerk. The scripts of
// the scenarios are built by MakeBalanceScript (stand, shift CoM over the left foot and
// back, squat 10 cm and up, balance on the left foot for 5 s).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/behaviour/behaviour.h"
#include "firmware/behaviour/flywheel_balance.h"
#include "firmware/core/fixed_vector.h"
#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/model/robot.h"
#include "firmware/wbc/id_params.h"
#include "firmware/wbc/id_targets.h"

namespace fw::behaviour {

enum class BalanceTask : std::uint8_t {
  kStand = 0,       // CoM to the support centre, then stand
  kShiftLeft,       // CoM over the left sole, hold, back to the centre
  kSquat,           // CoM 10 cm down, hold, back up
  kStandOnLeft,     // CoM over the left sole, lift the right foot 5 cm, balance 5 s, put it down
};
const char* BalanceTaskName(BalanceTask task);

// Where a keyframe puts the CoM horizontally.
enum class ComAnchor : std::uint8_t { kSupportCentre = 0, kLeftSole, kRightSole };

// The state reached at the end of a keyframe (interpolated from the previous one over
// duration_s with minimum jerk; contacts switch at the keyframe's start).
struct BalanceKeyframe {
  double duration_s = 1.0;
  ComAnchor com_anchor = ComAnchor::kSupportCentre;
  double com_height_offset_m = 0.0;   // CoM height relative to the height at Start()
  std::array<bool, 2> in_contact{{true, true}};  // left, right
  std::array<double, 2> foot_lift_m{{0.0, 0.0}};  // sole height above its Start() pose
};

inline constexpr std::size_t kMaxKeyframes = 16;
using BalanceScript = FixedVector<BalanceKeyframe, kMaxKeyframes>;

// The script of `task`; kOk or kCapacityExceeded.
Status MakeBalanceScript(BalanceTask task, BalanceScript* script);

struct BalanceConfig {
  BalanceScript script;            // played once from Start(); the last keyframe is then held
  // Joint posture held by the Eq. 3.27 joint term for the back, neck and arms (the legs get
  // their measured angles: damping only, their motion comes from the CoM and feet terms).
  wbc::JointVec joint_posture_rad = wbc::JointVec::Zero();
  std::array<bool, wbc::kNumJoints> posture_joint{};  // true: held at joint_posture_rad
  // Thesis 5.3 angular momentum controller (flywheel_balance.h); off by default. When enabled,
  // the script's CoM keyframes become the reference point of the LIPFM QPs, which set the CoM
  // acceleration, the CoP, the angular momentum rate and the torso / pelvis lean.
  FlywheelBalanceConfig flywheel;
};

class StandingBalance final : public WholeBodyBehaviour {
 public:
  const char* name() const override { return "stand"; }
  // kOk; kInvalidInput for non-finite values or non-positive durations.
  Status Configure(const BalanceConfig& config, const wbc::IdParams& id_params);
  // Captures the references from ctx.dyn (updated at the estimated state) at ctx.t_s. kOk;
  // kNotReady before a successful Configure.
  Status Start(const BehaviourContext& ctx) override;
  // Targets for ctx.t_s (after Start). Before Start: holds the current CoM and frames and
  // returns kNotReady.
  Status Step(const BehaviourContext& ctx, wbc::IdTargets* targets) override;

  bool started() const { return started_; }
  // Index of the keyframe playing (script size when finished), -1 before Start.
  int keyframe() const { return keyframe_; }
  bool finished() const { return started_ && keyframe_ >= static_cast<int>(config_.script.size()); }
  // The CoM target of the last Step without any compensation offset (world, m).
  const Vec3& com_target() const { return com_target_; }
  // The flywheel controller's last output and status (zero / kOk when it is off).
  const FlywheelBalanceOutput& flywheel_output() const { return flywheel_out_; }
  Status flywheel_status() const { return flywheel_status_; }

 private:
  Vec3 AnchorPoint(ComAnchor a) const;
  // Replaces the CoM, CoP, angular momentum and lean targets of *t by the flywheel QPs'.
  void ApplyFlywheel(const BehaviourContext& ctx, wbc::IdTargets* t);

  BalanceConfig config_;
  wbc::IdParams id_params_;
  bool configured_ = false;
  bool started_ = false;
  int keyframe_ = -1;
  double t_start_s_ = 0.0;
  Vec3 com_start_ = Vec3::Zero();
  std::array<Vec3, 2> sole_pos_{{Vec3::Zero(), Vec3::Zero()}};
  std::array<Mat3, 2> sole_rot_{{Mat3::Identity(), Mat3::Identity()}};
  Mat3 pelvis_rot_ = Mat3::Identity();
  Mat3 torso_rot_ = Mat3::Identity();
  Vec3 com_target_ = Vec3::Zero();
  FlywheelBalance flywheel_;
  FlywheelBalanceInput flywheel_in_;
  FlywheelBalanceOutput flywheel_out_;
  Status flywheel_status_ = Status::kOk;
  double flywheel_last_t_s_ = -1.0;  // controller time of the previous flywheel step, < 0 before
};

}  // namespace fw::behaviour

namespace fw::behaviour {

// The script of `task`, the standing posture of standing_posture.h for the back, neck and arms.
Status MakeDefaultBalanceConfig(BalanceTask task, BalanceConfig* config);

}  // namespace fw::behaviour
