// robot_runtime_test.cc: the robot loop end to end over the in-memory sim buses with the bench's
// emulated actuators and sensors: start-up sequencing, holding the standing posture, a stale
// actuator and a bus-off driving every actuator into damping within the configured cycles,
// refused start-up, malformed frames, the absolute-time schedule, no allocation per cycle.
#include "firmware/app/robot_runtime.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "firmware/controller/controller.h"
#include "firmware/controller/controller_variant.h"
#include "gen/robot_model.h"
#include "hal/sim/sim_can_network.h"
#include "hal/sim/stepped_clock.h"
#include "tests/support/alloc_counter.h"
#include "tools/vcan_bench/emulator.h"

namespace fw::app {
namespace {

constexpr const char* kConfigPath = "firmware/app/config/atlas_v5.conf";

class SimInjector final : public vcan_bench::ErrorInjector {
 public:
  explicit SimInjector(hal::sim::SimCanNetwork* net) : net_(net) {}
  bool InjectBusOff(hal::BusId bus) override { return net_->SetBusOff(bus, true) == Status::kOk; }
  bool InjectRestarted(hal::BusId bus) override { return net_->SetBusOff(bus, false) == Status::kOk; }

 private:
  hal::sim::SimCanNetwork* net_;
};

// Plays the devices while the loop waits: every wait round lets the emulator answer what is on
// the buses and moves the stepped clock on by 50 us (so reply deadlines pass when nobody
// answers). Allocations the emulator makes (it is a host tool) are tallied separately.
class EmulatorWaiter final : public ActivityWaiter {
 public:
  EmulatorWaiter(vcan_bench::Emulator* emu, hal::sim::SteppedClock* clock) : emu_(emu), clock_(clock) {}
  std::uint32_t WaitActivity(hal::TimeNs deadline_ns) override {
    const std::int64_t before = test_support::TotalAllocations();
    const std::size_t n = emu_->Service();
    own_allocations_ += test_support::TotalAllocations() - before;
    const hal::TimeNs step = 50 * hal::kNsPerUs;
    if (n == 0) fw::IgnoreStatus(clock_->SleepUntil(clock_->Now() + step < deadline_ns ? clock_->Now() + step : deadline_ns), "the emulated clock only steps time");
    ++calls_;
    return n > 0 ? ~0u : 0u;
  }
  std::int64_t own_allocations() const { return own_allocations_; }
  std::uint64_t calls() const { return calls_; }

 private:
  vcan_bench::Emulator* emu_;
  hal::sim::SteppedClock* clock_;
  std::int64_t own_allocations_ = 0;
  std::uint64_t calls_ = 0;
};

// The periodic loop sleeps on this clock; devices answer during the sleep.
class EmulatingClock final : public hal::Clock {
 public:
  EmulatingClock(vcan_bench::Emulator* emu, hal::sim::SteppedClock* clock) : emu_(emu), clock_(clock) {}
  hal::TimeNs Now() const override { return clock_->Now(); }
  Status SleepUntil(hal::TimeNs deadline_ns) override {
    emu_->Service();
    return clock_->SleepUntil(deadline_ns);
  }

 private:
  vcan_bench::Emulator* emu_;
  hal::sim::SteppedClock* clock_;
};

struct Bench {
  explicit Bench(const vcan_bench::FaultPlan& plan = {}, bool free_run = true) {
    ConfigError error;
    ok = LoadRobotConfigFile(kConfigPath, &config, &error) == Status::kOk;
    if (!ok) {
      ADD_FAILURE() << kConfigPath << ":" << error.line << ": " << error.message.data();
      return;
    }
    net = std::make_unique<hal::sim::SimCanNetwork>(config.num_buses, &clock);
    injector = std::make_unique<SimInjector>(net.get());
    std::vector<hal::CanBus*> devices;
    for (std::size_t b = 0; b < config.num_buses; ++b) {
      fw_buses[b] = net->Port(static_cast<hal::BusId>(b), hal::sim::Side::kController);
      devices.push_back(net->Port(static_cast<hal::BusId>(b), hal::sim::Side::kDevices));
    }
    std::string why;
    ok = emulator.Init(config, devices, 1.0 / config.loop.rate_hz, 175.0, plan, injector.get(), &why);
    EXPECT_TRUE(ok) << why;
    for (std::size_t i = 0; i < joints.size(); ++i) joints[i] = RobotModel::kJoints[i].name;
    // The robot's default controller: the hold posture (what fw-robot runs by default).
    ctl = std::make_unique<controller::Controller>();
    controller::ControllerConfig cc;
    EXPECT_EQ(controller::MakeControllerConfig(controller::ControllerVariant{}, &cc), Status::kOk);
    EXPECT_EQ(ctl->Configure(cc), Status::kOk);
    waiter = std::make_unique<EmulatorWaiter>(&emulator, &clock);
    periodic_clock = std::make_unique<EmulatingClock>(&emulator, &clock);
    RuntimeOptions options;
    options.free_run = free_run;
    hal::Clock* c = free_run ? static_cast<hal::Clock*>(&clock) : periodic_clock.get();
    EXPECT_EQ(runtime.Init(config, joints, std::span<hal::CanBus* const>(fw_buses.data(), config.num_buses), c,
                           waiter.get(), ctl.get(), options),
              Status::kOk);
  }
  void Run(std::uint64_t cycles) {
    for (std::uint64_t k = 0; k < cycles; ++k) ASSERT_EQ(runtime.Cycle(), Status::kOk);
  }
  const vcan_bench::EmulatedActuator& Actuator(const char* joint) const {
    for (const auto& a : emulator.actuators()) {
      if (std::string(a.wiring().name) == joint) return a;
    }
    ADD_FAILURE() << "no actuator " << joint;
    return emulator.actuators().front();
  }

