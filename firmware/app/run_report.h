// run_report.h: the machine-readable end-of-run report of fw-robot (key=value lines).
#pragma once

#include <cstdio>
#include <span>

#include "firmware/app/realtime_setup.h"
#include "firmware/app/robot_config.h"
#include "firmware/app/robot_runtime.h"
#include "hal/socketcan/socketcan_bus.h"

namespace fw::app {

// Writes, each line starting "fw-robot: ":
//   rt <step>=ok|failed|skipped ...                      (when rt is not null)
//   bus=<b> label= if= fd= tx= rx= rx_overflow= tx_refused= error_frames= bus_off_events=
//       state= first_bus_off_cycle= [malformed= no_ack= warning= passive= restarted= link_down=
//       vanished= reopens=]                              (the bracket when socketcan[b] is given)
//   drivers replies= duplicate_replies= unknown_frames= parse_errors= bus_errors= reenters=
//       sensor_frames= sensor_parse_errors= sensor_invalid= sensor_duplicates=
//   run cycles= started= start_cycle= state= missed_replies= missed_replies_fault_free= reply_timeouts=
//       stale_events= trip= trip_index= trip_name= trip_cycle= fault_onset_cycle=
//       first_damping_cycle= damping_after_fault_cycles= damping_cycles= controller_errors=
//   timing mean_cycle_us= max_cycle_us= mean_work_us= max_work_us= overruns= skipped_periods=
//       max_wake_late_us= mean_wake_late_us=
// missed_replies_fault_free: joint-cycles without a reply in the cycles before
// RuntimeOptions::fault_free_cycles (late or lost replies). damping_after_fault_cycles counts the tripping joint's cycles without a reply up to and
// including the first damping cycle (trip on the (N+1)-th miss for stale_cycles=N).
void WriteRunReport(std::FILE* out, const RobotConfig& config, const RobotRuntime& runtime,
                    std::span<const char* const> joint_names,
                    std::span<const hal::socketcan::SocketCanBus* const> socketcan, const RtReport* rt);

}  // namespace fw::app
