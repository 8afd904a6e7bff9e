// bus_load_main.cc: prints the worst-case load of every CAN bus for a wiring and a cycle rate.
//
//   bus_load [--rate HZ] [--nominal-bps N] [--data-bps N] [--classic] [--check LIMIT]
// Defaults: the default wiring (drivers/wiring.cc) at its rates and 1 kHz. --nominal-bps /
// --data-bps / --classic override every bus (what-if); with --classic the sensors, whose frames
// need CAN FD, are left out and named. --check LIMIT exits 1 when a bus is above LIMIT (0..1).
#include <cstdio>
#include <string>
#include <vector>

#include "drivers/bus_load.h"
#include "drivers/wiring.h"
#include "tools/cli/cli_options.h"

int main(int argc, char** argv) {
  double rate = fw::drivers::kDefaultCycleRate_Hz;
  std::uint32_t nominal = 0, data = 0;
  double check = -1.0;
  bool classic = false;
  CLI::App app{"Worst-case load per CAN bus of the default wiring (drivers/wiring.cc) at a cycle rate.", "bus_load"};
  // The ranges are fw-robot's (firmware/app/robot_config.h): 1 Hz .. 10 kHz, CAN's 10 kbit/s ..
  // 1 Mbit/s arbitration and up to 16 Mbit/s data phase.
  app.add_option("--rate", rate, "bus cycles per second, Hz (default 1000)")->check(tools_cli::Real(1.0, 10000.0));
  app.add_option("--nominal-bps", nominal, "arbitration bit rate of every bus (what-if)")
      ->check(tools_cli::Integer(10000, 1000000));
  auto* classic_opt = app.add_flag("--classic", classic, "every bus classic CAN (the sensors, which need FD, are left out)");
  app.add_option("--data-bps", data, "CAN FD data-phase bit rate of every bus (what-if; at least the nominal rate)")
      ->check(tools_cli::Integer(10000, 16000000))
      ->excludes(classic_opt);
  app.add_option("--check", check, "exit 1 if a bus load exceeds LIMIT (a fraction, e.g. 0.7)")
      ->check(tools_cli::Real(1e-6, 1.0));
  app.footer("Exit status: 0 listed (and under --check), 1 a bus over --check, 2 bad usage.");
  if (const int rc = tools_cli::Parse(app, argc, argv); rc >= 0) return rc;

  const fw::drivers::Wiring& base = fw::drivers::DefaultWiring();
  std::vector<fw::drivers::BusConfig> buses(base.buses.begin(), base.buses.end());
  std::vector<fw::drivers::DeviceWiring> devices;
  for (auto& b : buses) {
    if (nominal > 0) b.rates.nominal_bps = nominal;
    if (data > 0) b.rates.data_bps = data;
    if (classic || !b.fd) {
      b.fd = false;
      b.rates.data_bps = b.rates.nominal_bps;
    }
    if (b.rates.data_bps < b.rates.nominal_bps) {  // it was raised to the nominal rate without a word
      std::fprintf(stderr, "bus_load: --data-bps %u is below bus %s's nominal rate %u bit/s\n(see bus_load --help)\n",
                   b.rates.data_bps, b.name, b.rates.nominal_bps);
      return 2;
    }
  }
  for (const auto& d : base.devices) {
    if (classic && d.kind != fw::drivers::DeviceKind::kActuator) {
      std::printf("note: %s left out (its frame needs CAN FD)\n", d.name);
      continue;
    }
    devices.push_back(d);
  }
  const fw::drivers::Wiring wiring{buses, devices, base.reply_id};
  std::array<fw::drivers::BusLoad, fw::hal::kMaxBuses> load{};
  if (fw::drivers::ComputeBusLoad(wiring, rate, &load) != fw::Status::kOk) {
    std::fprintf(stderr, "bus_load: invalid wiring or rate\n");
    return 2;
  }
  std::printf("cycle rate %.0f Hz (period %.1f us); worst-case frames (all stuff bits)\n", rate, 1e6 / rate);
  std::printf("%-3s %-10s %-22s %5s %7s %6s %10s %7s\n", "bus", "name", "type", "act", "sensors", "frames",
              "busy_us", "load");
  bool over = false;
  for (std::size_t b = 0; b < buses.size(); ++b) {
    char type[64];
    if (buses[b].fd) {
      std::snprintf(type, sizeof type, "FD %.0f/%.0f Mbit/s", buses[b].rates.nominal_bps * 1e-6,
                    buses[b].rates.data_bps * 1e-6);
    } else {
      std::snprintf(type, sizeof type, "classic %.0f kbit/s", buses[b].rates.nominal_bps * 1e-3);
    }
    const double pct = 100.0 * load[b].load;
    std::printf("%-3zu %-10s %-22s %5u %7u %6u %10.1f %6.1f%%\n", b, buses[b].name, type, load[b].actuators,
                load[b].sensors, load[b].frames_per_cycle, load[b].busy_ns_per_cycle * 1e-3, pct);
    if (check > 0 && load[b].load > check) over = true;
  }
  if (check > 0) {
    std::printf("%s: every bus %s %.0f %%\n", over ? "FAIL" : "ok", over ? "is not under" : "is under", 100 * check);
  }
  return over ? 1 : 0;
}
