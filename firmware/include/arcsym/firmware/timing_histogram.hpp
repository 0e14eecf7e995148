/// \file
/// Fixed-size histogram of durations for the cycle's statistics: 1 us bins up to 20 ms and one
/// overflow bin; recording is one increment, percentiles are read off the bins afterwards. The
/// maximum is kept in 64 bits (a 32-bit count of nanoseconds would saturate at 4.29 s, e.g.
/// after a SIGSTOP), which costs the cycle nothing on a 64-bit target.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <cstdint>

namespace arcsym::firmware {

/// A duration for a 32-bit field (the status message's): UINT32_MAX means 4.29 s or more.
constexpr std::uint32_t saturate_ns32(std::uint64_t ns) {
  return ns > 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<std::uint32_t>(ns);
}

/// Histogram of durations in 1 us bins up to 20 ms, for the cycle's latency and compute time: fixed
/// storage, record() is O(1), never allocates or throws.
class TimingHistogram {
 public:
  static constexpr std::uint32_t kBins = 20000;  ///< 1 us each: 0 .. 20 ms
  static constexpr std::uint32_t kBinNs = 1000;  ///< width of a bin [ns]

  /// Counts one duration [ns] (negative counts as 0, beyond the bins in overflow).
  void record(std::int64_t ns);
  /// Durations recorded.
  std::uint64_t count() const { return count_; }
  /// Largest duration recorded [ns].
  std::uint64_t max_ns() const { return max_ns_; }
  /// The bin edge below which a fraction q of the samples lie (upper edge of its bin) [ns];
  /// samples in the overflow bin report max_ns().
  std::uint64_t percentile_ns(double q) const;
  /// Count of bin i (0 <= i < kBins).
  std::uint64_t bin(std::uint32_t i) const { return bins_[i]; }
  /// Durations beyond the last bin.
  std::uint64_t overflow() const { return overflow_; }

  /// Live percentiles for telemetry without a 20,000-bin pass in one cycle: each call walks
  /// `bins` bins of a running pass; when a pass completes, p50/p99 are updated. The cost per
  /// cycle is fixed and small; the figures lag by one pass.
  void scan_step(std::uint32_t bins);
  /// Median of the last completed scan pass [ns].
  std::uint32_t live_p50_ns() const { return live_p50_; }
  /// 99th percentile of the last completed scan pass [ns].
  std::uint32_t live_p99_ns() const { return live_p99_; }

 private:
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t overflow_ = 0;
  std::uint64_t count_ = 0;
  std::uint64_t max_ns_ = 0;
  std::uint32_t scan_pos_ = 0;
  std::uint64_t scan_total_ = 0;
  std::uint64_t scan_seen_ = 0;
  std::uint32_t scan_p50_ = 0;
  std::uint32_t scan_p99_ = 0;
  std::uint32_t live_p50_ = 0;
  std::uint32_t live_p99_ = 0;
};

}  // namespace arcsym::firmware
