#include "arcsym/hal/bus_load.hpp"

#include <cstdio>

namespace arcsym::hal {

BusLoad compute_bus_load(const BusLoadConfig& cfg, std::span<const FrameClass> frames) {
  BusLoad r{};
  r.enforced = cfg.kind == BusKind::Classical;
  if (cfg.bitrate_bps == 0 || cfg.cycle_ns <= 0) return r;  // acceptable stays false
  for (const FrameClass& f : frames) {
    if (f.data_bytes > 8 || f.period_ns < 0) return BusLoad{};
    std::uint64_t per_window = f.count;
    if (f.period_ns > 0) {
      const std::uint64_t windows = static_cast<std::uint64_t>(
          (cfg.cycle_ns + f.period_ns - 1) / f.period_ns);  // ceil(cycle / period)
      per_window = f.count * windows;
    } else {
      r.frames_per_cycle += f.count;
    }
    r.bits_unstuffed += per_window * frame_bits_unstuffed(f.data_bytes, f.extended_id);
    r.bits_worst += per_window * frame_bits_worst(f.data_bytes, f.extended_id);
  }
  // bits available in one cycle = bitrate * cycle; kept in integers to be exact.
  r.bits_available = static_cast<std::uint64_t>(cfg.bitrate_bps) *
                     static_cast<std::uint64_t>(cfg.cycle_ns) / 1'000'000'000ull;
  if (r.bits_available == 0) return r;
  r.load_unstuffed = static_cast<double>(r.bits_unstuffed) / static_cast<double>(r.bits_available);
  r.load_worst = static_cast<double>(r.bits_worst) / static_cast<double>(r.bits_available);
  r.busy_us_worst = static_cast<double>(r.bits_worst) * 1e6 / cfg.bitrate_bps;
  r.within_limit = r.load_worst <= cfg.limit;
  r.acceptable = r.within_limit || !r.enforced;
  return r;
}

std::size_t drive_bus_traffic(std::size_t axes, std::int64_t heartbeat_period_ns, FrameClass* out,
                              std::size_t max) {
  const FrameClass all[] = {
      {"RPDO1", static_cast<std::uint16_t>(axes), 6, false, 0},
      {"SYNC", 1, 0, false, 0},
      {"TPDO1", static_cast<std::uint16_t>(axes), 6, false, 0},
      {"heartbeat", static_cast<std::uint16_t>(axes), 1, false, heartbeat_period_ns},
  };
  // Heartbeat disabled (period 0) is no traffic, not cyclic traffic.
  const std::size_t n = heartbeat_period_ns > 0 ? 4 : 3;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n && k < max; ++i) out[k++] = all[i];
  return k;
}

std::size_t format_bus_load(const BusLoadConfig& cfg, const BusLoad& load, char* out,
                            std::size_t cap) {
  if (cap == 0) return 0;
  const double cycle_ms = static_cast<double>(cfg.cycle_ns) / 1e6;
  const double kbit = cfg.bitrate_bps / 1000.0;
  int n = std::snprintf(
      out, cap,
      "bus load: %u frames per %.3f ms cycle, worst case %llu bits "
      "(%.1f us) of %llu available = %.1f %% (%.1f %% without stuffing) at "
      "%.0f kbit/s; limit %.0f %%",
      load.frames_per_cycle, cycle_ms, static_cast<unsigned long long>(load.bits_worst),
      load.busy_us_worst, static_cast<unsigned long long>(load.bits_available),
      100.0 * load.load_worst, 100.0 * load.load_unstuffed, kbit, 100.0 * cfg.limit);
  if (n < 0) n = 0;
  std::size_t len = static_cast<std::size_t>(n) < cap ? static_cast<std::size_t>(n) : cap - 1;
  const char* verdict = nullptr;
  char tail[200];
  if (load.bits_available == 0) {
    verdict = ": invalid configuration (zero bitrate or cycle)";
  } else if (!load.enforced) {
    std::snprintf(tail, sizeof tail,
                  ". vcan has no bit timing: the load figure is what a real bus at %.0f kbit/s "
                  "would carry%s",
                  kbit, load.within_limit ? "" : " (a real bus would be refused)");
    verdict = tail;
  } else if (load.within_limit) {
    verdict = ": accepted";
  } else {
    std::snprintf(tail, sizeof tail,
                  ": REFUSED, above the %.0f %% limit for classical CAN; lengthen the cycle "
                  "or raise the bitrate",
                  100.0 * cfg.limit);
    verdict = tail;
  }
  const int m = std::snprintf(out + len, cap - len, "%s", verdict);
  if (m > 0)
    len += static_cast<std::size_t>(m) < cap - len ? static_cast<std::size_t>(m) : cap - len - 1;
  return len;
}

}  // namespace arcsym::hal
