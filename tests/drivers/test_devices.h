// test_devices.h: minimal device-side responders for driver tests (MIT actuators that answer
// every frame addressed to them; sensors that stream one frame per cycle).
#pragma once

#include <array>
#include <cstring>

#include "drivers/foot_ft_codec.h"
#include "drivers/imu_codec.h"
#include "drivers/mit_protocol.h"
#include "drivers/wiring.h"
#include "hal/sim/sim_can_network.h"

namespace fw::drivers::testing {

// Answers on the device ports of `net` for every device of `wiring`. Each actuator replies
// with q = 0.01 * id, qd = 0, tau = the decoded command's kp (so tests can see what arrived);
// `silent[bus][id]` actuators do not answer.
class FakeDevices {
 public:
  FakeDevices(const Wiring& wiring, hal::sim::SimCanNetwork* net) : wiring_(wiring), net_(net) {
    for (auto& row : silent) row.fill(false);
    for (auto& row : last_kind) row.fill(MitFrameKind::kExitMotorMode);
  }
  // Reads all commands, answers them and streams the sensor frames.
  void Cycle() {
    for (std::size_t b = 0; b < wiring_.buses.size(); ++b) {
      hal::sim::SimCanPort* port = net_->Port(static_cast<hal::BusId>(b), hal::sim::Side::kDevices);
      std::array<hal::CanFrame, 64> rx{};
      const hal::IoResult r = port->Receive(rx);
      for (std::size_t k = 0; k < r.count; ++k) {
        for (const DeviceWiring& d : wiring_.devices) {
          if (d.kind != DeviceKind::kActuator || d.bus != b || d.can_id != rx[k].id) continue;
          MitDecodedCommand cmd;
          if (DecodeMitCommand(rx[k].data.data(), rx[k].len, d.ranges, &cmd) != Status::kOk) continue;
          last_kind[b][d.can_id] = cmd.kind;
          last_cmd[b][d.can_id] = cmd.cmd;
          if (silent[b][d.can_id]) continue;
          std::array<std::uint8_t, kMitReplyLen> payload{};
          IgnoreStatus(EncodeMitReply(MitReply{static_cast<std::uint8_t>(d.can_id), 0.01 * d.can_id, 0.0,
                                  cmd.kind == MitFrameKind::kCommand ? cmd.cmd.kp_Nm_per_rad : 0.0},
                         d.ranges, &payload), "the fake sends finite constants");
          hal::CanFrame f = FrameForBus(wiring_.buses[b], wiring_.reply_id, kMitReplyLen);
          std::memcpy(f.data.data(), payload.data(), payload.size());
          port->Send(std::span<const hal::CanFrame>(&f, 1));
        }
      }
    }
    ++sequence_;
    for (const DeviceWiring& d : wiring_.devices) {
      if (d.kind == DeviceKind::kActuator || !stream_sensors) continue;
      hal::CanFrame f;
      if (d.kind == DeviceKind::kImu) {
        ImuSample s;
        s.sequence = sequence_;
        s.accel_mps2 = {0.0, 0.0, 9.8};
        std::array<std::uint8_t, kImuFrameLen> p{};
        IgnoreStatus(EncodeImuFrame(s, &p), "the fake sends finite constants");
        f = FrameForBus(wiring_.buses[d.bus], d.can_id, kImuFrameLen);
        std::memcpy(f.data.data(), p.data(), p.size());
      } else {
        FootFtSample s;
        s.sequence = sequence_;
        s.force_N = {0.0, 0.0, 100.0 * (d.foot + 1)};
        std::array<std::uint8_t, kFootFtFrameLen> p{};
        IgnoreStatus(EncodeFootFtFrame(s, &p), "the fake sends finite constants");
        f = FrameForBus(wiring_.buses[d.bus], d.can_id, kFootFtFrameLen);
        std::memcpy(f.data.data(), p.data(), p.size());
      }
      net_->Port(d.bus, hal::sim::Side::kDevices)->Send(std::span<const hal::CanFrame>(&f, 1));
    }
  }

  std::array<std::array<bool, 256>, hal::kMaxBuses> silent{};
  std::array<std::array<MitFrameKind, 256>, hal::kMaxBuses> last_kind{};
  std::array<std::array<hal::JointCommand, 256>, hal::kMaxBuses> last_cmd{};
  bool stream_sensors = true;

 private:
  const Wiring& wiring_;
  hal::sim::SimCanNetwork* net_;
  std::uint8_t sequence_ = 0;
};

}  // namespace fw::drivers::testing
