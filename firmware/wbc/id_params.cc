// id_params.cc: default parameters of the inverse dynamics QP from the generated robot model.
#include "firmware/robot/robot_constants.h"
#include "firmware/wbc/id_params.h"

#include <cmath>
#include <limits>
#include <string_view>

namespace fw::wbc {
namespace {

using Model = RobotModel;

bool FinitePositive(double x) { return std::isfinite(x) && x > 0.0; }
bool FiniteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }
template <class V>
bool NonNegative(const V& v) {
  return v.allFinite() && (v.array() >= 0.0).all();
}

// Sole frame pose in its body frame.
void FramePose(int frame, Mat3* rot, Vec3* pos) {
  const model::FrameInfo& f = Model::kFrames[static_cast<std::size_t>(frame)];
  *rot = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(f.rot);
  *pos = Vec3(f.pos_m[0], f.pos_m[1], f.pos_m[2]);
}

}  // namespace

Status MakeDefaultIdParams(IdParams* params, double cop_margin_m) {
  IdParams p;
  if (!FiniteNonNegative(cop_margin_m)) return Status::kInvalidInput;
  const std::string_view names[kNumContacts] = {"l_sole", "r_sole"};
  for (int c = 0; c < kNumContacts; ++c) {
    int sole = -1;
    for (const model::SoleInfo& s : Model::kSoles) {
      if (names[c] == Model::kFrames[static_cast<std::size_t>(s.frame)].name) {
        sole = static_cast<int>(&s - Model::kSoles.data());
      }
    }
    if (sole < 0) return Status::kNotFound;
    const model::SoleInfo& info = Model::kSoles[static_cast<std::size_t>(sole)];
    if (info.num_contacts < 1) return Status::kNotFound;
    Mat3 rs;
    Vec3 ps;
    FramePose(info.frame, &rs, &ps);
    ContactParams& cp = p.contacts[static_cast<std::size_t>(c)];
    cp.frame = info.frame;
    cp.x_min_m = cp.y_min_m = std::numeric_limits<double>::infinity();
    cp.x_max_m = cp.y_max_m = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < info.num_contacts; ++k) {
      const int cf = Model::kContactFrames[static_cast<std::size_t>(info.first_contact + k)];
      if (Model::kFrames[static_cast<std::size_t>(cf)].body != Model::kFrames[static_cast<std::size_t>(info.frame)].body) {
        return Status::kInvalidInput;
      }
      Mat3 rc;
      Vec3 pc;
      FramePose(cf, &rc, &pc);
      const Vec3 local = rs.transpose() * (pc - ps);  // contact point in the sole frame
      cp.x_min_m = std::fmin(cp.x_min_m, local.x());
      cp.x_max_m = std::fmax(cp.x_max_m, local.x());
      cp.y_min_m = std::fmin(cp.y_min_m, local.y());
      cp.y_max_m = std::fmax(cp.y_max_m, local.y());
    }
    cp.x_min_m += cop_margin_m;
    cp.x_max_m -= cop_margin_m;
    cp.y_min_m += cop_margin_m;
    cp.y_max_m -= cop_margin_m;
    if (!(cp.x_min_m < cp.x_max_m) || !(cp.y_min_m < cp.y_max_m)) return Status::kInvalidInput;
  }
  p.pelvis_frame = 0;
  p.torso_frame = model::FindFrame<Model>("utorso");
  p.fz_max_N = 2.0 * Model::kTotalMass_kg * robot::kGravity_mps2;
  for (int j = 0; j < kNumJoints; ++j) {
    const double e = Model::kJoints[static_cast<std::size_t>(j)].effort_limit;
    p.tau_max_Nm[j] = e > 0.0 ? e : std::numeric_limits<double>::infinity();
  }
  *params = p;
  return Status::kOk;
}

Status ValidateIdParams(const IdParams& p) {
  const IdWeights& w = p.weights;
  const double ws[] = {w.qdd, w.com, w.torso, w.pelvis, w.foot, w.stance_foot_factor, w.cop,
                       w.weight_distribution, w.reg_force, w.reg_torque, w.d_force, w.d_torque,
                       w.value_function, w.angular_momentum, w.unloaded_contact, w.floor_qdd, w.floor_wrench};
  for (double x : ws) {
    if (!FiniteNonNegative(x)) return Status::kInvalidInput;
  }
  if (!(w.floor_qdd > 0.0) || !(w.floor_wrench > 0.0)) return Status::kInvalidInput;
  const IdGains& g = p.gains;
  if (!NonNegative(g.torso_kp) || !NonNegative(g.torso_kd) || !NonNegative(g.pelvis_kp) ||
      !NonNegative(g.pelvis_kd) || !NonNegative(g.swing_kp_lin) || !NonNegative(g.swing_kd_lin) ||
      !NonNegative(g.swing_kp_ang) || !NonNegative(g.swing_kd_ang) || !NonNegative(g.com_kp) ||
      !NonNegative(g.com_kd) || !FiniteNonNegative(g.joint_kp) || !FiniteNonNegative(g.joint_kd) ||
      !FiniteNonNegative(g.angular_momentum_kd)) {
    return Status::kInvalidInput;
  }
  for (const ContactParams& c : p.contacts) {
    if (c.frame < 0 || c.frame >= Model::kNumFrames) return Status::kInvalidInput;
    if (!std::isfinite(c.x_min_m) || !std::isfinite(c.x_max_m) || !std::isfinite(c.y_min_m) ||
        !std::isfinite(c.y_max_m) || !(c.x_min_m < c.x_max_m) || !(c.y_min_m < c.y_max_m)) {
      return Status::kInvalidInput;
    }
  }
  if (p.pelvis_frame < 0 || p.pelvis_frame >= Model::kNumFrames || p.torso_frame >= Model::kNumFrames ||
      p.torso_frame < -1) {
    return Status::kInvalidInput;
  }
  if (!FinitePositive(p.mu) || !FinitePositive(p.fz_max_N) || !FinitePositive(p.dt_s) ||
      !FinitePositive(p.contact_blend_tau_s) || p.max_qp_iterations < 1) {
    return Status::kInvalidInput;
  }
  for (int j = 0; j < kNumJoints; ++j) {
    if (std::isnan(p.tau_max_Nm[j]) || !(p.tau_max_Nm[j] > 0.0)) return Status::kInvalidInput;
  }
  return Status::kOk;
}

}  // namespace fw::wbc
