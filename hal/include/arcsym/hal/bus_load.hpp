/// \file
/// Worst-case CAN bus load from a configuration, before the cycle starts.
///
/// Frame length, classical CAN, standard 11-bit identifier, n data bytes:
///   unstuffed: SOF 1 + id 11 + RTR 1 + IDE 1 + r0 1 + DLC 4 + 8n + CRC 15 + CRC delim 1
///              + ACK 2 + EOF 7 + intermission 3 = 47 + 8n bits.
///   stuffing applies to the 34 + 8n bits from SOF to the end of the CRC; a stuff bit follows
///   every 5 equal bits and itself starts the next run, so the worst case adds
///   floor((34 + 8n - 1) / 4) bits (Davis, Burns, Bril, Lukkien 2007, eq. 4), which for a
///   standard frame equals exactly 8 + 2n: worst case 55 + 10n bits (135 for 8 bytes).
/// Extended 29-bit frames: 67 + 8n unstuffed, stuffed region 54 + 8n, worst 80 + 10n.
/// Pure functions, no allocation; messages are written into caller buffers.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace arcsym::hal {

/// The kind of CAN bus the load is computed for.
enum class BusKind : std::uint8_t {
  Classical,  // a real ISO 11898 bus with bit timing: the 70 % limit is enforced
  Vcan,       // Linux vcan: no bit timing; the figure is what a real bus would carry
};

/// A class of frames on the bus: how many, how long, how often.
struct FrameClass {
  const char* name = "";        ///< what the frames are, for the report (a static string)
  std::uint16_t count = 1;      ///< frames of this class per period
  std::uint8_t data_bytes = 0;  ///< 0..8
  bool extended_id = false;     ///< 29-bit identifier (CAN 2.0B) instead of 11-bit
  std::int64_t period_ns = 0;   ///< 0: sent every control cycle
};

/// The bus a load is computed for: bit rate, control cycle, kind and the acceptable load.
struct BusLoadConfig {
  std::uint32_t bitrate_bps = 1'000'000;  ///< bit rate of the real bus [bit/s]
  std::int64_t cycle_ns = 4'000'000;      ///< control cycle [ns]
  BusKind kind = BusKind::Classical;      ///< classical CAN (enforced) or vcan (reported only)
  double limit = 0.70;  ///< largest acceptable load, a fraction of the cycle (0.70 = 70 %)
};

/// The bus load of one cycle window: bit counts, loads and the verdict.
struct BusLoad {
  std::uint32_t frames_per_cycle = 0;  ///< cyclic frames only
  std::uint64_t bits_unstuffed = 0;    ///< in the worst cycle window
  std::uint64_t bits_worst = 0;        ///< with worst-case stuffing
  std::uint64_t bits_available = 0;    ///< bitrate * cycle
  double load_unstuffed = 0.0;         ///< fraction of the cycle
  double load_worst = 0.0;             ///< fraction of the cycle with worst-case stuffing
  double busy_us_worst = 0.0;          ///< bus time of the worst cycle window
  bool within_limit = false;           ///< load_worst <= limit
  bool enforced = false;               ///< false on vcan: reported, not refused
  bool acceptable = false;             ///< within_limit || !enforced, and inputs valid
};

/// Bits of a classical CAN frame with n data bytes, no stuffing: 47 + 8 n (67 + 8 n extended).
constexpr std::uint32_t frame_bits_unstuffed(std::uint8_t n, bool extended = false) {
  return (extended ? 67u : 47u) + 8u * n;
}
/// Bits of the same frame with worst-case bit stuffing (one stuff bit per four bits of the stuffed
/// region).
constexpr std::uint32_t frame_bits_worst(std::uint8_t n, bool extended = false) {
  const std::uint32_t stuffed_region = (extended ? 54u : 34u) + 8u * n;
  return frame_bits_unstuffed(n, extended) + (stuffed_region - 1u) / 4u;
}

/// Worst-case load of one cycle window: every cyclic frame, plus for each periodic class the
/// most frames it can put into one window (ceil(cycle / period), all phased into it).
BusLoad compute_bus_load(const BusLoadConfig& cfg, std::span<const FrameClass> frames);

/// The traffic of this project's cycle: per axis RPDO1 (6 B) and TPDO1 (6 B), one SYNC (0 B)
/// per cycle, and one heartbeat (1 B) per node per producer period. Writes at most `max`
/// classes into out and returns how many.
std::size_t drive_bus_traffic(std::size_t axes, std::int64_t heartbeat_period_ns, FrameClass* out,
                              std::size_t max);

/// A one-paragraph human report: the figures, the verdict, and on vcan the caveat that it has
/// no bit timing. Returns the length written (truncated to cap - 1, always terminated).
std::size_t format_bus_load(const BusLoadConfig& cfg, const BusLoad& load, char* out,
                            std::size_t cap);

}  // namespace arcsym::hal
