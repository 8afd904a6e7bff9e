// robot_runtime.cc: the robot-side loop.
#include "firmware/app/robot_runtime.h"

namespace fw::app {

const char* StartupStateName(StartupState state) {
  switch (state) {
    case StartupState::kWaitingForActuators: return "waiting_for_actuators";
    case StartupState::kRunning: return "running";
    case StartupState::kRefused: return "refused";
  }
  return "unknown";
}

Status RobotRuntime::Init(const RobotConfig& config, std::span<const char* const> joint_names,
                          std::span<hal::CanBus* const> buses, hal::Clock* clock, ActivityWaiter* waiter,
                          controller::Controller* controller, const RuntimeOptions& options) {
  ready_ = false;
  if (clock == nullptr || controller == nullptr || (options.free_run && waiter == nullptr)) {
    return Status::kInvalidInput;
  }
  if (buses.size() != config.num_buses || joint_names.size() > hal::kMaxJoints) return Status::kInvalidInput;
  config_ = &config;
  clock_ = clock;
  waiter_ = waiter;
  controller_ = controller;
  options_ = options;
  num_buses_ = buses.size();
  num_joints_ = joint_names.size();
  for (std::size_t b = 0; b < num_buses_; ++b) {
    if (buses[b] == nullptr) return Status::kInvalidInput;
    staging_[b] = StagingBus{};
    staging_[b].Attach(buses[b]);
    staged_ptrs_[b] = &staging_[b];
  }
  SafetyConfig safety;
  safety.num_joints = static_cast<std::uint16_t>(num_joints_);
  safety.stale_limit_cycles = config.loop.stale_limit_cycles;
  for (std::size_t i = 0; i < num_joints_; ++i) {
    const int d = config.FindActuator(joint_names[i]);
    if (d < 0) return Status::kNotFound;
    joint_bus_[i] = config.devices[static_cast<std::size_t>(d)].bus;
    joint_can_id_[i] = config.devices[static_cast<std::size_t>(d)].can_id;
    safety.damping_kd_Nms_per_rad[i] = config.damping_kd[static_cast<std::size_t>(d)];
  }
  if (safety_.Configure(safety) != Status::kOk) return Status::kInvalidInput;
  const Status io = io_.Init(config.wiring(), std::span<hal::CanBus* const>(staged_ptrs_.data(), num_buses_),
                                     joint_names);
  if (io == Status::kNotFound) return Status::kNotFound;
  if (io != Status::kOk) return Status::kInvalidInput;
  period_ns_ = static_cast<hal::TimeNs>(1e9 / config.loop.rate_hz + 0.5);
  state_ = StartupState::kWaitingForActuators;
  sensors_ = hal::SensorFrame{};
  cmd_ = hal::CommandFrame{};
  stats_ = RuntimeStats{};
  bus_states_ = {};
  stale_since_ = {};
  cycle_ = 0;
  t0_ns_ = clock_->Now();
  last_start_ns_ = t0_ns_;
  schedule_.Start(t0_ns_, period_ns_);
  controller_->Reset();
  ready_ = true;
  return Status::kOk;
}

void RobotRuntime::SetExpectations() {
  const std::uint16_t limit = config_->loop.stale_limit_cycles;
  std::array<ReplyExpectation, hal::kMaxBuses> e{};
  for (std::size_t b = 0; b < num_buses_; ++b) e[b].reply_id = config_->reply_id;
  // An actuator or sensor already given up on (stale beyond the limit), or on a bus that is
  // off, is not waited for: a dead device must not slow every later cycle to the deadline.
  for (std::size_t i = 0; i < num_joints_; ++i) {
    const hal::BusId b = joint_bus_[i];
    if (bus_states_[b] == hal::BusState::kBusOff) continue;
    if (sensors_.joints[i].freshness.missed_cycles > limit) continue;
    e[b].ExpectActuator(static_cast<std::uint8_t>(joint_can_id_[i]));
  }
  for (std::size_t k = 0; k < config_->num_devices; ++k) {
    const drivers::DeviceWiring& d = config_->devices[k];
    if (d.kind == drivers::DeviceKind::kActuator || bus_states_[d.bus] == hal::BusState::kBusOff) continue;
    const hal::Freshness& f = d.kind == drivers::DeviceKind::kImu ? sensors_.imu.freshness
                                                                   : sensors_.foot_wrench[d.foot].freshness;
    if (f.valid && f.missed_cycles > limit) continue;
    ReplyExpectation& x = e[d.bus];
    if (x.num_sensor_ids < x.sensor_ids.size()) x.sensor_ids[x.num_sensor_ids++] = d.can_id;
  }
  for (std::size_t b = 0; b < num_buses_; ++b) staging_[b].set_expectation(e[b]);
}

void RobotRuntime::WaitForReplies() {
  const hal::TimeNs deadline = clock_->Now() + config_->loop.reply_deadline_ns;
  std::uint32_t ready = ~0u;  // first round: look at every bus
  for (std::size_t round = 0; round <= kMaxWaitRounds; ++round) {
    bool complete = true;
    for (std::size_t b = 0; b < num_buses_; ++b) {
      if ((ready >> b) & 1u) staging_[b].Pull();
      complete = complete && staging_[b].Complete();
    }
    if (complete) return;
    if (round == kMaxWaitRounds) break;
    ready = waiter_->WaitActivity(deadline);
    if (ready == 0 && clock_->Now() >= deadline) break;
  }
  ++stats_.reply_timeouts;
}

void RobotRuntime::Settle(hal::TimeNs quiet_ns) {
  if (!ready_ || waiter_ == nullptr) return;
  for (std::size_t round = 0; round < kMaxWaitRounds; ++round) {
    std::size_t pulled = 0;
    for (std::size_t b = 0; b < num_buses_; ++b) pulled += staging_[b].Pull();
    if (pulled == 0 && round > 0) {
      const hal::TimeNs deadline = clock_->Now() + quiet_ns;
      waiter_->WaitActivity(deadline);
      std::size_t more = 0;
      for (std::size_t b = 0; b < num_buses_; ++b) more += staging_[b].Pull();
      if (more == 0) return;
    }
  }
}

Status RobotRuntime::Cycle() {
  const Status work = Work();
  if (work != Status::kOk) return work;
  return Wait();
}

Status RobotRuntime::Work() {
  if (!ready_) return Status::kNotReady;
  const hal::TimeNs start = clock_->Now();
  if (cycle_ > 0) {
    const hal::TimeNs dt = start - last_start_ns_;
    stats_.sum_cycle_ns += dt;
    if (dt > stats_.max_cycle_ns) stats_.max_cycle_ns = dt;
    if (!options_.free_run) schedule_.Woke(start);
  }
  last_start_ns_ = start;

  // 1. Receive: the drivers drain every bus and close the cycle (freshness).
  if (io_.Receive(start, &sensors_) != Status::kOk) ++stats_.receive_errors;
  for (std::size_t b = 0; b < num_buses_; ++b) {
    bus_states_[b] = staging_[b].Counters().state;
    if (bus_states_[b] == hal::BusState::kBusOff && stats_.first_bus_off_cycle[b] == 0) {
      stats_.first_bus_off_cycle[b] = cycle_;
    }
  }
  if (cycle_ > 0) {
    std::uint64_t missed = 0;
    for (std::size_t i = 0; i < num_joints_; ++i) {
      const hal::Freshness& f = sensors_.joints[i].freshness;
      missed += f.stale ? 1 : 0;
      if (f.stale && f.missed_cycles == 1) stale_since_[i] = cycle_;
    }
    stats_.missed_replies += missed;
    if (options_.fault_free_cycles == 0 || cycle_ < options_.fault_free_cycles) {
      stats_.missed_replies_fault_free += missed;
    }
  }

  // 2. Start-up gate: motors are enabled only once every actuator has answered (fresh).
  const bool tripped_before = safety_.tripped();
  if (state_ == StartupState::kWaitingForActuators && !tripped_before) {
    bool all = num_joints_ > 0;
    for (std::size_t i = 0; i < num_joints_; ++i) {
      const hal::Freshness& f = sensors_.joints[i].freshness;
      all = all && f.valid && !f.stale;
    }
    if (all) {
      state_ = StartupState::kRunning;
      stats_.started = true;
      stats_.start_cycle = cycle_;
      controller_->Reset();
    }
  }

  // 3. Safety, then the controller, then the damping override (same cycle).
  const bool was_tripped = safety_.tripped();
  safety_.Check(sensors_, std::span<const hal::BusState>(bus_states_.data(), num_buses_), cycle_,
                state_ == StartupState::kRunning);
  if (!was_tripped && safety_.trip().reason == TripReason::kStaleActuator) {
    stats_.trip_onset_cycle = stale_since_[static_cast<std::size_t>(safety_.trip().index)];
  }
  const hal::TimeNs t_ns = options_.free_run ? static_cast<hal::TimeNs>(cycle_) * period_ns_ : start - t0_ns_;
  if (operator_ != nullptr) {
    operator_->Poll(cycle_, t_ns, op::RobotSafety{safety_.tripped(), static_cast<std::uint8_t>(safety_.trip().reason),
                                                  static_cast<std::uint8_t>(state_)});
  }
  const Status controller_status = controller_->Step(sensors_, t_ns, &cmd_);
  if (controller_status != Status::kOk) ++stats_.controller_errors;
  if (controller_->mode() == controller::ControllerMode::kStopped && state_ == StartupState::kRunning) {
    safety_.ControllerStopped(static_cast<int>(controller_->stats().stop_reason), cycle_);
  }
  if (observer_ != nullptr) observer_->AfterController(cycle_, t_ns, sensors_, controller_status, cmd_);
  cmd_.num_joints = static_cast<std::uint16_t>(num_joints_);
  if (safety_.tripped() && state_ == StartupState::kWaitingForActuators) state_ = StartupState::kRefused;
  cmd_.motors_enabled = state_ == StartupState::kRunning;
  const bool operator_estop = operator_ != nullptr && operator_->damping_requested();
  if ((safety_.tripped() || operator_estop) && state_ == StartupState::kRunning) {
    safety_.ApplyDamping(&cmd_);
    ++stats_.damping_cycles;
    if (stats_.first_damping_cycle == 0) stats_.first_damping_cycle = cycle_;
  }

  // 4. Send, then wait for the next cycle.
  if (io_.Send(cmd_) != Status::kOk) ++stats_.send_errors;
  const hal::TimeNs work = clock_->Now() - start;
  stats_.sum_work_ns += work;
  if (work > stats_.max_work_ns) stats_.max_work_ns = work;
  // 5. The controller's slower task (a walking replan requested in this cycle) after the send,
  // outside the measured work: its result is used L ticks after the request, so the cycle's
  // commands never wait for it (firmware/controller/controller.h, RunPlannerWork).
  static_cast<void>(controller_->RunPlannerWork());
  ++stats_.cycles;
  ++cycle_;
  return Status::kOk;
}

Status RobotRuntime::Wait() {
  if (!ready_) return Status::kNotReady;
  if (options_.free_run) {
    SetExpectations();
    WaitForReplies();
  } else {
    if (clock_->SleepUntil(schedule_.Finish(clock_->Now())) != Status::kOk) ++stats_.clock_errors;
  }
  return Status::kOk;
}

}  // namespace fw::app
