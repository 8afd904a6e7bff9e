// bus_load_main.cc: prints the worst-case load of every CAN bus for a wiring and a cycle rate.
//
//   bus_load [--rate HZ] [--nominal-bps N] [--data-bps N] [--classic] [--check LIMIT]
// Defaults: the default wiring (drivers/wiring.cc) at its rates and 1 kHz. --nominal-bps /
// --data-bps / --classic override every bus (what-if); with --classic the sensors, whose frames
// need CAN FD, are left out and named. --check LIMIT exits 1 when a bus is above LIMIT (0..1).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "drivers/bus_load.h"
#include "drivers/wiring.h"

namespace {

int Usage(const char* why) {
  if (why != nullptr) std::fprintf(stderr, "bus_load: %s\n", why);
  std::fprintf(why != nullptr ? stderr : stdout,
               "usage: bus_load [--rate HZ] [--nominal-bps N] [--data-bps N] [--classic] [--check LIMIT]\n"
               "  worst-case load per bus of the default wiring (drivers/wiring.cc)\n"
               "  --rate HZ         bus cycles per second (default 1000)\n"
               "  --nominal-bps N   arbitration bit rate of every bus (what-if)\n"
               "  --data-bps N      CAN FD data-phase bit rate of every bus (what-if)\n"
               "  --classic         make every bus classic CAN (sensors, which need FD, are left out)\n"
               "  --check LIMIT     exit 1 if any bus load exceeds LIMIT (fraction, e.g. 0.7)\n");
  return why != nullptr ? 2 : 0;
}

bool ParseNumber(const char* text, double* out) {
  char* end = nullptr;
  *out = std::strtod(text, &end);
  return end != text && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  double rate = fw::drivers::kDefaultCycleRate_Hz;
  double nominal = 0.0, data = 0.0, check = -1.0;
  bool classic = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](double* out) {
      if (i + 1 >= argc) return false;
      return ParseNumber(argv[++i], out);
    };
    if (arg == "--help" || arg == "-h") return Usage(nullptr);
    if (arg == "--rate") {
      if (!value(&rate) || rate <= 0) return Usage("--rate needs a positive number (Hz)");
    } else if (arg == "--nominal-bps") {
      if (!value(&nominal) || nominal < 1) return Usage("--nominal-bps needs a positive bit rate");
    } else if (arg == "--data-bps") {
      if (!value(&data) || data < 1) return Usage("--data-bps needs a positive bit rate");
    } else if (arg == "--check") {
      if (!value(&check) || check <= 0) return Usage("--check needs a positive fraction");
    } else if (arg == "--classic") {
      classic = true;
    } else {
      return Usage(("unknown option " + arg).c_str());
    }
  }

  const fw::drivers::Wiring& base = fw::drivers::DefaultWiring();
  std::vector<fw::drivers::BusConfig> buses(base.buses.begin(), base.buses.end());
  std::vector<fw::drivers::DeviceWiring> devices;
  for (auto& b : buses) {
    if (nominal > 0) b.rates.nominal_bps = static_cast<std::uint32_t>(nominal);
    if (data > 0) b.rates.data_bps = static_cast<std::uint32_t>(data);
    if (classic) {
      b.fd = false;
      b.rates.data_bps = b.rates.nominal_bps;
    }
    if (b.rates.data_bps < b.rates.nominal_bps) b.rates.data_bps = b.rates.nominal_bps;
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
