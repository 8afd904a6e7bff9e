// can_timing.h: worst-case length on the wire of classic and FD CAN frames, and bus time.
#pragma once

#include <cstdint>

#include "hal/can_frame.h"
#include "hal/time.h"

namespace fw::hal {

// Bit rates of one bus: the nominal (arbitration) rate and, for CAN FD with bit-rate switch,
// the data-phase rate. Classic buses set data_bps = nominal_bps.
struct BusBitRates {
  std::uint32_t nominal_bps = 1000000;
  std::uint32_t data_bps = 1000000;
};

// Bits of a frame on the wire, split by the rate they are sent at, including worst-case
// stuff bits and the 3-bit interframe space.
struct FrameBits {
  std::uint32_t nominal_bits = 0;  // sent at the nominal rate
  std::uint32_t data_bits = 0;     // sent at the data rate (0 unless FD with BRS)
};

// Worst-case frame length.
//  Classic (ISO 11898-1, Davis et al. 2007 "CAN schedulability analysis: refuted, revisited and
//  revised", Eq. 7): 11-bit id: 47 + 8n + floor((34 + 8n - 1)/4) bits; 29-bit id: 67 + 8n +
//  floor((54 + 8n - 1)/4). E.g. 8 bytes, 11-bit id: 135 bits; 6 bytes: 115 bits.
//  FD (ISO 11898-1:2015 frame layout): nominal phase = SOF..BRS (17 bits, 11-bit id; 36 with a
//  29-bit id) plus its worst-case dynamic stuff bits, plus CRC delimiter, ACK slot, ACK
//  delimiter, EOF (7) and IFS (3) = 13 bits. Data phase = ESI + DLC (5) + 8n data bits + the
//  remaining worst-case dynamic stuff bits (floor((L-1)/4) over SOF..data minus those counted
//  in the nominal phase) + stuff count (4) + CRC (17 bits for n <= 16, else 21) + fixed stuff
//  bits (one before the stuff count and one after every 4 bits: 6 or 7). Without BRS every bit
//  is counted as nominal. E.g. 8 bytes, 11-bit id, BRS: 34 nominal + 113 data bits.
FrameBits WorstCaseFrameBits(const CanFrame& frame);

// Time the frame occupies the bus at the given rates, ns (rounded up to whole ns).
TimeNs FrameBusTimeNs(const CanFrame& frame, const BusBitRates& rates);

}  // namespace fw::hal
