/// \file
/// LogRing: fixed-size log records from the cycle to a non-real-time thread that formats and
/// writes them. The cycle never formats text and never blocks; a full ring counts a drop.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "arcsym/firmware/controller_status.hpp"
#include "arcsym/firmware/spsc_ring.hpp"

namespace arcsym::firmware {

/// What a log record reports.
enum class LogKind : std::uint8_t {
  state_change,  ///< a = old state, b = new state
  /// a = stop reason; b = node of a drive fault or lost heartbeat (0 or 0xFF: none); code = its
  /// EMCY code, or for a bus error the CAN error class (0: the transport itself failed); value =
  /// the offending figure; phase = where the run was
  stop,
  drive_fault,      ///< a = node, code = EMCY code, b = fault kind
  path_started,     ///< code = path length
  path_done,        ///< code = samples executed, value = max tip error [m]
  command_refused,  ///< a = command, b = state it came in
  /// the arc's sequence changed: a = new ArcState, b = old one, code = path index, value =
  /// the welding current the source reported [A]
  arc,
};

/// Where a run was when a record was made (stop records say whether it was the approach).
enum class RunPhase : std::uint8_t { none, approach, path };

/// One event of the cycle for the log writer (fields by kind, see LogKind).
struct LogRecord {
  std::uint64_t cycle = 0;               ///< cycle of the event
  LogKind kind = LogKind::state_change;  ///< what happened
  std::uint8_t a = 0;                    ///< first small argument (see LogKind)
  std::uint8_t b = 0;                    ///< second small argument (see LogKind)
  std::uint32_t code = 0;                ///< a code (see LogKind)
  double value = 0.0;                    ///< a figure (see LogKind)
  RunPhase phase = RunPhase::none;       ///< where the run was
};

/// An SpscRing whose producer never waits: a full ring counts a drop instead.
template <std::size_t Capacity, typename Record = LogRecord>
class LogRing {
 public:
  /// Producer: queues r, or counts a drop when the ring is full (never blocks).
  void push(const Record& r) {
    if (!ring_.push(r)) dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  /// Consumer: false when empty, else the oldest record into out.
  bool pop(Record& out) { return ring_.pop(out); }
  /// Records dropped because the ring was full.
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  SpscRing<Record, Capacity> ring_;
  std::atomic<std::uint64_t> dropped_{0};
};

/// The cycle's event log: 1024 records.
using WeldLogRing = LogRing<1024>;

}  // namespace arcsym::firmware
