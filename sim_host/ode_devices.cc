// ode_devices.cc: the ODE joint, IMU link and foot wrench behind the simulated devices.
#include "sim_host/ode_devices.h"

#include <cmath>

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

bool OdeDevices::Build(const drivers::Wiring& wiring, const RobotDescription& robot,
                       const SimOptions& options, OdeWorld* world, int imu_link,
                       const std::array<int, hal::kNumFeet>& sole_links, std::string* error) {
  set_ = std::make_unique<devices::DeviceSet>(wiring.buses.size());
  joints_.clear();
  imu_.reset();
  feet_.clear();
  devices::SensorNoise noise = devices::SensorNoise{}.Scaled(options.sensor_noise);
  const auto& gb = options.model_error.imu_gyro_bias_radps;
  noise.gyro_bias_offset_radps = Vec3(gb[0], gb[1], gb[2]);
  for (std::size_t d = 0; d < wiring.devices.size(); ++d) {
    const drivers::DeviceWiring& dw = wiring.devices[d];
    const drivers::BusConfig& bus = wiring.buses[dw.bus];
    const std::uint64_t device_seed = options.seed * 0x100000001B3ull + d + 1;
    const std::uint64_t fault_seed = device_seed ^ 0xFA017ull;  // the wire faults' own generator
    const devices::SensorConfig sensor{dw, bus, noise, device_seed, fault_seed};
    std::string why;
    if (dw.kind == drivers::DeviceKind::kActuator) {
      const int j = robot.FindJoint(dw.name);
      if (j < 0) continue;  // wired but not in this robot
      const JointDesc& jd = robot.joints()[j];
      devices::MitActuatorConfig ac;
      ac.wiring = dw;
      ac.bus = bus;
      ac.reply_id = wiring.reply_id;
      ac.effort_limit_Nm = std::isfinite(jd.effort) ? jd.effort : dw.ranges.tau_max_Nm;
      ac.implicit_law = options.actuator_law == "implicit";
      ac.latency_ticks = options.latency_ticks;
      ac.encoder_bits = options.encoder_bits;
      ac.fault_seed = fault_seed;
      for (const JointTorqueOffset& o : options.model_error.command_offsets) {
        if (o.joint == dw.name) ac.command_offset_Nm += o.tau_Nm;
      }
      for (const JointTorqueOffset& o : options.model_error.sensor_offsets) {
        if (o.joint == dw.name) ac.sensor_offset_Nm += o.tau_Nm;
      }
      JointFriction friction;
      friction.coulomb_Nm = options.coulomb_Nm >= 0 ? options.coulomb_Nm : jd.friction;
      friction.viscous_Nms = options.viscous_Nms >= 0 ? options.viscous_Nms : jd.damping;
      joints_.emplace_back(world, j, friction);
      why = set_->AddActuator(ac, &joints_.back());
    } else if (dw.kind == drivers::DeviceKind::kImu && !imu_) {
      imu_ = std::make_unique<OdeImuSource>(world, imu_link, options.gravity_mps2);
      why = set_->AddImu(sensor, imu_.get());
    } else if (dw.kind == drivers::DeviceKind::kFootFt) {
      feet_.emplace_back(world, sole_links[dw.foot]);
      why = set_->AddFootFt(sensor, &feet_.back());
    }
    if (!why.empty()) {
      *error = "devices: " + why;
      return false;
    }
  }
  return true;
}

int OdeDevices::ActuatorOfJoint(int joint) const {
  for (std::size_t a = 0; a < joints_.size(); ++a) {
    if (joints_[a].joint() == joint) return static_cast<int>(a);
  }
  return -1;
}

Vec3 OdeDevices::TrueFootForceWorld(int sole_link) const {
  for (const OdeFootWrench& f : feet_) {
    if (f.sole_link() == sole_link) return f.true_force_world_N();
  }
  return Vec3::Zero();
}

}  // namespace fw::sim
