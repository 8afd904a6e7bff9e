// can_timing.cc: worst-case CAN/CAN FD frame lengths (formulas documented in can_timing.h).
#include "hal/can_timing.h"

namespace fw::hal {
namespace {
// Worst-case dynamic stuff bits over `bits` stuffed bits: one after every 4 bits following
// the first 5 equal bits (Davis et al. 2007, Sec. 3).
constexpr std::uint32_t StuffBits(std::uint32_t bits) { return bits == 0 ? 0 : (bits - 1) / 4; }
}  // namespace

FrameBits WorstCaseFrameBits(const CanFrame& frame) {
  const std::uint32_t n = frame.len;
  FrameBits out;
  if (!frame.fd()) {
    const std::uint32_t data = (frame.flags & kCanFlagRtr) != 0 ? 0 : 8 * n;
    // Stuffed region SOF..CRC: 34 bits + data (11-bit id) or 54 bits + data (29-bit id);
    // unstuffed tail: CRC delimiter, ACK slot + delimiter, EOF 7, IFS 3 = 13 bits.
    const std::uint32_t stuffed = (frame.extended() ? 54u : 34u) + data;
    out.nominal_bits = stuffed + 13 + StuffBits(stuffed);
    return out;
  }
  const std::uint32_t arbitration = frame.extended() ? 36u : 17u;  // SOF .. BRS
  const std::uint32_t stuffed = arbitration + 5 + 8 * n;           // SOF .. end of data
  const std::uint32_t stuff_nominal = StuffBits(arbitration);
  const std::uint32_t stuff_data = StuffBits(stuffed) - stuff_nominal;
  const std::uint32_t crc = n <= 16 ? 17u : 21u;
  const std::uint32_t fixed_stuff = 1 + (4 + crc - 1) / 4;
  const std::uint32_t nominal = arbitration + stuff_nominal + 13;
  const std::uint32_t data = 5 + 8 * n + stuff_data + 4 + crc + fixed_stuff;
  if (frame.brs()) {
    out.nominal_bits = nominal;
    out.data_bits = data;
  } else {
    out.nominal_bits = nominal + data;
  }
  return out;
}

TimeNs FrameBusTimeNs(const CanFrame& frame, const BusBitRates& rates) {
  const FrameBits bits = WorstCaseFrameBits(frame);
  const std::uint64_t nominal = rates.nominal_bps == 0 ? 1 : rates.nominal_bps;
  const std::uint64_t data = rates.data_bps == 0 ? nominal : rates.data_bps;
  // ceil(bits * 1e9 / rate) for each phase; bits < 2^16 and rates < 2^32 keep this in 64 bits.
  const std::uint64_t ns_nominal = (bits.nominal_bits * 1000000000ull + nominal - 1) / nominal;
  const std::uint64_t ns_data = (bits.data_bits * 1000000000ull + data - 1) / data;
  return static_cast<TimeNs>(ns_nominal + ns_data);
}

}  // namespace fw::hal
