/// \file
/// Per-cycle trace of an executed run (commanded and actual joints), passed from the cycle to a
/// writer thread through a fixed ring, so the executed trajectory can be compared with the
/// offline prediction without any file I/O in the cycle.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <cstdint>

#include "arcsym/firmware/log_ring.hpp"

namespace arcsym::firmware {

/// One cycle of the executed trajectory, for weldctl --record.
struct TraceRecord {
  std::uint64_t cycle = 0;                        ///< the cycle
  ControllerState state = ControllerState::idle;  ///< the controller's state in it
  std::uint32_t path_index = 0;                   ///< path sample it followed
  std::array<double, 6> theta{};                  ///< commanded joints [rad]
  double virtual_joint = 0.0;                     ///< commanded virtual joint theta7 [rad]
  std::array<double, 6> actual{};                 ///< drive feedback [rad]
};

/// 16384 cycles: 65 s at 4 ms of slack for the writer.
using TraceRing = LogRing<16384, TraceRecord>;

}  // namespace arcsym::firmware
