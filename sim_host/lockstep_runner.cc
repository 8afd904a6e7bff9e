// lockstep_runner.cc: the deterministic lockstep simulation: the robot runtime over the ODE
// plant.
#include "sim_host/lockstep_runner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "firmware/behaviour/standing_posture.h"
#include "gen/robot_model.h"
#include "sim_host/terrain.h"

#ifndef FW_SIM_DEFAULT_URDF
#define FW_SIM_DEFAULT_URDF "firmware/robot/atlas_v5.urdf"
#endif
#ifndef FW_SIM_DEFAULT_CONFIG
#define FW_SIM_DEFAULT_CONFIG "firmware/app/config/atlas_v5.conf"
#endif

namespace fw::sim {
namespace {

bool FileExists(const std::string& path) { return std::ifstream(path).good(); }

double Yaw(const Mat3& r) { return std::atan2(r(1, 0), r(0, 0)); }

behaviour::BalanceTask BalanceTaskOf(const std::string& scenario) {
  if (scenario == "shift") return behaviour::BalanceTask::kShiftLeft;
  if (scenario == "squat") return behaviour::BalanceTask::kSquat;
  if (scenario == "one_foot") return behaviour::BalanceTask::kStandOnLeft;
  return behaviour::BalanceTask::kStand;
}

// The controller variant of a run: the scenario's behaviour and the options that tune it (the
// one place the simulation turns options into a controller configuration).
controller::ControllerVariant VariantOf(const SimOptions& o) {
  controller::ControllerVariant v;
  v.task = BalanceTaskOf(o.scenario);
  v.balance_enabled = IsBalanceScenario(o.scenario);
  v.force_compensation = o.force_compensation;
  v.gravity_mps2 = o.gravity_mps2 > 0.0 ? o.gravity_mps2 : 0.0;
  if (IsManipulationScenario(o.scenario)) v.behaviour = controller::BehaviourKind::kManipulate;
  // Walking: the variant of a forward walk at --walk-speed (what a recording stores); the other
  // walking options refine the configuration in WalkScenario::Configure.
  if (o.scenario == "walk") v.walk_speed_mps = std::fmax(0.0, o.walk.speed_mps);
  // Standing: --middle placement steps to recover from pushes the balance cannot absorb in place.
  v.recovery = o.scenario == "stand" && o.walk.middle == "placement";
  return v;
}

}  // namespace

std::string DefaultUrdfPath() {
  const std::string built = FW_SIM_DEFAULT_URDF;
  if (FileExists(built)) return built;
  return "firmware/robot/atlas_v5.urdf";
}

std::string DefaultConfigPath() {
  const std::string built = FW_SIM_DEFAULT_CONFIG;
  if (FileExists(built)) return built;
  return "firmware/app/config/atlas_v5.conf";
}

LockstepRunner::LockstepRunner() = default;
LockstepRunner::~LockstepRunner() = default;

bool LockstepRunner::Init(const SimOptions& options, std::string* error) {
  options_ = options;
  usage_error_ = false;
  const std::string urdf = options.urdf.empty() ? DefaultUrdfPath() : options.urdf;
  if (!RobotDescription::Load(urdf, &robot_, error)) return false;
  for (const MassScale& m : options.mass_scales) {
    if (!robot_.ScaleLinkMass(m.link, m.factor)) {
      const int l = robot_.FindLink(m.link);
      *error = l < 0 ? "--mass-scale: no link '" + m.link + "' in " + urdf
                     : "--mass-scale: link '" + m.link + "' has no mass (a frame): scaling it would change nothing";
      usage_error_ = true;
      return false;
    }
  }

  if (!ApplyModelErrorToPlant(urdf, error)) return false;

  // Joint order: the firmware's (generated model); the plant must have exactly those joints.
  using Model = ::fw::RobotModel;
  joint_names_.clear();
  fw_to_plant_.clear();
  for (int i = 0; i < Model::kNumJoints; ++i) {
    const std::string name = Model::kJoints[static_cast<std::size_t>(i)].name;
    const int j = robot_.FindJoint(name);
    if (j < 0 || !robot_.joints()[j].moving()) {
      *error = urdf + " has no moving joint '" + name + "' that the firmware (" + Model::kRobotName +
               ") was built with; rebuild with ROBOT=" + urdf + " or pass the matching --urdf";
      return false;
    }
    joint_names_.push_back(name);
    fw_to_plant_.push_back(j);
  }
  int moving = 0;
  for (const JointDesc& j : robot_.joints()) moving += j.moving() ? 1 : 0;
  if (moving != Model::kNumJoints) {
    *error = urdf + " has " + std::to_string(moving) + " moving joints, the firmware model " +
             std::to_string(Model::kNumJoints);
    return false;
  }
  joint_name_ptrs_.clear();
  for (const std::string& n : joint_names_) joint_name_ptrs_.push_back(n.c_str());

  // Timing.
  dt_ns_ = static_cast<hal::TimeNs>(std::llround(1e9 / options.rate_Hz));
  dt_s_ = static_cast<double>(dt_ns_) * 1e-9;
  h_s_ = dt_s_ / options.substeps;
  total_ticks_ = std::llround(options.duration_s / dt_s_);
  log_every_ = static_cast<int>(std::max<long long>(1, std::llround(options.rate_Hz / options.log_rate_Hz)));

  // Plant.
  WorldOptions wo;
  wo.dt_s = h_s_;
  wo.gravity_mps2 = options.gravity_mps2;
  wo.iterations = options.ode_iterations;
  wo.sor = options.ode_sor;
  wo.mu = options.mu;
  wo.seed = options.seed;
  wo.min_inertia_kgm2 = options.min_inertia_kgm2;
  wo.exact_solver = options.exact_solver;
  world_ = std::make_unique<OdeWorld>();
  if (!world_->Build(robot_, wo, error)) return false;
  BuildTerrain(options, options.seed, world_.get());

  // Firmware controller, from the scenario's variant (hold posture only, or whole-body control).
  behaviour::HoldPostureConfig hold;
  if (behaviour::MakeStandingHoldConfig(&hold) != Status::kOk) {
    *error = "the standing hold configuration is invalid";
    return false;
  }
  variant_ = VariantOf(options);
  controller_config_ = std::make_unique<controller::ControllerConfig>();
  controller_ = std::make_unique<controller::Controller>();
  Status cs = controller::MakeControllerConfig(variant_, controller_config_.get());
  walk_.reset();
  if (cs == Status::kOk && options.scenario == "walk") {
    walk_ = std::make_unique<WalkScenario>();
    if (!walk_->Init(options.walk, error) || !walk_->Configure(controller_config_.get(), error)) return false;
    // With an operator channel the operator gives the walking commands.
    if (options.operator_link.port != 0) controller_config_->walk_command = walking::MotionCommand{};
  }
  // --middle flywheel (scenarios stand and one_foot; sim_options.cc refuses the others).
  controller_config_->balance.flywheel.enabled = options.scenario != "walk" && options.walk.middle == "flywheel";
  controller_config_->model_error_compensation = options.model_error.compensation;
  controller_config_->model_error_start_s = options.model_error.compensation_start_s;
  controller_config_->delay_compensation = options.delay_comp;
  controller_config_->delay.delay_ticks = options.delay_comp_ticks;
  if (cs == Status::kOk) cs = controller_->Configure(*controller_config_);
  if (cs != Status::kOk) {
    *error = std::string("controller configuration: ") + StatusName(cs);
    return false;
  }
  if (!LoadConfig(error)) return false;
  if (std::fabs(options.rate_Hz - config_->loop.rate_hz) > 1e-9 * config_->loop.rate_hz) {
    *error = "--rate " + std::to_string(options.rate_Hz) + " Hz: the firmware runs at the --config loop rate, " +
             std::to_string(config_->loop.rate_hz) + " Hz (use --substeps for a finer physics step)";
    usage_error_ = true;
    return false;
  }

  if (!FindSoles(urdf, error)) return false;
  PlaceRobot(hold);
  manipulation_.reset();
  if (IsManipulationScenario(options.scenario)) {
    manipulation_ = std::make_unique<ManipulationScenario>();
    if (!manipulation_->Init(options, robot_, world_.get(), error)) return false;
    // Two settings of the simulation only (a manipulation run is not recordable, so no replay
    // needs them from the variant): --fall-prevention, and the estimator's world frame made the
    // simulation's by starting it at the soles' true midpoint (it otherwise starts at 0, 2.5 cm
    // behind, since the sole frames sit 4 cm ahead of the ankles): targets are world coordinates.
    controller_config_->manipulation.fall_prevention_enabled = options.manipulation.fall_prevention;
    Vec2 mid = Vec2::Zero();
    for (int f = 0; f < 2; ++f) mid += 0.5 * world_->LinkPose(sole_link_[static_cast<std::size_t>(f)]).translation().head<2>();
    controller_config_->estimator.initial_soles_xy_m = mid;
    const Status ms = controller_->Configure(*controller_config_);
    if (ms != Status::kOk) {
      *error = std::string("controller configuration: ") + StatusName(ms);
      return false;
    }
  }
  if (walk_) {
    walk_->SetWorldOffset(0.5 * (world_->LinkPose(sole_link_[0]).translation().head<2>() +
                                 world_->LinkPose(sole_link_[1]).translation().head<2>()));
  }
  if (!BuildDevices(error)) return false;
  if (!faults_.Init(options.faults, config_->wiring(), &devices(), network_.get(), error)) {
    usage_error_ = true;
    return false;
  }
  push_links_.clear();
  for (const PushSpec& p : options.pushes) {
    push_links_.push_back(robot_.FindLink(p.body));
    if (push_links_.back() < 0) {
      *error = "--push: no link '" + p.body + "' in " + urdf;
      usage_error_ = true;
      return false;
    }
  }

  // Stats and log.
  tick_ = 0;
  stats_ = RunStats{};
  stats_.num_buses = config_->num_buses;
  stats_.pelvis_z_start_m = world_->LinkPose(pelvis_link_).translation().z();
  stats_.pelvis_z_min_m = stats_.pelvis_z_max_m = stats_.pelvis_z_final_m = stats_.pelvis_z_start_m;
  stats_.pelvis_xy_start_m = stats_.pelvis_xy_final_m = world_->LinkPose(pelvis_link_).translation().head<2>();
  if (!options.log_path.empty()) {
    if (!log_.Open(options.log_path, LogColumns(), options.log_precision, error)) return false;
    row_.assign(log_.num_columns(), 0.0);
    LogRow();
  }
  if (!options.record_path.empty() && !OpenRecording(error)) return false;
  return true;
}

// --mass-add on the plant's links; --torque-offset / --torque-sensor-offset name moving joints
// (the devices apply them, ode_devices.cc).
bool LockstepRunner::ApplyModelErrorToPlant(const std::string& urdf, std::string* error) {
  const ModelErrorOptions& me = options_.model_error;
  for (const LinkMassAdd& m : me.mass_adds) {
    const int l = robot_.FindLink(m.link);
    const double mass = l < 0 ? 0.0 : robot_.links()[static_cast<std::size_t>(l)].mass_kg;
    if (l < 0 || !(mass > 0.0) || !(mass + m.mass_kg > 1e-3) ||
        !robot_.ScaleLinkMass(m.link, (mass + m.mass_kg) / mass)) {
      *error = l < 0 ? "--mass-add: no link '" + m.link + "' in " + urdf
                     : "--mass-add " + m.link + "=" + std::to_string(m.mass_kg) + ": link '" + m.link + "' has " +
                           std::to_string(mass) + " kg; the result must keep at least 1 g (and a frame has no mass)";
      usage_error_ = true;
      return false;
    }
  }
  for (const auto* list : {&me.command_offsets, &me.sensor_offsets}) {
    for (const JointTorqueOffset& o : *list) {
      const int j = robot_.FindJoint(o.joint);
      if (j < 0 || !robot_.joints()[static_cast<std::size_t>(j)].moving()) {
        *error = std::string(list == &me.command_offsets ? "--torque-offset" : "--torque-sensor-offset") +
                 ": no moving joint '" + o.joint + "' in " + urdf;
        usage_error_ = true;
        return false;
      }
    }
  }
  return true;
}

bool LockstepRunner::LoadConfig(std::string* error) {
  const std::string path = options_.config_path.empty() ? DefaultConfigPath() : options_.config_path;
  config_ = std::make_unique<app::RobotConfig>();
  app::ConfigError e;
  if (app::LoadRobotConfigFile(path.c_str(), config_.get(), &e) != Status::kOk) {
    *error = "--config " + path + (e.line > 0 ? ":" + std::to_string(e.line) : std::string()) + ": " + e.message.data();
    return false;
  }
  if (app::CheckConfigCoversJoints(*config_, joint_name_ptrs_, &e) != Status::kOk) {
    *error = "--config " + path + ": " + e.message.data();
    return false;
  }
  return ApplyOperatorOptions(options_.operator_link, &config_->operator_link, error);
}

bool LockstepRunner::FindSoles(const std::string& urdf, std::string* error) {
  pelvis_link_ = robot_.root_link();
  for (std::size_t l = 0; l < robot_.links().size(); ++l) {
    const std::string& n = robot_.links()[l].name;
    if (!n.ends_with("_sole")) continue;
    if (n.starts_with("l_") || n.starts_with("left")) sole_link_[hal::kLeftFoot] = static_cast<int>(l);
    if (n.starts_with("r_") || n.starts_with("right")) sole_link_[hal::kRightFoot] = static_cast<int>(l);
  }
  if (sole_link_[0] < 0 || sole_link_[1] < 0) {
    *error = urdf + ": needs left and right sole frames (links named l_sole / r_sole)";
    return false;
  }
  return true;
}

// Nominal posture, soles on z = 0.
void LockstepRunner::PlaceRobot(const behaviour::HoldPostureConfig& hold) {
  std::vector<double> q0(robot_.joints().size(), 0.0);
  for (std::size_t i = 0; i < joint_names_.size(); ++i) q0[fw_to_plant_[i]] = hold.q_nominal_rad[i];
  std::vector<Iso3> poses;
  robot_.LinkPoses(Iso3::Identity(), q0, &poses);
  double z_min = std::numeric_limits<double>::infinity();
  for (std::size_t l = 0; l < robot_.links().size(); ++l) {
    if (robot_.links()[l].name.find("_sole") != std::string::npos) z_min = std::min(z_min, poses[l].translation().z());
  }
  Iso3 base = Iso3::Identity();
  base.translation() = Vec3(0.0, 0.0, -z_min);
  world_->SetRobotState(base, q0);
}

// Buses, the robot runtime with its drivers, and the devices on the wire.
bool LockstepRunner::BuildDevices(std::string* error) {
  const drivers::Wiring wiring = config_->wiring();
  network_ = std::make_unique<hal::sim::SimCanNetwork>(wiring.buses.size(), &clock_);
  std::vector<hal::CanBus*> ports;
  for (std::size_t b = 0; b < wiring.buses.size(); ++b) {
    if (network_->SetBitRates(static_cast<hal::BusId>(b), wiring.buses[b].rates) != Status::kOk) {
      *error = std::string("bus ") + wiring.buses[b].name + ": invalid bit rates";
      return false;
    }
    ports.push_back(network_->Port(static_cast<hal::BusId>(b), hal::sim::Side::kController));
  }
  runtime_ = std::make_unique<app::RobotRuntime>();
  const Status rs = runtime_->Init(*config_, joint_name_ptrs_, ports, &clock_, nullptr, controller_.get(),
                                   app::RuntimeOptions{});
  if (rs != Status::kOk) {
    *error = std::string("robot runtime: ") + StatusName(rs) + " (every joint needs an actuator in the --config file)";
    return false;
  }
  runtime_->set_observer(this);
  operator_.reset();
  if (config_->operator_link.enabled) {
    operator_ = std::make_unique<app::OperatorStack>(controller_.get());
    char why[320];
    if (app::SetUpOperatorChannel(config_->operator_link, config_->loop.rate_hz, operator_.get(), why, sizeof why) !=
        Status::kOk) {
      *error = why;
      return false;
    }
    runtime_->set_operator(&operator_->channel);
  }
  device_ports_.clear();
  for (std::size_t b = 0; b < wiring.buses.size(); ++b) {
    device_ports_.push_back(network_->Port(static_cast<hal::BusId>(b), hal::sim::Side::kDevices));
  }
  if (!devices_.Build(wiring, robot_, options_, world_.get(), pelvis_link_, sole_link_, error)) return false;
  actuator_of_fw_joint_.assign(fw_to_plant_.size(), -1);
  for (std::size_t i = 0; i < fw_to_plant_.size(); ++i) actuator_of_fw_joint_[i] = devices_.ActuatorOfJoint(fw_to_plant_[i]);
  return true;
}

bool LockstepRunner::OpenRecording(std::string* error) {
  app::TickFileHeader h;
  h.contents = app::kTickHasSensors | app::kTickHasCommands;
  h.num_joints = static_cast<std::uint32_t>(joint_names_.size());
  h.period_ns = dt_ns_;
  std::snprintf(h.source.data(), h.source.size(), "sim %s seed %llu", options_.scenario.c_str(),
                static_cast<unsigned long long>(options_.seed));
  // The controller variant as configured in Init, so that a replay configures it the same way.
  if (walk_ && !walk_->PlainForwardWalk()) {
    *error = options_.record_path +
             ": a walk recording replays --walk-speed V (>= 0) alone; other walking options are not in the recording header";
    return false;
  }
  if (options_.model_error.compensation) {
    *error = options_.record_path + ": --model-error-comp is not in the recording header (a replay would run without it)";
    return false;
  }
  if (options_.delay_comp) {
    *error = options_.record_path + ": --delay-comp is not in the recording header (a replay would run without it)";
    return false;
  }
  if (!controller::FormatControllerVariant(variant_, h.controller.data(), h.controller.size())) {
    *error = options_.record_path + ": the controller variant does not fit the recording header (--gravity with fewer digits)";
    return false;
  }
  recorder_ = std::make_unique<app::TickWriter>();
  record_ = std::make_unique<app::TickRecord>();
  if (recorder_->Open(options_.record_path.c_str(), h) != Status::kOk) {
    *error = "--record: cannot write " + options_.record_path;
    return false;
  }
  return true;
}

std::vector<std::string> LockstepRunner::LogColumns() const {
  std::vector<std::string> c = {"t",     "base_x", "base_y",  "base_z",  "base_qw", "base_qx", "base_qy",
                                "base_qz", "com_x", "com_y",  "com_z",   "cop_x",   "cop_y"};
  for (const char* foot : {"l_foot", "r_foot"}) {
    for (const char* axis : {"_fx", "_fy", "_fz"}) c.push_back(std::string(foot) + axis);
  }
  for (const char* sole : {"l_sole", "r_sole"}) {
    for (const char* axis : {"_x", "_y", "_z", "_yaw"}) c.push_back(std::string(sole) + axis);
  }
  c.push_back("fw_phase");
  c.push_back("stale_joints");
  for (const std::string& j : joint_names_) c.push_back("q_" + j);
  for (const std::string& j : joint_names_) c.push_back("qd_" + j);
  for (const std::string& j : joint_names_) c.push_back("tau_" + j);
  AppendControllerColumns(&c);
  if (options_.model_error.compensation) {
    for (const char* n : {"me_healthy", "me_fx", "me_fy", "me_fz", "me_mx", "me_my", "me_mz", "me_applied_fz", "me_r_fz"}) c.push_back(n);
    for (const std::string& j : joint_names_) c.push_back("me_" + j);
  }
  if (manipulation_) manipulation_->AppendColumns(&c);
  if (walk_) {
    for (const std::string& n : WalkScenario::LogColumns()) c.push_back(n);
  }
  return c;
}

// Whole-body controller columns (mode, QP status and iterations, failures so far, CoM target
// and estimate in the estimator's world frame, support factors, ID normal forces and CoPs).
void LockstepRunner::AppendControllerColumns(std::vector<std::string>* c) const {
  for (const char* n : {"wbc_mode", "qp_status", "qp_iterations", "qp_failures", "fallbacks", "com_ref_x", "com_ref_y",
                        "com_ref_z", "com_est_x", "com_est_y", "com_est_z", "support_l", "support_r", "fz_id_l",
                        "fz_id_r", "cop_id_lx", "cop_id_ly", "cop_id_rx", "cop_id_ry", "f_comp_x", "f_comp_y", "xerr_x", "xerr_y", "cop_meas_x",
                        "cop_meas_y"}) {
    c->push_back(n);
  }
}

void LockstepRunner::PutControllerColumns(std::size_t* k) {
  const controller::Controller& ctl = *controller_;
  const wbc::IdOutput& id = ctl.id_output();
  const controller::ControllerStats& cs = ctl.stats();
  const bool wbc = ctl.mode() == controller::ControllerMode::kHandover || ctl.mode() == controller::ControllerMode::kBalance;
  const Vec3 com_est = ctl.dynamics().CoM();
  const double vals[] = {static_cast<double>(static_cast<int>(ctl.mode())),
                         static_cast<double>(static_cast<int>(id.status)),
                         static_cast<double>(id.qp_iterations),
                         static_cast<double>(cs.qp_failure_ticks),
                         static_cast<double>(cs.fallbacks),
                         ctl.targets().com_pos_m.x(),
                         ctl.targets().com_pos_m.y(),
                         ctl.targets().com_pos_m.z(),
                         wbc ? com_est.x() : 0.0,
                         wbc ? com_est.y() : 0.0,
                         wbc ? com_est.z() : 0.0,
                         id.support[0],
                         id.support[1],
                         id.wrench_sole[0](2),
                         id.wrench_sole[1](2),
                         id.cop_sole_m[0].x(),
                         id.cop_sole_m[0].y(),
                         id.cop_sole_m[1].x(),
                         id.cop_sole_m[1].y(),
                         ctl.applied_force_N().x(),
                         ctl.applied_force_N().y(),
                         ctl.estimate().com_offset.offset_world_m.x(),
                         ctl.estimate().com_offset.offset_world_m.y(),
                         ctl.estimate().com_offset.cop_world_m.x(),
                         ctl.estimate().com_offset.cop_world_m.y()};
  for (double v : vals) row_[(*k)++] = v;
}

// The Eq. 6.4 estimate (thesis Fig. 6.3 (g)): health, the base rows in world axes (force N,
// moment N m; the model's base rows are in pelvis axes), the z force applied, this tick's raw z
// residual, and every joint's entry (N m).
void LockstepRunner::PutModelErrorColumns(std::size_t* k) {
  const controller::Controller& ctl = *controller_;
  const estimation::ModelErrorForceEstimator& me = ctl.model_error();
  const Mat3& r = ctl.estimate().base_rot_world;
  const Vec3 f = r * me.tau_err().head<3>(), m = r * me.tau_err().segment<3>(3);
  const double vals[] = {me.healthy() ? 1.0 : 0.0, f.x(), f.y(), f.z(), m.x(), m.y(), m.z(),
                         (r * ctl.applied_h_offset().head<3>()).z(), (r * me.residual().head<3>()).z()};
  for (double v : vals) row_[(*k)++] = v;
  for (int j = 0; j < RobotModel::kNumJoints; ++j) row_[(*k)++] = me.tau_err()[6 + j];
}

void LockstepRunner::ApplyPushes(double t_s, double h) {
  for (std::size_t i = 0; i < options_.pushes.size(); ++i) {
    const PushSpec& p = options_.pushes[i];
    // Tested at the middle of the step, so a push aligned with the step grid covers exactly
    // dur / h steps.
    if (t_s + 0.5 * h >= p.t_s && t_s + 0.5 * h < p.t_s + p.dur_s) {
      world_->AddLinkForce(push_links_[i], p.force_N);
      stats_.push_impulse_Ns += p.force_N * h;
    }
  }
}

void LockstepRunner::Tick() {
  if (finished()) return;
  FirmwareStep();
  PlantStep();
}

void LockstepRunner::FirmwareStep() {
  IgnoreStatus(runtime_->Work(), "fails only before a successful Init");
  const hal::SensorFrame& sensors = runtime_->sensors();
  for (std::size_t i = 0; i < sensors.num_joints; ++i) stats_.stale_joint_samples += sensors.joints[i].freshness.stale;
}

void LockstepRunner::PlantStep() {
  if (finished()) return;
  if (runtime_->Wait() != Status::kOk) ++stats_.clock_errors;
  // The operator's commands between cycles, stamped with the next cycle's controller time.
  if (manipulation_ && runtime_->stats().started) {
    manipulation_->Command(controller_.get(), next_controller_time_s(), time_s());
  }
}

// The controller's inputs and outputs of every cycle since the start-up gate opened (when the
// runtime Reset the controller): what a replay through the controller alone reproduces.
void LockstepRunner::AfterController(std::uint64_t cycle, hal::TimeNs t_ns, const hal::SensorFrame& sensors,
                                     Status status, const hal::CommandFrame& command) {
  controller_t_ns_ = t_ns;
  if (!recorder_ || !runtime_->stats().started) return;
  record_->tick = cycle;
  record_->t_ns = t_ns;
  record_->sensors = sensors;
  record_->status = status;
  record_->commands = command;
  if (recorder_->Write(*record_) != Status::kOk) ++stats_.record_errors;
}

// One plant tick (the runtime's sleep until the next cycle): the devices take the frames sent
// in this cycle, physics runs, the clock advances, the devices answer.
void LockstepRunner::StepTick() {
  // 1. The --fault windows at the time of this tick (before anything moves on the wire).
  faults_.Update(static_cast<double>(tick_) * dt_s_);
  // 2. Devices take their command frames.
  devices().ReceiveFrom(device_ports_);
  devices().BeginTick();

  // 3. Physics substeps.
  for (int s = 0; s < options_.substeps; ++s) {
    const double t_sub = static_cast<double>(tick_ * options_.substeps + s) * h_s_;
    devices().BeforeStep(h_s_);
    ApplyPushes(t_sub, h_s_);
    world_->Step();
    devices().AfterStep();
  }

  // 4. Physics time has advanced: clock to t + dt, then replies and sensor frames.
  clock_.Advance(dt_ns_);
  ++tick_;
  devices().SendTo(clock_.Now(), dt_s_, device_ports_);

  UpdateStats();
  if (manipulation_) manipulation_->Observe(*world_, TrueConfiguration(), *controller_, time_s(), duration_s());
  if (walk_) walk_->AfterTick(*controller_, *world_, pelvis_link_, sole_link_.data(), time_s());
  if (log_.is_open() && tick_ % log_every_ == 0) LogRow();
}

Vec<RobotModel::kNq> LockstepRunner::TrueConfiguration() const {
  Vec<RobotModel::kNq> q;
  const Iso3 base = world_->LinkPose(pelvis_link_);
  Quat quat(base.linear());
  quat.normalize();
  q.head<3>() = base.translation();
  q(3) = quat.w();
  q(4) = quat.x();
  q(5) = quat.y();
  q(6) = quat.z();
  for (std::size_t i = 0; i < fw_to_plant_.size(); ++i) q(7 + static_cast<int>(i)) = world_->JointPosition(fw_to_plant_[i]);
  return q;
}

void LockstepRunner::UpdateStats() {
  ++stats_.ticks;
  const Iso3 pelvis = world_->LinkPose(pelvis_link_);
  const double z = pelvis.translation().z();
  stats_.pelvis_z_final_m = z;
  stats_.pelvis_xy_final_m = pelvis.translation().head<2>();
  stats_.pelvis_tilt_final_rad = std::acos(std::clamp(pelvis.linear()(2, 2), -1.0, 1.0));
  stats_.max_pelvis_tilt_rad = std::max(stats_.max_pelvis_tilt_rad, stats_.pelvis_tilt_final_rad);
  stats_.pelvis_z_min_m = std::min(stats_.pelvis_z_min_m, z);
  stats_.pelvis_z_max_m = std::max(stats_.pelvis_z_max_m, z);
  stats_.max_pelvis_dev_m = std::max(stats_.max_pelvis_dev_m, std::abs(z - stats_.pelvis_z_start_m));
  bool hit = false;
  for (std::size_t i = 0; i < fw_to_plant_.size(); ++i) {
    const JointDesc& j = robot_.joints()[fw_to_plant_[i]];
    const double q = world_->JointPosition(fw_to_plant_[i]);
    if (q < j.lower + kLimitMargin_rad || q > j.upper - kLimitMargin_rad) {
      if (stats_.first_limit_t_s < 0) {
        stats_.first_limit_t_s = time_s();
        stats_.first_limit_joint = j.name;
      }
      hit = true;
    }
  }
  stats_.limit_hit_ticks += hit ? 1 : 0;
  const double elapsed = time_s();
  for (std::size_t b = 0; b < stats_.num_buses; ++b) {
    stats_.bus_load[b] = static_cast<double>(network_->busy_ns(static_cast<hal::BusId>(b))) * 1e-9 / elapsed;
  }
}

void LockstepRunner::LogRow() {
  std::size_t k = 0;
  auto put = [&](double v) { row_[k++] = v; };
  const Iso3 base = world_->LinkPose(pelvis_link_);
  Quat q(base.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  put(time_s());
  put(base.translation().x());
  put(base.translation().y());
  put(base.translation().z());
  put(q.w());
  put(q.x());
  put(q.y());
  put(q.z());
  const Vec3 com = world_->CenterOfMass();
  put(com.x());
  put(com.y());
  put(com.z());
  Vec2 cop;
  double fz = 0.0;
  const bool have_cop = world_->CenterOfPressure(&cop, &fz);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  put(have_cop ? cop.x() : nan);
  put(have_cop ? cop.y() : nan);
  for (std::size_t foot = 0; foot < hal::kNumFeet; ++foot) {
    const Vec3 f = devices_.TrueFootForceWorld(sole_link_[foot]);
    put(f.x());
    put(f.y());
    put(f.z());
  }
  for (std::size_t foot = 0; foot < hal::kNumFeet; ++foot) {
    const Iso3 sole = world_->LinkPose(sole_link_[foot]);
    put(sole.translation().x());
    put(sole.translation().y());
    put(sole.translation().z());
    put(Yaw(sole.linear()));
  }
  put(static_cast<double>(static_cast<int>(controller_->hold().phase())));
  double stale = 0;
  const hal::SensorFrame& sensors = runtime_->sensors();
  for (std::size_t i = 0; i < sensors.num_joints; ++i) stale += sensors.joints[i].freshness.stale ? 1 : 0;
  put(stale);
  for (int j : fw_to_plant_) put(world_->JointPosition(j));
  for (int j : fw_to_plant_) put(world_->JointVelocity(j));
  for (int a : actuator_of_fw_joint_) put(a >= 0 ? devices().actuators()[static_cast<std::size_t>(a)].applied_torque_Nm() : 0.0);
  PutControllerColumns(&k);
  if (options_.model_error.compensation) PutModelErrorColumns(&k);
  if (manipulation_) manipulation_->PutColumns(&row_, &k);
  if (walk_) WalkScenario::PutLogValues(*controller_, &row_, &k);
  log_.Row(row_);
}

bool LockstepRunner::Finish(std::string* error) {
  if (!log_.Close()) {
    *error = "writing the log " + options_.log_path + " failed";
    return false;
  }
  if (recorder_ && (recorder_->Close() != Status::kOk || stats_.record_errors > 0)) {
    *error = "writing the recording " + options_.record_path + " failed";
    return false;
  }
  return true;
}

}  // namespace fw::sim
