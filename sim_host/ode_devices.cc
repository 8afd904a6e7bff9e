// ode_devices.cc: the ODE joint, IMU link and foot wrench behind the simulated devices.
#include "sim_host/ode_devices.h"

namespace fw::sim {
namespace {

double Clamp(double x, double limit) { return x > limit ? limit : (x < -limit ? -limit : x); }

}  // namespace

OdeJoint::OdeJoint(OdeWorld* world, int joint, const JointFriction& friction)
    : world_(world), joint_(joint), friction_(friction) {
  if (friction.coulomb_Nm > 0.0) world_->SetJointFriction(joint_, friction.coulomb_Nm);
}

void OdeJoint::AddFriction(double tau_Nm) {
  const double friction = -friction_.viscous_Nms * world_->JointVelocity(joint_);
  if (tau_Nm != 0.0 || friction != 0.0) world_->AddJointEffort(joint_, tau_Nm + friction);
}

void OdeJoint::DriveImplicit(double v_target_radps, double gain_Nms, double max_Nm) {
  implicit_ = true;
  v_target_radps_ = v_target_radps;
  gain_Nms_ = gain_Nms;
  max_Nm_ = max_Nm;
  world_->SetJointMotor(joint_, v_target_radps, gain_Nms, max_Nm);
  AddFriction(0.0);
}

void OdeJoint::DriveTorque(double tau_Nm) {
  implicit_ = false;
  tau_Nm_ = tau_Nm;
  world_->SetJointMotor(joint_, 0.0, 0.0, 0.0);
  AddFriction(tau_Nm);
}

double OdeJoint::applied_torque_Nm() const {
  return implicit_ ? Clamp(gain_Nms_ * (v_target_radps_ - world_->JointVelocity(joint_)), max_Nm_)
                   : tau_Nm_;
}

devices::ImuTruth OdeImuSource::Sample(double tick_dt_s) {
  const Iso3 pose = world_->LinkPose(link_);
  const Mat3 r = pose.linear();
  const Vec3 v = world_->LinkOriginVelocity(link_);
  const Vec3 a_world = (v - v_prev_) / tick_dt_s;
  devices::ImuTruth t;
  t.orientation = Quat(r);
  t.gyro_radps = r.transpose() * world_->LinkAngularVelocity(link_);
  t.specific_force_mps2 = r.transpose() * (a_world + Vec3(0, 0, gravity_mps2_));
  return t;
}

void OdeFootWrench::BeginTick() {
  force_sum_.setZero();
  torque_sum_.setZero();
  steps_ = 0;
}

void OdeFootWrench::AfterStep() {
  const ContactWrench w = world_->LinkContactWrench(sole_link_);
  force_sum_ += w.force_world;
  torque_sum_ += w.torque_world_origin;
  ++steps_;
}

devices::SoleWrench OdeFootWrench::Sample() {
  const Iso3 sole = world_->LinkPose(sole_link_);
  const double n = steps_ > 0 ? static_cast<double>(steps_) : 1.0;
  const Vec3 f = force_sum_ / n;
  const Vec3 tau_origin = torque_sum_ / n;
  const Vec3 tau_sole = tau_origin - sole.translation().cross(f);  // about the sole origin
  force_world_ = f;
  wrench_.force_N = sole.linear().transpose() * f;
  wrench_.torque_Nm = sole.linear().transpose() * tau_sole;
  return wrench_;
}

}  // namespace fw::sim