  bool ok = false;
  RobotConfig config;
  hal::sim::SteppedClock clock{0};
  std::unique_ptr<hal::sim::SimCanNetwork> net;
  std::unique_ptr<SimInjector> injector;
  std::array<hal::CanBus*, hal::kMaxBuses> fw_buses{};
  vcan_bench::Emulator emulator;
  std::array<const char*, RobotModel::kNumJoints> joints{};
  std::unique_ptr<controller::Controller> ctl;  // about 1 MB: on the heap in tests
  std::unique_ptr<EmulatorWaiter> waiter;
  std::unique_ptr<EmulatingClock> periodic_clock;
  RobotRuntime runtime;
};

TEST(RobotRuntime, MotorsAreEnabledOnlyAfterEveryActuatorAnswered) {
  auto bench = std::make_unique<Bench>();
  ASSERT_TRUE(bench->ok);
  bench->Run(1);  // cycle 0: nothing received yet, exit-motor-mode to everybody
  EXPECT_EQ(bench->runtime.startup_state(), StartupState::kWaitingForActuators);
  EXPECT_FALSE(bench->runtime.last_command().motors_enabled);
  for (const auto& a : bench->emulator.actuators()) {
    EXPECT_EQ(a.last_kind(), drivers::MitFrameKind::kExitMotorMode) << a.wiring().name;
    EXPECT_FALSE(a.motor_on());
  }
  bench->Run(1);  // cycle 1: every actuator answered the exit frame -> enable
  EXPECT_EQ(bench->runtime.startup_state(), StartupState::kRunning);
  EXPECT_EQ(bench->runtime.stats().start_cycle, 1u);
  for (const auto& a : bench->emulator.actuators()) {
    EXPECT_EQ(a.last_kind(), drivers::MitFrameKind::kEnterMotorMode) << a.wiring().name;
  }
  bench->Run(2);  // the drivers saw the enter frames answered: impedance commands now
  for (const auto& a : bench->emulator.actuators()) {
    EXPECT_TRUE(a.motor_on()) << a.wiring().name;
    EXPECT_EQ(a.last_kind(), drivers::MitFrameKind::kCommand) << a.wiring().name;
  }
  EXPECT_EQ(bench->runtime.stats().missed_replies, 0u);
  EXPECT_EQ(bench->runtime.stats().reply_timeouts, 0u);
}

TEST(RobotRuntime, StartUpWaitsWhileAnActuatorIsSilent) {
  auto bench = std::make_unique<Bench>();
  ASSERT_TRUE(bench->ok);
  ASSERT_TRUE(bench->emulator.SetSilenced("r_arm_elx", true));  // silent from power-up
  bench->Run(30);
  EXPECT_EQ(bench->runtime.startup_state(), StartupState::kWaitingForActuators);
  EXPECT_FALSE(bench->runtime.stats().started);
  EXPECT_FALSE(bench->runtime.last_command().motors_enabled);
  for (const auto& a : bench->emulator.actuators()) EXPECT_FALSE(a.motor_on()) << a.wiring().name;
  EXPECT_FALSE(bench->runtime.safety().tripped()) << "stale before start-up is not a trip";
  EXPECT_GE(bench->runtime.stats().reply_timeouts, 5u) << "cycles waited for the silent one";
  // It comes alive: start-up proceeds.
  ASSERT_TRUE(bench->emulator.SetSilenced("r_arm_elx", false));
  bench->Run(3);
  EXPECT_EQ(bench->runtime.startup_state(), StartupState::kRunning);
}

TEST(RobotRuntime, HoldsTheStandingPostureAfterTheRamp) {
  auto bench = std::make_unique<Bench>();
  ASSERT_TRUE(bench->ok);
  bench->Run(1300);  // 1 s ramp (behaviour::MakeStandingHoldConfig) plus 0.3 s at nominal time
  const auto& hold = bench->ctl->config().hold;
  ASSERT_EQ(bench->ctl->hold().phase(), behaviour::HoldPosture::Phase::kHolding);
  for (std::size_t i = 0; i < bench->joints.size(); ++i) {
    const auto& a = bench->Actuator(bench->joints[i]);
    // Steady state of kp (q_d - q) = load: error = load / kp (5 % of peak torque over
    // kp = effort / 0.125 rad: about 6 mrad); 0.02 rad leaves room for the 16-bit position code
    // (0.38 mrad) and the settling after the ramp.
    EXPECT_NEAR(a.q_rad(), hold.q_nominal_rad[i], 0.02) << bench->joints[i];
    EXPECT_NEAR(bench->runtime.sensors().joints[i].q_rad, a.q_rad(), 25.0 / 65535 + 1e-9)
        << bench->joints[i] << ": the drivers report what the actuator measured (one 16-bit code)";
  }
  EXPECT_FALSE(bench->runtime.safety().tripped());
  EXPECT_EQ(bench->runtime.stats().missed_replies, 0u);
}

TEST(RobotRuntime, AStaleActuatorPutsEveryActuatorIntoDampingWithinTheLimit) {
  vcan_bench::FaultPlan plan;
  plan.silence_joint = "l_arm_elx";
  plan.silence_at = 200;
  auto bench = std::make_unique<Bench>(plan);
  ASSERT_TRUE(bench->ok);
  const std::uint64_t limit = bench->config.loop.stale_limit_cycles;
  bench->Run(200 + limit + 1);  // cycles 0 .. 205: the 5th miss at cycle 205, no trip yet
  EXPECT_FALSE(bench->runtime.safety().tripped());
  bench->Run(1);  // cycle 206: the 6th cycle without a reply
  ASSERT_TRUE(bench->runtime.safety().tripped());
  const TripInfo& trip = bench->runtime.safety().trip();
  EXPECT_EQ(trip.reason, TripReason::kStaleActuator);
  EXPECT_STREQ(bench->joints[static_cast<std::size_t>(trip.index)], "l_arm_elx");
  EXPECT_EQ(bench->runtime.stats().trip_onset_cycle, 201u) << "the reply to cycle 200's command never came";
  EXPECT_EQ(trip.cycle, 201 + limit);
  EXPECT_EQ(bench->runtime.stats().first_damping_cycle, trip.cycle) << "damping in the cycle of detection";
  // What the actuators received in that very cycle: zero stiffness, damping, no feed-forward.
  for (std::size_t i = 0; i < bench->joints.size(); ++i) {
    const auto& a = bench->Actuator(bench->joints[i]);
    const int d = bench->config.FindActuator(bench->joints[i]);
    const auto& r = bench->config.devices[static_cast<std::size_t>(d)].ranges;
    EXPECT_EQ(a.last_command().kp_Nm_per_rad, 0.0) << bench->joints[i];
    EXPECT_NEAR(a.last_command().kd_Nms_per_rad, bench->config.damping_kd[static_cast<std::size_t>(d)],
                r.kd_max_Nms_per_rad / 4095) << bench->joints[i] << ": one 12-bit code";
    EXPECT_NEAR(a.last_command().tau_ff_Nm, 0.0, (r.tau_max_Nm - r.tau_min_Nm) / 4095) << bench->joints[i];
    EXPECT_TRUE(a.motor_on()) << bench->joints[i] << ": damping needs motor mode";
  }
  bench->Run(20);
  EXPECT_EQ(bench->runtime.stats().damping_cycles, 21u) << "the trip latches";
  EXPECT_EQ(bench->runtime.safety().stale_events(), 1u);
  EXPECT_LE(bench->runtime.stats().reply_timeouts, limit + 1) << "a given-up actuator is not waited for";
}

TEST(RobotRuntime, BusOffTripsDampingOnTheOtherBusesInTheNextCycle) {
  vcan_bench::FaultPlan plan;
  plan.bus_off_bus = 3;
  plan.bus_off_at = 100;
  auto bench = std::make_unique<Bench>(plan);
  ASSERT_TRUE(bench->ok);
  bench->Run(101);  // the emulator marks bus 3 off while serving cycle 100's frames
  EXPECT_FALSE(bench->runtime.safety().tripped());
  bench->Run(1);
  ASSERT_TRUE(bench->runtime.safety().tripped());
  EXPECT_EQ(bench->runtime.safety().trip().reason, TripReason::kBusOff);
  EXPECT_EQ(bench->runtime.safety().trip().index, 3);
  EXPECT_EQ(bench->runtime.stats().first_bus_off_cycle[3], 101u);
  EXPECT_EQ(bench->runtime.stats().first_damping_cycle, 101u);
  for (std::size_t i = 0; i < bench->joints.size(); ++i) {
    if (bench->runtime.joint_bus(i) == 3) continue;  // nothing gets through a bus-off bus
    EXPECT_EQ(bench->Actuator(bench->joints[i]).last_command().kp_Nm_per_rad, 0.0) << bench->joints[i];
  }
}

TEST(RobotRuntime, ABusOffBeforeStartUpRefusesToEnableTheMotors) {
  auto bench = std::make_unique<Bench>();
  ASSERT_TRUE(bench->ok);
  EXPECT_EQ(bench->net->SetBusOff(2, true), fw::Status::kOk);
  bench->Run(10);
  EXPECT_EQ(bench->runtime.startup_state(), StartupState::kRefused);
  EXPECT_FALSE(bench->runtime.stats().started);
  EXPECT_FALSE(bench->runtime.last_command().motors_enabled);
  EXPECT_EQ(bench->runtime.stats().damping_cycles, 0u);
  for (const auto& a : bench->emulator.actuators()) EXPECT_FALSE(a.motor_on()) << a.wiring().name;
}

TEST(RobotRuntime, MalformedFramesAreCountedAndChangeNothing) {
  vcan_bench::FaultPlan plan;
  plan.malformed_bus = 0;
  plan.malformed_at = 50;
  auto bench = std::make_unique<Bench>(plan);
  ASSERT_TRUE(bench->ok);
  bench->Run(100);
  const auto& e = bench->emulator.bus_stats()[0];
  ASSERT_GT(e.malformed_passing, 0u);
  const auto& bank = bench->runtime.io().bank().counters();
  const auto& sensors = bench->runtime.io().sensors().counters();
  // No kernel filters on the sim bus: the unknown ids reach the drivers too.
  EXPECT_EQ(bank.unknown_frames + sensors.parse_errors + sensors.invalid, e.malformed_passing + e.malformed_unknown);
  EXPECT_EQ(sensors.invalid, 1u) << "the left F/T frame with its valid bit clear";
  EXPECT_EQ(sensors.parse_errors, 1u) << "the left F/T id with 8 bytes";
  EXPECT_FALSE(bench->runtime.safety().tripped());
  EXPECT_EQ(bench->runtime.stats().missed_replies, 0u);
  EXPECT_EQ(bank.duplicate_replies, 0u) << "a reply from an unknown actuator id is nobody's";
}

TEST(RobotRuntime, TheAbsoluteTimeScheduleRunsOnTheGrid) {
  auto bench = std::make_unique<Bench>(vcan_bench::FaultPlan{}, /*free_run=*/false);
  ASSERT_TRUE(bench->ok);
  bench->Run(500);
  const ScheduleStats& s = bench->runtime.schedule_stats();
  EXPECT_EQ(s.cycles, 500u);
  EXPECT_EQ(s.overruns, 0u);
  EXPECT_EQ(bench->clock.Now(), 500 * hal::kNsPerMs) << "cycle k starts at k ms exactly (stepped clock)";
  EXPECT_EQ(bench->runtime.stats().max_cycle_ns, hal::kNsPerMs);
  EXPECT_TRUE(bench->runtime.stats().started);
  EXPECT_EQ(bench->runtime.stats().missed_replies, 0u);
}

TEST(RobotRuntime, ACycleDoesNotAllocate) {
  auto bench = std::make_unique<Bench>();
  ASSERT_TRUE(bench->ok);
  bench->Run(10);
  test_support::AllocationCounter counter;
  const std::int64_t emulator_before = bench->waiter->own_allocations();
  bench->Run(1000);
  const std::int64_t emulator = bench->waiter->own_allocations() - emulator_before;
  EXPECT_EQ(counter.allocations() - emulator, 0) << "the emulator (a host tool) made " << emulator;
  EXPECT_TRUE(bench->runtime.stats().started);
}

}  // namespace
}  // namespace fw::app
