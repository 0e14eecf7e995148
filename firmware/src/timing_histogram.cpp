#include "arcsym/firmware/timing_histogram.hpp"

#include <algorithm>

namespace arcsym::firmware {

void TimingHistogram::record(std::int64_t ns) {
  const std::uint32_t v = ns < 0 ? 0U : static_cast<std::uint32_t>(std::min<std::int64_t>(ns, 0xFFFFFFFF));
  const std::uint32_t i = v / kBinNs;
  if (i < kBins) {
    ++bins_[i];
  } else {
    ++overflow_;
  }
  ++count_;
  max_ns_ = std::max(max_ns_, v);
}

std::uint32_t TimingHistogram::percentile_ns(double q) const {
  if (count_ == 0) return 0;
  const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(count_ - 1)) + 1;
  std::uint64_t seen = 0;
  for (std::uint32_t i = 0; i < kBins; ++i) {
    seen += bins_[i];
    if (seen >= rank) return std::min((i + 1) * kBinNs, max_ns_);
  }
  return max_ns_;
}

}  // namespace arcsym::firmware
