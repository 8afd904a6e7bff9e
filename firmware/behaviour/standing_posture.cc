// standing_posture.cc: nominal standing posture and hold gains from the generated model.
#include "firmware/behaviour/standing_posture.h"

#include <cmath>
#include <string_view>

#include "gen/robot_model.h"

namespace fw::behaviour {
namespace {

struct NamedAngle {
  std::string_view joint;
  double q_rad;
};

// Atlas v5 joint names (firmware/robot/atlas_v5.urdf). Legs: hip pitch + knee + ankle pitch
// sum to 0, so the soles stay parallel to the pelvis; knee 0.7 rad lowers the pelvis 3 cm from
// the straight-leg height. Arms: shoulder roll 1.3 rad brings the arms down, upper-arm roll
// 1.57 rad turns the elbow to bend forward, elbow 0.8 rad.
constexpr NamedAngle kStanding[] = {
    {"l_leg_hpy", -0.35}, {"l_leg_kny", 0.7}, {"l_leg_aky", -0.35},
    {"r_leg_hpy", -0.35}, {"r_leg_kny", 0.7}, {"r_leg_aky", -0.35},
    {"l_arm_shx", -1.3},  {"l_arm_ely", 1.57}, {"l_arm_elx", 0.8},
    {"r_arm_shx", 1.3},   {"r_arm_ely", 1.57}, {"r_arm_elx", -0.8},
};

constexpr double kLimitMargin_rad = 0.05;
constexpr double kErrorAtEffortLimit_rad = 0.125;
constexpr double kDampingTime_s = 0.0125;

}  // namespace

Status MakeStandingHoldConfig(HoldPostureConfig* config) {
  using Model = ::fw::RobotModel;
  if (Model::kNumJoints > static_cast<int>(hal::kMaxJoints)) return Status::kCapacityExceeded;
  HoldPostureConfig c;
  c.num_joints = static_cast<std::uint16_t>(Model::kNumJoints);
  c.ramp_s = 1.0;
  for (int i = 0; i < Model::kNumJoints; ++i) {
    const model::JointInfo& j = Model::kJoints[static_cast<std::size_t>(i)];
    double q = 0.0;
    for (const NamedAngle& a : kStanding) {
      if (a.joint == j.name) q = a.q_rad;
    }
    double lo = j.lower, hi = j.upper;
    if (std::isfinite(lo) && std::isfinite(hi) && hi - lo > 2.0 * kLimitMargin_rad) {
      q = std::fmin(std::fmax(q, lo + kLimitMargin_rad), hi - kLimitMargin_rad);
    }
    const double kp = std::isfinite(j.effort_limit) ? j.effort_limit / kErrorAtEffortLimit_rad : 400.0;
    c.q_nominal_rad[i] = q;
    c.q_lower_rad[i] = lo;
    c.q_upper_rad[i] = hi;
    c.kp_Nm_per_rad[i] = kp;
    c.kd_Nms_per_rad[i] = std::isfinite(j.effort_limit) ? kp * kDampingTime_s : 5.0;
  }
  *config = c;
  return Status::kOk;
}

Status MakeStandingPostureTask(wbc::JointVec* posture_rad, std::array<bool, wbc::kNumJoints>* tracked) {
  HoldPostureConfig hold;
  const Status s = MakeStandingHoldConfig(&hold);
  if (!Ok(s)) return s;
  for (int j = 0; j < wbc::kNumJoints; ++j) {
    const std::size_t i = static_cast<std::size_t>(j);
    (*posture_rad)[j] = hold.q_nominal_rad[i];
    (*tracked)[i] = std::string_view(RobotModel::kJoints[i].name).find("_leg_") == std::string_view::npos;
  }
  return Status::kOk;
}

}  // namespace fw::behaviour
