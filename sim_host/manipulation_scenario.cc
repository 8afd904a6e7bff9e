// manipulation_scenario.cc: commands, wall, ground truth and summary of the manipulation runs.
#include "sim_host/manipulation_scenario.h"

#include <cmath>
#include <cstdio>

#include "firmware/manipulation/keyframe_trajectory.h"

namespace fw::sim {
namespace {

using Model = RobotModel;

// Rz(yaw) Ry(pitch) Rx(roll).
Mat3 FromRpy(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

std::string Fmt(const char* format, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c, d);
  return buf;
}

// The wall of wall_press: its face at x = wall_x, 2 m wide, 1.6 m high, 10 cm thick.
constexpr double kWallThickness_m = 0.1;
// A reach whose IK palm ends farther than this from the IK's target is outside the workspace
// (a joint limit, capsule pair or the CoM limit binds), m. Evidence: make reach-grid (120
// targets): where nothing binds the IK ends within 0.1-2.1 mm of its target (the IK's damped
// convergence in 10 s); where a constraint binds, 3.9-16.7 mm short.
constexpr double kWorkspaceTolerance_m = 0.003;
// The approach stops this far in front of the wall (m); the force servo closes the gap.
constexpr double kApproachGap_m = 0.02;

}  // namespace

bool ManipulationScenario::Init(const SimOptions& options, const RobotDescription& robot, OdeWorld* world,
                                std::string* error) {
  options_ = options;
  const ManipulationOptions& m = options.manipulation;
  if (!options.record_path.empty()) {
    *error = "--record: the manipulation scenarios are not recordable yet (the tick file has no manipulation commands)";
    return false;
  }
  if (options.scenario == "keyframes" &&
      !ReadKeyframeFile(m.keyframes_path, Model::kNumJoints, manipulation::kMaxKeyframes, &frames_, error)) {
    return false;
  }
  palm_link_ = {robot.FindLink("l_palm"), robot.FindLink("r_palm")};
  hand_link_ = robot.FindLink(m.hand == 0 ? "l_hand" : "r_hand");
  if (palm_link_[0] < 0 || palm_link_[1] < 0 || hand_link_ < 0) {
    *error = "the manipulation scenarios need links l_palm, r_palm, l_hand and r_hand";
    return false;
  }
  (void)ik::MakeDefaultCapsulePairs(0.0, &pairs_);
  if (options.scenario == "wall_press") {
    world->AddStaticBox(Vec3(m.wall_x_m + 0.5 * kWallThickness_m, 0.0, 0.8), Mat3::Identity(),
                        Vec3(kWallThickness_m, 2.0, 1.6));
  }
  return true;
}

void ManipulationScenario::Command(controller::Controller* c, double t_s, double t_sim_s) {
  manipulation::ManipulationBehaviour& b = c->manipulation();
  if (!b.started() || c->mode() != controller::ControllerMode::kBalance) return;
  const ManipulationOptions& m = options_.manipulation;
  const double t_cmd = c->stats().handover_t_s + m.start_after_s;
  if (t_s < t_cmd) return;
  const int hand = m.hand;
  const ik::IkOutput& ik = b.ik_output();
  if (!stats_.commanded) {
    stats_.commanded = true;
    stats_.command_t_s = t_sim_s;
    Status s = Status::kOk;
    if (options_.scenario == "reach") {
      const Mat3 rot = m.have_target_rpy ? FromRpy(m.target_rpy_rad) : ik.hand_rot[static_cast<std::size_t>(hand)];
      stats_.goal_m = m.target_m;
      s = b.MoveHand(hand, m.target_m, rot, m.have_target_rpy, m.move_time_s, t_s);
    } else if (options_.scenario == "keyframes") {
      static manipulation::JointConfig frames[manipulation::kMaxKeyframes];
      for (std::size_t i = 0; i < frames_.size(); ++i) {
        for (int j = 0; j < Model::kNumJoints; ++j) frames[i][j] = frames_[i][static_cast<std::size_t>(j)];
      }
      int bad = -1;
      s = b.PlayKeyframes(frames, static_cast<int>(frames_.size()), t_s, &bad);
      if (Ok(s)) {
        stats_.keyframes = static_cast<int>(frames_.size());
        stats_.keyframe_duration_s = b.keyframes().total_duration();
      } else if (bad >= 0) {
        std::fprintf(stderr, "sim: key frame %d of %s rejected (%s: a joint outside its URDF limits)\n", bad + 1,
                     m.keyframes_path.c_str(), StatusName(s));
      }
    } else if (options_.scenario == "wall_press") {
      // Approach: the palm at shoulder height in front of the wall, the hand's own side.
      stats_.goal_m = Vec3(m.wall_x_m - kApproachGap_m, hand == 0 ? 0.25 : -0.25, 1.2);
      s = b.MoveHand(hand, stats_.goal_m, ik.hand_rot[static_cast<std::size_t>(hand)], false, m.move_time_s, t_s);
      approach_sent_ = true;
    }
    if (!Ok(s)) std::fprintf(stderr, "sim: the %s command was refused: %s\n", options_.scenario.c_str(), StatusName(s));
  }
  if (options_.scenario == "wall_press" && approach_sent_ && !press_sent_ && b.mode() == manipulation::ManipulationMode::kHold) {
    if (approach_done_t_s_ < 0.0) approach_done_t_s_ = t_s;
    if (t_s >= approach_done_t_s_ + 0.5) {
      press_sent_ = true;
      const Status s = b.PressHand(hand, Vec3(-1.0, 0.0, 0.0), m.force_N, t_s);
      if (!Ok(s)) std::fprintf(stderr, "sim: the press command was refused: %s\n", StatusName(s));
    }
  }
  while (next_nudge_ < m.nudges.size() && t_sim_s >= m.nudges[next_nudge_].t_s) {
    (void)b.NudgeHand(hand, m.nudges[next_nudge_].delta_m, Vec3::Zero(), t_s);
    stats_.goal_m += m.nudges[next_nudge_].delta_m;
    ++next_nudge_;
  }
}

void ManipulationScenario::Observe(const OdeWorld& world, const Vec<Model::kNq>& q_true, const controller::Controller& c,
                                   double t_s, double duration_s) {
  for (int h = 0; h < 2; ++h) palm_[static_cast<std::size_t>(h)] = world.LinkPose(palm_link_[static_cast<std::size_t>(h)]).translation();
  const manipulation::ManipulationBehaviour& b = c.manipulation();
  if (!b.started()) {
    FillLogValues(c);
    return;
  }
  // Self-collision on the plant's configuration (the firmware's capsule model).
  (void)dyn_.ComputeKinematics(q_true);
  pair_plant_ = 1e9;
  for (const ik::CapsulePair& p : pairs_) {
    ik::WorldCapsule a, cb;
    (void)ik::CapsuleInWorld(dyn_, p.capsule_a, &a);
    (void)ik::CapsuleInWorld(dyn_, p.capsule_b, &cb);
    const double d = ik::CapsuleDistance(a, cb).distance_m;
    if (d < pair_plant_) pair_plant_ = d;
    if (d < stats_.min_pair_distance_plant_m) {
      stats_.min_pair_distance_plant_m = d;
      stats_.min_pair_plant = std::string(Model::kCapsules[static_cast<std::size_t>(p.capsule_a)].name) + "-" +
                              Model::kCapsules[static_cast<std::size_t>(p.capsule_b)].name;
    }
  }
  const ik::IkOutput& ik = b.ik_output();
  pair_ik_ = ik.min_pair_distance_m;
  stats_.min_pair_distance_ik_m = std::fmin(stats_.min_pair_distance_ik_m, pair_ik_);
  const manipulation::ManipulationStatus& ms = b.status();
  if (ms.fall.status == Status::kOk) stats_.min_ccp_distance_m = std::fmin(stats_.min_ccp_distance_m, ms.fall.ccp_distance_m);
  if (ms.frozen && !stats_.fall_prevention_triggered) {
    stats_.fall_prevention_triggered = true;
    stats_.fall_prevention_t_s = t_s;  // simulation time of the tick that froze
  }
  stats_.refused_commands = ms.refused_commands;
  if (ms.ik_status != Status::kOk && ms.ik_status != Status::kNotReady) ++stats_.ik_failure_ticks;
  const int hand = options_.manipulation.hand;
  stats_.final_hand_error_m = (palm_[static_cast<std::size_t>(hand)] - stats_.goal_m).norm();
  stats_.final_ik_hand_error_m = (ik.hand_pos_m[static_cast<std::size_t>(hand)] - stats_.goal_m).norm();
  stats_.final_ik_shortfall_m = ms.hand_ik_error_m[static_cast<std::size_t>(hand)];
  if (options_.scenario == "keyframes" && !frames_.empty()) {
    double e = 0.0;
    for (int j = 0; j < Model::kNumJoints; ++j) e = std::fmax(e, std::fabs(q_true(7 + j) - frames_.back()[static_cast<std::size_t>(j)]));
    stats_.keyframe_final_joint_error_rad = e;
  }
  // Normal force of the wall on the hand (ground truth): the contact force's -x component.
  press_N_ = -world.LinkContactWrench(hand_link_).force_world.x();
  if (options_.scenario == "wall_press" && press_sent_ && t_s >= duration_s - 2.0) {
    if (stats_.press_samples == 0) stats_.press_min_N = stats_.press_max_N = press_N_;
    ++stats_.press_samples;
    press_sum_ += press_N_;
    stats_.press_mean_N = press_sum_ / stats_.press_samples;
    stats_.press_min_N = std::fmin(stats_.press_min_N, press_N_);
    stats_.press_max_N = std::fmax(stats_.press_max_N, press_N_);
  }
  FillLogValues(c);
}

namespace {
const char* const kColumns[] = {"l_hand_x", "l_hand_y", "l_hand_z", "r_hand_x", "r_hand_y", "r_hand_z", "ik_target_x",
                                "ik_target_y", "ik_target_z", "ik_hand_x", "ik_hand_y", "ik_hand_z", "manip_mode",
                                "ik_status", "pair_dist_plant", "pair_dist_ik", "ccp_x", "ccp_y", "ccp_dist", "frozen",
                                "press_force", "press_force_servo", "press_depth", "keyframe_segment"};
}  // namespace

void ManipulationScenario::AppendColumns(std::vector<std::string>* c) const {
  for (const char* n : kColumns) c->push_back(n);
}

void ManipulationScenario::PutColumns(std::vector<double>* row, std::size_t* k) const {
  for (double v : log_values_) (*row)[(*k)++] = v;
}

void ManipulationScenario::FillLogValues(const controller::Controller& c) {
  const manipulation::ManipulationBehaviour& b = c.manipulation();
  const manipulation::ManipulationStatus& ms = b.status();
  const std::size_t h = static_cast<std::size_t>(options_.manipulation.hand);
  const ik::IkOutput& ik = b.ik_output();
  const double v[] = {palm_[0].x(), palm_[0].y(), palm_[0].z(), palm_[1].x(), palm_[1].y(), palm_[1].z(),
                      ms.hand_target_pos_m[h].x(), ms.hand_target_pos_m[h].y(), ms.hand_target_pos_m[h].z(),
                      ik.hand_pos_m[h].x(), ik.hand_pos_m[h].y(), ik.hand_pos_m[h].z(),
                      static_cast<double>(static_cast<int>(ms.mode)), static_cast<double>(static_cast<int>(ms.ik_status)),
                      pair_plant_, pair_ik_, ms.fall.corrected_capture_point_m.x(), ms.fall.corrected_capture_point_m.y(),
                      ms.fall.ccp_distance_m, ms.frozen ? 1.0 : 0.0, press_N_, ms.press_force_N, ms.press_depth_m,
                      static_cast<double>(ms.keyframe_segment)};
  static_assert(sizeof(v) / sizeof(v[0]) == sizeof(kColumns) / sizeof(kColumns[0]), "one value per column");
  for (std::size_t i = 0; i < log_values_.size(); ++i) log_values_[i] = v[i];
}

std::string ManipulationScenario::Summary() const {
  const ManipulationRunStats& s = stats_;
  std::string out;
  if (!s.commanded) return "  manipulation: no command was issued (whole-body control did not start)\n";
  if (options_.scenario == "reach" || options_.scenario == "wall_press") {
    out += Fmt("  manipulation: goal (%.3f, %.3f, %.3f) m", s.goal_m.x(), s.goal_m.y(), s.goal_m.z()) +
           Fmt(", final hand error %.1f mm (IK %.1f mm)\n", 1e3 * s.final_hand_error_m, 1e3 * s.final_ik_hand_error_m);
    if (options_.scenario == "reach") {
      out += s.final_ik_shortfall_m > kWorkspaceTolerance_m
                 ? Fmt("  workspace: OUTSIDE the reachable workspace: the IK stops %.1f mm short of its target (joint "
                       "limits, self-collision or the CoM support limit)\n",
                       1e3 * s.final_ik_shortfall_m)
                 : Fmt("  workspace: reachable (the IK is within %.1f mm of its target)\n", 1e3 * s.final_ik_shortfall_m);
    }
  }
  if (options_.scenario == "keyframes") {
    out += Fmt("  manipulation: %.0f key frames in %.2f s (momentum bound), final joint error %.4f rad\n", s.keyframes,
               s.keyframe_duration_s, s.keyframe_final_joint_error_rad);
  }
  if (options_.scenario == "wall_press") {
    out += s.press_samples > 0
               ? Fmt("  wall press: target %.1f N, last 2 s: mean %.1f N, min %.1f, max %.1f N\n",
                     options_.manipulation.force_N, s.press_mean_N, s.press_min_N, s.press_max_N)
               : std::string("  wall press: the press did not start\n");
  }
  out += Fmt("  self-collision: smallest checked pair distance %.1f mm (plant), %.1f mm (IK state)", 1e3 * s.min_pair_distance_plant_m,
             1e3 * s.min_pair_distance_ik_m) +
         " [" + s.min_pair_plant + "]\n";
  if (s.fall_prevention_triggered) {
    out += Fmt("  fall prevention: TRIGGERED at t = %.3f s (frozen; %.0f commands refused), smallest CCP margin %.1f mm\n",
               s.fall_prevention_t_s, s.refused_commands, 1e3 * s.min_ccp_distance_m);
  } else {
    out += std::string("  fall prevention: ") + (options_.manipulation.fall_prevention ? "not triggered" : "off") +
           Fmt(", smallest CCP margin %.1f mm\n", 1e3 * s.min_ccp_distance_m);
  }
  if (s.ik_failure_ticks > 0) out += Fmt("  IK: %.0f ticks with a failed QP\n", static_cast<double>(s.ik_failure_ticks));
  return out;
}

}  // namespace fw::sim
