// ik_cases.cc: open-loop IK steps for fw-timing --ik.
#include "tools/timing/ik_cases.h"

#include "firmware/behaviour/standing_posture.h"
#include "firmware/ik/inverse_kinematics.h"
#include "firmware/probe/tick_probe.h"

namespace fw::timing {
namespace {

ik::InverseKinematicsQp g_ik;  // about 0.2 MB

Vec3 FramePos(const RobotDynamics& d, int f) {
  Mat3 r;
  Vec3 p;
  IgnoreStatus(d.FramePlacement(f, &r, &p), "frames come from the IK's validated parameters");
  return p;
}

// The IK reset to the standing posture and the targets of case c.
Status Setup(int c, ik::IkTargets* t) {
  behaviour::HoldPostureConfig hold;
  Status s = behaviour::MakeStandingHoldConfig(&hold);
  if (!Ok(s)) return s;
  ik::ConfigVec q = model::NeutralConfiguration<RobotModel>();
  for (int j = 0; j < ik::kNumJoints; ++j) q(7 + j) = hold.q_nominal_rad[static_cast<std::size_t>(j)];
  q(2) = 0.9;
  s = g_ik.Reset(q);
  if (!Ok(s)) return s;
  const RobotDynamics& d = g_ik.dynamics();
  const ik::IkParams& p = g_ik.params();
  *t = ik::IkTargets{};
  t->com_pos_m = d.CoM();
  Vec3 pos;
  IgnoreStatus(d.FramePlacement(p.pelvis_frame, &t->pelvis_rot, &pos), "validated frame");
  IgnoreStatus(d.FramePlacement(p.torso_frame, &t->torso_rot, &pos), "validated frame");
  t->joint_q_ref_rad = q.tail<ik::kNumJoints>();
  for (int h = 0; h < 2; ++h) {
    IgnoreStatus(d.FramePlacement(p.hand_frames[static_cast<std::size_t>(h)], &t->hand[static_cast<std::size_t>(h)].rot, &pos),
                 "validated frame");
  }
  const Vec3 lh = FramePos(d, p.hand_frames[0]), rh = FramePos(d, p.hand_frames[1]);
  if (c == 0) {
    t->hand[0].active = t->hand[1].active = true;
    t->hand[0].pos_m = lh + Vec3(0.35, -0.1, 0.3);
    t->hand[1].pos_m = rh + Vec3(0.35, 0.1, 0.3);
  } else if (c == 1) {
    t->hand[1].active = true;
    t->hand[1].track_orientation = false;
    t->hand[1].pos_m = FramePos(d, p.torso_frame) + Vec3(-0.05, 0.1, 0.3);
  } else {
    t->hand[1].active = true;
    t->hand[1].track_orientation = false;
    t->hand[1].pos_m = rh + Vec3(1.2, -0.6, 0.3);
  }
  return Status::kOk;
}

}  // namespace

int RunIkCases(const probe::Probe& probe, CaseHooks* hooks, int calls) {
  ik::IkParams params;
  if (!Ok(ik::MakeDefaultIkParams(&params)) || !Ok(g_ik.Configure(params))) return 1;
  const int n = calls > 0 && calls < kIkCaseTicks ? calls : kIkCaseTicks;
  const ik::IkContactMeasurement contacts;
  ik::IkOutput out;
  int bad = 0;
  std::uint64_t index = 0;
  for (int c = 0; c < 3; ++c) {
    ik::IkTargets t;
    if (!Ok(Setup(c, &t))) return bad + 1;
    for (int k = 0; k < n; ++k) {
      hooks->Before(index);
      Status st;
      {
        const probe::Scope mark(probe, probe::Component::kInverseKinematics);
        st = g_ik.Step(t, contacts, &out);
      }
      probe.Count(probe::Counter::kIkQpIterations, out.qp_iterations);
      hooks->After(index, st);
      ++index;
      if (!Ok(st)) ++bad;
    }
  }
  return bad;
}

}  // namespace fw::timing
