/// \file
/// ArcSegment: where along a sampled path the arc burns, as the intake receives it (PATH_ARC)
/// and the validator marks the samples for the cycle. Plain data.
#pragma once

#include <cstddef>
#include <cstdint>

namespace arcsym::firmware {

/// Samples [first, end) of a path want the arc, at a wire-feed set point (0: weldctl's default).
struct ArcSegment {
  std::uint32_t first = 0;       ///< first sample of the segment
  std::uint32_t end = 0;         ///< one past its last sample
  double wire_feed_m_min = 0.0;  ///< set point [m/min]; 0: [power_source] wire_feed_m_min
};

/// Arc segments a path may have.
inline constexpr std::size_t kMaxArcSegments = 32;

}  // namespace arcsym::firmware
