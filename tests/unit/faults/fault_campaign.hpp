// The randomised fault campaign: for one seed, draw a weld and a schedule of faults, run the real
// controller, supervisor and cycle exchange (WeldController, supervisor.cpp, CycleExchange)
// against the simulated drives on simulated time, and check after every cycle:
//   - no joint is commanded beyond its limit minus the margin (a joint parked outside the band
//     may only move back towards it);
//   - no commanded joint rate beyond its velocity limit, no change of rate beyond the
//     acceleration limit while the drives follow the commands;
//   - every stop reaches its defined state within its bound: a controlled stop comes to rest
//     (idle) within the cycles its deceleration needs from the rate it started at, a quick stop
//     has every drive quick-stopped (or faulted) by the next cycle, a fault is noticed within
//     its detection bound (one cycle; the heartbeat consumer time for a silent node);
//   - the reason is reported: the controller's last stop and a stop record in its log name the
//     reason of the first fault that took effect; no fault reason without a fault behind it.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace arcsym::faults {

enum class FaultType : std::uint8_t {
  node_silent,         // a drive stops answering (heartbeat and TPDOs)
  tpdo_loss,           // TPDOs lost at a rate
  delayed_frames,      // feedback late by whole cycles
  emcy,                // a drive reports an emergency and faults
  bus_off,             // an error frame: bus-off
  transport,           // the CAN interface goes away
  following_error,     // an axis stops following its command
  host_disconnect,     // the host goes mid-stream: the intake stops the run (host lost)
  host_stops_reading,  // the host reads no replies: the intake drops it once its buffer is full
  underrun,            // the host streams slower than the cycle consumes
  count_
};
inline constexpr std::size_t kFaultTypes = static_cast<std::size_t>(FaultType::count_);
const char* to_string(FaultType t);

/// Reasons as the controller names them (StopReason as text), counted.
inline constexpr std::size_t kReasons = 16;

struct SeedResult {
  std::uint64_t seed = 0;
  bool ok = true;
  std::string failure;                              ///< the first invariant broken, with its cycle
  std::string weld;                                 ///< what was drawn, one line
  std::array<std::uint32_t, kFaultTypes> faults{};  ///< drawn per type
  std::array<std::uint32_t, kReasons> stops{};      ///< stop records per StopReason value
  std::uint64_t cycles = 0;
  double min_band_margin_rad = 1e9;     ///< smallest distance of a command inside its band
  double max_velocity_ratio = 0.0;      ///< largest |rate| / limit
  double max_accel_ratio = 0.0;         ///< largest |change of rate| / limit, drives following
  double max_stop_ratio = 0.0;          ///< controlled stop: cycles to rest / bound
  std::uint32_t max_detect_cycles = 0;  ///< fault injected to controller in fault
};

SeedResult run_seed(std::uint64_t seed, bool verbose);

}  // namespace arcsym::faults
