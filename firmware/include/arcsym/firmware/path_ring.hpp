/// \file
/// PathRing: the fixed-capacity single-producer / single-consumer queue of path samples between
/// the intake thread (producer: validated samples, one per control cycle) and the cycle
/// (consumer: one sample per period), an SpscRing.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <cstddef>
#include <cstdint>

#include "arcsym/firmware/spsc_ring.hpp"
#include "arcsym/kinematics/path_sample.hpp"

namespace arcsym::firmware {

/// One cycle's worth of path: the desired frame and twist (robot base frame) and the index of
/// the sample in its path (for progress and telemetry).
struct RingSample {
  PathSample sample;             ///< the desired frame and twist (robot base frame)
  std::uint32_t index = 0;       ///< index of the sample in its path
  bool last = false;             ///< the path's final sample: after it the robot holds position
  bool arc = false;              ///< the sample lies on an arc segment: the arc burns along it
  float wire_feed_m_min = 0.0F;  ///< the segment's wire-feed set point [m/min] (0: default)
};

/// The ring of path samples between the intake and the cycle: a full ring is the intake's flow
/// control (it holds the sample back and retries), an empty one during a path is an underrun.
template <std::size_t Capacity>
using PathRing = SpscRing<RingSample, Capacity>;

/// The ring weldctl uses: 4096 cycles = 16.4 s of path at 4 ms.
inline constexpr std::size_t kPathRingCapacity = 4096;
/// The path ring weldctl uses.
using WeldPathRing = PathRing<kPathRingCapacity>;

}  // namespace arcsym::firmware
