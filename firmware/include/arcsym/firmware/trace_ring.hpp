// Per-cycle trace of an executed run (commanded and actual joints), passed from the cycle to a
// writer thread through a fixed ring, so the executed trajectory can be compared with the
// offline prediction without any file I/O in the cycle.
#pragma once

#include <array>
#include <cstdint>

#include "arcsym/firmware/log_ring.hpp"

namespace arcsym::firmware {

struct TraceRecord {
  std::uint64_t cycle = 0;
  ControllerState state = ControllerState::idle;
  std::uint32_t path_index = 0;
  std::array<double, 6> theta{};
  double virtual_joint = 0.0;
  std::array<double, 6> actual{};
};

/// 16384 cycles: 65 s at 4 ms of slack for the writer.
using TraceRing = LogRing<16384, TraceRecord>;

}  // namespace arcsym::firmware
