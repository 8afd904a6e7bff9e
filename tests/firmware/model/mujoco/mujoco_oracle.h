// mujoco_oracle.h: MuJoCo 2.2 loaded from the same URDF, with its conventions mapped onto ours.
//
// MuJoCo: qpos = [pos, quat w x y z, joints in its tree order], qvel = [world-frame linear
// velocity of the base origin, BASE-frame angular velocity, joints]; Jacobians map qvel.
// Ours: v = [base-frame linear velocity, base-frame angular velocity, joints in model order].
// So qvel = T v with T = diag(R, 1, P) (P: joint permutation), and d/dt qvel = T a + Tdot v with
// Tdot v = [R (w x v_lin); 0; 0]. Hence M = T^T M_mj T, h = T^T (h_mj + M_mj Tdot v),
// tau = T^T rne_mj(qacc = T a + Tdot v), J = J_mj T.
//
// MuJoCo diagonalises each URDF inertia at load time with an iterative eigen solver that is only
// accurate to about 1e-11 kg*m^2 (relative errors up to 1e-6 on small off-diagonal terms), which
// alone would limit the agreement of M, h and energies to ~1e-10. The oracle therefore replaces
// body_inertia/body_iquat by an accurate decomposition of the same URDF numbers (Eigen's
// self-adjoint solver, read with urdfdom); everything else is MuJoCo's own computation.
// LoadedInertiaError() reports how far MuJoCo's own decomposition was from the URDF.
#pragma once

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include "firmware/core/types.h"

namespace model_test {

using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using VecX = Eigen::VectorXd;

// The URDF text MuJoCo needs: a <mujoco> compiler element (unless present) and a floating joint
// from a "world" link to the base (MuJoCo 2.2 only puts free joints on top-level bodies).
inline std::string MujocoUrdf(const std::string& urdf, const std::string& base) {
  std::string text = urdf;
  const std::size_t robot = text.find("<robot");
  const std::size_t open_end = text.find('>', robot);
  if (robot == std::string::npos || open_end == std::string::npos) throw std::runtime_error("no <robot>");
  std::string insert =
      "\n<link name=\"world\"/>\n<joint name=\"mujoco_floating_base\" type=\"floating\">"
      "<parent link=\"world\"/><child link=\"" + base + "\"/></joint>\n";
  if (text.find("<mujoco>") == std::string::npos) {
    insert += "<mujoco><compiler discardvisual=\"true\" fusestatic=\"false\" inertiafromgeom=\"false\"/></mujoco>\n";
  }
  text.insert(open_end + 1, insert);
  return text;
}

class MujocoOracle {
 public:
  // Loads `urdf_path` (base link `base`); joint_names in our model order.
  MujocoOracle(const std::string& urdf_path, const std::string& base, const std::string& tmp_path,
               const std::vector<std::string>& joint_names) {
    std::ifstream in(urdf_path);
    if (!in) throw std::runtime_error("cannot read " + urdf_path);
    std::stringstream s;
    s << in.rdbuf();
    {
      std::ofstream out(tmp_path);
      out << MujocoUrdf(s.str(), base);
    }
    char err[1000] = "";
    m_ = mj_loadXML(tmp_path.c_str(), nullptr, err, sizeof(err));
    if (m_ == nullptr) throw std::runtime_error(std::string("mj_loadXML: ") + err);
    d_ = mj_makeData(m_);
    nv_ = m_->nv;
    for (const std::string& name : joint_names) {
      const int id = mj_name2id(m_, mjOBJ_JOINT, name.c_str());
      if (id < 0) throw std::runtime_error("MuJoCo has no joint " + name);
      qpos_adr_.push_back(m_->jnt_qposadr[id]);
      dof_adr_.push_back(m_->jnt_dofadr[id]);
    }
    base_body_ = mj_name2id(m_, mjOBJ_BODY, base.c_str());
    ReplaceInertias(s.str());
    gravity_z_ = m_->opt.gravity[2];
    m_->opt.enableflags |= mjENBL_ENERGY;  // mj_energyPos/Vel compute only with this flag
  }
  ~MujocoOracle() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  MujocoOracle(const MujocoOracle&) = delete;
  MujocoOracle& operator=(const MujocoOracle&) = delete;

