#include "arcsym/firmware/timing_histogram.hpp"

#include <algorithm>

namespace arcsym::firmware {

void TimingHistogram::record(std::int64_t ns) {
  const std::uint64_t v = ns < 0 ? 0U : static_cast<std::uint64_t>(ns);
  const std::uint64_t i = v / kBinNs;
  if (i < kBins) {
    ++bins_[static_cast<std::size_t>(i)];
  } else {
    ++overflow_;
  }
  ++count_;
  max_ns_ = std::max(max_ns_, v);
}

std::uint64_t TimingHistogram::percentile_ns(double q) const {
  if (count_ == 0) return 0;
  const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(count_ - 1)) + 1;
  std::uint64_t seen = 0;
  for (std::uint32_t i = 0; i < kBins; ++i) {
    seen += bins_[i];
    if (seen >= rank) return std::min<std::uint64_t>((i + 1) * kBinNs, max_ns_);
  }
  return max_ns_;
}

void TimingHistogram::scan_step(std::uint32_t bins) {
  if (scan_pos_ == 0) {
    scan_total_ = count_ - overflow_;
    scan_seen_ = 0;
    scan_p50_ = scan_p99_ = 0;
  }
  const std::uint64_t r50 = scan_total_ / 2 + 1, r99 = scan_total_ - scan_total_ / 100;
  const std::uint32_t end = std::min(kBins, scan_pos_ + bins);
  for (std::uint32_t i = scan_pos_; i < end; ++i) {
    const std::uint64_t before = scan_seen_;
    scan_seen_ += bins_[i];
    if (before < r50 && scan_seen_ >= r50) scan_p50_ = (i + 1) * kBinNs;
    if (before < r99 && scan_seen_ >= r99) scan_p99_ = (i + 1) * kBinNs;
  }
  scan_pos_ = end == kBins ? 0 : end;
  if (scan_pos_ == 0) {
    live_p50_ = scan_p50_;
    live_p99_ = scan_p99_;
  }
}

}  // namespace arcsym::firmware
