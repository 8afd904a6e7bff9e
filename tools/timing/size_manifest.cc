// size_manifest.cc: sizeof of the controller's parts on the toolchain this is compiled for,
// read back by `make size` (tools/timing/size_report.py) with `nm -S` without running anything:
// every entry is a zero-initialised array whose size is sizeof(Type), named
// fw_size__<component>__<part>. Never linked into a program.
#include <array>

#include "drivers/robot_io.h"
#include "firmware/app/robot_config.h"
#include "firmware/app/replay_loop.h"
#include "firmware/app/robot_runtime.h"
#include "firmware/controller/controller.h"
#include "firmware/controller/joint_stage.h"
#include "firmware/estimation/state_estimator.h"
#include "firmware/middle/flywheel_qp.h"
#include "firmware/middle/foot_placement_qp.h"
#include "firmware/middle/step_timing.h"
#include "firmware/model/robot.h"
#include "firmware/planner/com_planner.h"
#include "firmware/wbc/id_sizes.h"
#include "firmware/wbc/inverse_dynamics.h"
#include "hal/command_frame.h"
#include "hal/sensor_frame.h"
#include "hal/socketcan/socketcan_bus.h"

#define FW_SIZE(component, part, ...) \
  extern "C" {                          \
  __attribute__((used)) unsigned char fw_size__##component##__##part[sizeof(__VA_ARGS__)]; \
  }

// The robot's controller object (what fw-robot puts in the "controller" part of .fw_state) and
// what it is made of.
FW_SIZE(controller, top_level_controller, fw::controller::Controller)
FW_SIZE(controller, controller_config_copy, fw::controller::ControllerConfig)
FW_SIZE(controller, state_estimator, fw::estimation::StateEstimator)
FW_SIZE(controller, model_terms_dynamics, fw::RobotDynamics)
FW_SIZE(controller, whole_body_id, fw::wbc::InverseDynamicsQp)
FW_SIZE(controller, balance_behaviour, fw::behaviour::StandingBalance)
FW_SIZE(controller, hold_posture, fw::behaviour::HoldPosture)
FW_SIZE(controller, joint_stage, fw::controller::JointStage)
// QP workspaces (inside the whole-body ID above).
FW_SIZE(qp, id_qp_solver, fw::wbc::IdSolver)
FW_SIZE(qp, id_qp_problem, fw::wbc::IdProblem)
// High and middle levels (not in fw-robot's tick yet: what they will add to .fw_state).
FW_SIZE(planner, ddp_point_mass_planner, fw::planner::PointMassPlanner)
FW_SIZE(planner, ddp_point_mass_plan, fw::planner::PointMassPlanner::Plan)
FW_SIZE(planner, lipm_planner, fw::planner::LipmPlanner)
FW_SIZE(planner, lipm_plan, fw::planner::LipmPlanner::Plan)
FW_SIZE(middle, flywheel_qp, fw::middle::FlywheelQp)
FW_SIZE(middle, foot_placement_qp, fw::middle::FootPlacementQp)
FW_SIZE(middle, step_timing, fw::middle::StepTimingOptimizer)
// Buffers: the robot loop, its drivers and frames, the bus back ends.
FW_SIZE(buffers, robot_runtime, fw::app::RobotRuntime)
FW_SIZE(buffers, robot_io_drivers, fw::drivers::RobotIo)
FW_SIZE(buffers, socketcan_buses, std::array<fw::hal::socketcan::SocketCanBus, fw::hal::kMaxBuses>)
FW_SIZE(buffers, sensor_frame, fw::hal::SensorFrame)
FW_SIZE(buffers, command_frame, fw::hal::CommandFrame)
FW_SIZE(config, robot_config, fw::app::RobotConfig)
FW_SIZE(config, controller_config, fw::controller::ControllerConfig)
// fw-robot --bench, fw-replay, fw-timing: the replay loop (not in fw-robot's .fw_state).
FW_SIZE(replay, replay_loop, fw::app::ReplayLoop)