  const mjModel* model() const { return m_; }
  // Largest |I_mujoco - I_urdf| (kg*m^2, body frame) before ReplaceInertias.
  double LoadedInertiaError() const { return loaded_inertia_error_; }
  const mjData* data() const { return d_; }
  int nv() const { return nv_; }
  int Body(const std::string& name) const { return mj_name2id(m_, mjOBJ_BODY, name.c_str()); }

  // Sets (q, v) in our conventions and runs MuJoCo's position and velocity stages.
  template <class Q, class V>
  void Set(const Q& q, const V& v) {
    for (int i = 0; i < 7; ++i) d_->qpos[i] = q(i);
    for (std::size_t j = 0; j < qpos_adr_.size(); ++j) d_->qpos[qpos_adr_[j]] = q(7 + static_cast<int>(j));
    const Eigen::Quaterniond quat(q(3), q(4), q(5), q(6));
    rot_ = quat.normalized().toRotationMatrix();
    t_ = MatX::Zero(nv_, nv_);
    t_.block<3, 3>(0, 0) = rot_;
    t_.block<3, 3>(3, 3).setIdentity();
    for (std::size_t j = 0; j < dof_adr_.size(); ++j) t_(dof_adr_[j], 6 + static_cast<int>(j)) = 1.0;
    VecX vv = v;
    const VecX qvel = t_ * vv;
    for (int i = 0; i < nv_; ++i) d_->qvel[i] = qvel(i);
    tdot_v_ = VecX::Zero(nv_);
    const fw::Vec3 vl = v.template head<3>(), w = v.template segment<3>(3);
    tdot_v_.head<3>() = rot_ * w.cross(vl);
    m_->opt.gravity[2] = gravity_z_;
    mj_fwdPosition(m_, d_);
    mj_fwdVelocity(m_, d_);
  }

  MatX M() const {
    MatX full(nv_, nv_);
    mj_fullM(m_, full.data(), d_->qM);
    return t_.transpose() * full * t_;
  }
  VecX h() const {
    MatX full(nv_, nv_);
    mj_fullM(m_, full.data(), d_->qM);
    const VecX bias = Eigen::Map<const VecX>(d_->qfrc_bias, nv_);
    return t_.transpose() * (bias + full * tdot_v_);
  }
  // RNEA for our acceleration a (after Set).
  template <class A>
  VecX InverseDynamics(const A& a) {
    VecX aa = a;
    const VecX qacc = t_ * aa + tdot_v_;
    for (int i = 0; i < nv_; ++i) d_->qacc[i] = qacc(i);
    VecX out(nv_);
    mj_rne(m_, d_, 1, out.data());
    return t_.transpose() * out;
  }
  fw::Vec3 CoM() const { return fw::Vec3(d_->subtree_com[3 * base_body_], d_->subtree_com[3 * base_body_ + 1],
                                         d_->subtree_com[3 * base_body_ + 2]); }
  MatX CoMJacobian() const {
    MatX jacp(3, nv_);
    mj_jacSubtreeCom(m_, d_, jacp.data(), base_body_);
    return jacp * t_;
  }
  double Mass() const { return mj_getTotalmass(m_); }
  fw::Vec3 BodyPos(int body) const { return fw::Vec3(d_->xpos[3 * body], d_->xpos[3 * body + 1], d_->xpos[3 * body + 2]); }
  fw::Mat3 BodyRot(int body) const {
    fw::Mat3 r;
    for (int i = 0; i < 9; ++i) r(i / 3, i % 3) = d_->xmat[9 * body + i];
    return r;
  }
  // [linear; angular] Jacobian of the body frame origin, world axes, mapped to our v.
  MatX BodyJacobian(int body) const {
    MatX jacp(3, nv_), jacr(3, nv_);
    mj_jac(m_, d_, jacp.data(), jacr.data(), d_->xpos + 3 * body, body);
    MatX j(6, nv_);
    j << jacp, jacr;
    return j * t_;
  }
  // Jdot v of the body frame origin at our a = 0 (qacc = Tdot v), gravity off: [linear; angular].
  fw::Vec6 BodyJdotV(int body) {
    for (int i = 0; i < nv_; ++i) d_->qacc[i] = tdot_v_(i);
    m_->opt.gravity[2] = 0.0;
    mj_rnePostConstraint(m_, d_);
    m_->opt.gravity[2] = gravity_z_;
    mjtNum res[6];
    mj_objectAcceleration(m_, d_, mjOBJ_XBODY, body, res, 0);
    fw::Vec6 out;
    out << res[3], res[4], res[5], res[0], res[1], res[2];
    return out;
  }
  // [P; L about the CoM] summed over MuJoCo's bodies from their own CoM velocities and inertias.
  fw::Vec6 CentroidalMomentum() const {
    fw::Vec6 out = fw::Vec6::Zero();
    const fw::Vec3 com = CoM();
    for (int b = 1; b < m_->nbody; ++b) {
      mjtNum vel[6];
      mj_objectVelocity(m_, d_, mjOBJ_BODY, b, vel, 0);  // [w; v at the body CoM], world axes
      const fw::Vec3 w(vel[0], vel[1], vel[2]), vc(vel[3], vel[4], vel[5]);
      fw::Mat3 ri;
      for (int i = 0; i < 9; ++i) ri(i / 3, i % 3) = d_->ximat[9 * b + i];
      const fw::Vec3 diag(m_->body_inertia[3 * b], m_->body_inertia[3 * b + 1], m_->body_inertia[3 * b + 2]);
      const fw::Vec3 c(d_->xipos[3 * b], d_->xipos[3 * b + 1], d_->xipos[3 * b + 2]);
      const double mass = m_->body_mass[b];
      out.head<3>() += mass * vc;
      out.tail<3>() += (c - com).cross(mass * vc) + ri * diag.asDiagonal() * ri.transpose() * w;
    }
    return out;
  }
  double KineticEnergy() {
    mj_energyVel(m_, d_);
    return d_->energy[1];
  }
  double PotentialEnergy() {
    mj_energyPos(m_, d_);
    return d_->energy[0];
  }

