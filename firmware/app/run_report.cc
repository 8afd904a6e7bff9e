// run_report.cc: fw-robot's end-of-run report.
#include "firmware/app/run_report.h"

namespace fw::app {
namespace {

const char* StateName(hal::BusState s) {
  switch (s) {
    case hal::BusState::kErrorActive: return "error_active";
    case hal::BusState::kErrorWarning: return "error_warning";
    case hal::BusState::kErrorPassive: return "error_passive";
    case hal::BusState::kBusOff: return "bus_off";
  }
  return "unknown";
}

unsigned long long U(std::uint64_t v) { return static_cast<unsigned long long>(v); }
double Us(hal::TimeNs ns) { return static_cast<double>(ns) * 1e-3; }

}  // namespace

void WriteRunReport(std::FILE* out, const RobotConfig& config, const RobotRuntime& runtime,
                    std::span<const char* const> joint_names,
                    std::span<const hal::socketcan::SocketCanBus* const> socketcan, const RtReport* rt) {
  if (rt != nullptr) {
    std::fprintf(out, "fw-robot: rt");
    for (std::size_t i = 0; i < rt->count; ++i) {
      const RtStepResult& s = rt->steps[i];
      std::fprintf(out, " %s=%s", s.step, !s.attempted ? "skipped" : (s.ok ? "ok" : "failed"));
    }
    std::fprintf(out, "\n");
  }
  const RuntimeStats& st = runtime.stats();
  for (std::size_t b = 0; b < runtime.num_buses(); ++b) {
    const hal::BusCounters c = runtime.bus_counters(b);
    std::fprintf(out,
                 "fw-robot: bus=%zu label=%s if=%s fd=%d tx=%llu rx=%llu rx_overflow=%llu tx_refused=%llu "
                 "error_frames=%llu bus_off_events=%llu state=%s first_bus_off_cycle=%llu",
                 b, config.bus_names[b].label.data(), config.bus_names[b].ifname.data(), config.buses[b].fd ? 1 : 0,
                 U(c.tx_frames), U(c.rx_frames), U(c.rx_overflow), U(c.tx_refused), U(c.error_frames),
                 U(c.bus_off_events), StateName(c.state), U(st.first_bus_off_cycle[b]));
    if (b < socketcan.size() && socketcan[b] != nullptr) {
      const hal::socketcan::SocketCanStats& s = socketcan[b]->stats();
      std::fprintf(out,
                   " malformed=%llu no_ack=%llu warning=%llu passive=%llu restarted=%llu link_down=%llu "
                   "vanished=%llu reopens=%llu rcvbuf=%d",
                   U(s.malformed_frames), U(s.errors.no_ack), U(s.errors.warning), U(s.errors.passive),
                   U(s.errors.restarted), U(s.link_down_events), U(s.vanished_events), U(s.reopens), s.rcvbuf_bytes);
    }
    std::fprintf(out, "\n");
  }
  const drivers::BankCounters& bank = runtime.io().bank().counters();
  const drivers::SensorCounters& sens = runtime.io().sensors().counters();
  std::fprintf(out,
               "fw-robot: drivers replies=%llu duplicate_replies=%llu unknown_frames=%llu parse_errors=%llu "
               "saturated_replies=%llu bus_errors=%llu reenters=%llu sensor_frames=%llu sensor_parse_errors=%llu "
               "sensor_invalid=%llu sensor_clamped=%llu sensor_duplicates=%llu\n",
               U(bank.replies), U(bank.duplicate_replies), U(bank.unknown_frames), U(bank.parse_errors),
               U(bank.saturated_replies), U(bank.bus_errors), U(bank.reenters), U(sens.frames), U(sens.parse_errors),
               U(sens.invalid), U(sens.clamped), U(sens.duplicates));
  const TripInfo& trip = runtime.safety().trip();
  const char* trip_name = "-";
  if (trip.reason == TripReason::kStaleActuator || (trip.reason == TripReason::kNonFiniteSensor && trip.index >= 0)) {
    if (trip.index >= 0 && static_cast<std::size_t>(trip.index) < joint_names.size()) trip_name = joint_names[trip.index];
  } else if (trip.reason == TripReason::kBusOff && trip.index >= 0) {
    trip_name = config.bus_names[static_cast<std::size_t>(trip.index)].label.data();
  }
  const std::uint64_t latency = trip.reason == TripReason::kStaleActuator && st.first_damping_cycle >= st.trip_onset_cycle &&
                                        st.first_damping_cycle > 0
                                    ? st.first_damping_cycle - st.trip_onset_cycle + 1
                                    : 0;
  std::fprintf(out,
               "fw-robot: run cycles=%llu started=%d start_cycle=%llu state=%s missed_replies=%llu "
               "missed_replies_fault_free=%llu reply_timeouts=%llu stale_events=%llu trip=%s trip_index=%d trip_name=%s "
               "trip_cycle=%llu fault_onset_cycle=%llu first_damping_cycle=%llu damping_after_fault_cycles=%llu "
               "damping_cycles=%llu controller_errors=%llu stale_limit=%u\n",
               U(st.cycles), st.started ? 1 : 0, U(st.start_cycle), StartupStateName(runtime.startup_state()),
               U(st.missed_replies), U(st.missed_replies_fault_free), U(st.reply_timeouts),
               U(runtime.safety().stale_events()), TripReasonName(trip.reason), trip.index, trip_name, U(trip.cycle),
               U(st.trip_onset_cycle), U(st.first_damping_cycle), U(latency), U(st.damping_cycles),
               U(st.controller_errors), static_cast<unsigned>(config.loop.stale_limit_cycles));
  const ScheduleStats& sch = runtime.schedule_stats();
  const double cycles_m1 = st.cycles > 1 ? static_cast<double>(st.cycles - 1) : 1.0;
  const double n = st.cycles > 0 ? static_cast<double>(st.cycles) : 1.0;
  const double woke = sch.cycles > 0 ? static_cast<double>(sch.cycles) : 1.0;
  std::fprintf(out,
               "fw-robot: timing mean_cycle_us=%.1f max_cycle_us=%.1f mean_work_us=%.1f max_work_us=%.1f "
               "overruns=%llu skipped_periods=%llu max_wake_late_us=%.1f mean_wake_late_us=%.1f\n",
               Us(st.sum_cycle_ns) / cycles_m1, Us(st.max_cycle_ns), Us(st.sum_work_ns) / n, Us(st.max_work_ns),
               U(sch.overruns), U(sch.skipped_periods), Us(sch.max_wake_late_ns),
               Us(sch.sum_wake_late_ns) / woke);
}

}  // namespace fw::app