 private:
  static Eigen::Matrix3d FromPrincipal(const mjtNum* diag, const mjtNum* quat) {
    const Eigen::Quaterniond qq(quat[0], quat[1], quat[2], quat[3]);
    const Eigen::Matrix3d r = qq.normalized().toRotationMatrix();
    return r * Eigen::Vector3d(diag[0], diag[1], diag[2]).asDiagonal() * r.transpose();
  }
  void ReplaceInertias(const std::string& urdf_text) {
    const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(urdf_text);
    if (!urdf_model) throw std::runtime_error("urdfdom could not parse the URDF");
    for (int b = 1; b < m_->nbody; ++b) {
      const urdf::LinkConstSharedPtr link = urdf_model->getLink(mj_id2name(m_, mjOBJ_BODY, b));
      if (!link || !link->inertial || link->inertial->mass == 0.0) continue;
      const urdf::Inertial& in = *link->inertial;
      Eigen::Matrix3d i_com;
      i_com << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const auto& r = in.origin.rotation;
      const Eigen::Matrix3d rot = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
      const Eigen::Matrix3d i_body = rot * i_com * rot.transpose();  // body axes, about the CoM
      const Eigen::Matrix3d loaded = FromPrincipal(m_->body_inertia + 3 * b, m_->body_iquat + 4 * b);
      loaded_inertia_error_ = std::max(loaded_inertia_error_, (loaded - i_body).cwiseAbs().maxCoeff());
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(i_body);
      Eigen::Matrix3d axes = eig.eigenvectors();
      if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
      const Eigen::Quaterniond iq(axes);
      for (int i = 0; i < 3; ++i) m_->body_inertia[3 * b + i] = eig.eigenvalues()(i);
      m_->body_iquat[4 * b + 0] = iq.w();
      m_->body_iquat[4 * b + 1] = iq.x();
      m_->body_iquat[4 * b + 2] = iq.y();
      m_->body_iquat[4 * b + 3] = iq.z();
    }
  }

  double loaded_inertia_error_ = 0.0;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  int nv_ = 0;
  int base_body_ = 0;
  double gravity_z_ = 0.0;
  std::vector<int> qpos_adr_, dof_adr_;
  fw::Mat3 rot_ = fw::Mat3::Identity();
  MatX t_;
  VecX tdot_v_;
};

}  // namespace model_test
