/// \file
/// CycleLoop: the hard-timed part of weldctl. At each absolute deadline (clock_nanosleep on
/// CLOCK_MONOTONIC, TIMER_ABSTIME) it exchanges frames with the drives (publishing the targets
/// computed in the previous period, so they leave at a fixed phase), runs one WeldController
/// tick, records wake-up latency and compute time, and publishes the status. No heap, no
/// blocking call but the sleep, no text I/O.
/// Part of the weldctl program (not an installed library). Nothing here allocates or throws in the
/// cycle.
#pragma once

#include <atomic>
#include <cstdint>

#include "arcsym/firmware/timing_histogram.hpp"
#include "arcsym/firmware/trace_ring.hpp"
#include "arcsym/firmware/weld_controller.hpp"

namespace arcsym::firmware {

/// The process's heap calls, which the loop reports per run: defined by the program that links
/// the loop (weldctl: heap_counter.cpp, counting every malloc; a test: its own counter).
extern std::atomic<std::uint64_t> g_heap_calls;

/// Timing of weldctl's hard-timed loop.
struct LoopTiming {
  TimingHistogram latency;            ///< wake-up minus deadline
  TimingHistogram compute;            ///< wake-up to the end of the cycle's work
  std::uint64_t overruns = 0;         ///< cycles whose work ended past the next deadline
  std::uint64_t missed_releases = 0;  ///< deadlines skipped after overruns
  std::uint64_t cycles = 0;           ///< cycles run
};

/// One exchange of the cycle, without its timing: publish the targets, read the feedback and the
/// oldest queued fault (a transport failure becomes a bus error, once), run one controller tick
/// and quick-stop the drives when it asks. CycleLoop runs it at every deadline; the fault
/// campaign (tests/unit/faults) runs it on simulated time.
class CycleExchange {
 public:
  /// An exchange on `bus` driving `controller`; both must outlive it.
  CycleExchange(hal::DriveBus& bus, WeldController& controller);
  /// The next targets are the controller's commanded joints (after WeldController::enable).
  void hold_commanded();
  /// `now_ns` stamps a transport failure's event. Returns what the tick published.
  TickOutput step(std::int64_t now_ns);
  /// The targets the next step publishes [rad].
  const hal::JointVector& targets() const { return targets_; }

 private:
  hal::DriveBus& bus_;
  WeldController& ctl_;
  hal::JointVector targets_{};
  bool bus_failed_ = false;
};

/// weldctl's hard-timed loop: clock_nanosleep to each absolute deadline, one CycleExchange step per
/// period, the status published. No heap and no exceptions in run().
class CycleLoop {
 public:
  /// `trace`, when given, receives one record per cycle from the first run on.
  CycleLoop(hal::DriveBus& bus, WeldController& controller, StatusBoard& board,
            std::int64_t period_ns, TraceRing* trace = nullptr);

  /// Runs until `quit` is set or `max_cycles` cycles have run (0: no count bound).
  void run(const std::atomic<bool>& quit, std::uint64_t max_cycles);

  /// The loop's timing so far.
  const LoopTiming& timing() const { return timing_; }
  /// Heap calls counted while run() ran (must be 0).
  std::uint64_t heap_calls_during_run() const { return heap_during_; }

 private:
  WeldController& ctl_;
  CycleExchange exchange_;
  StatusBoard& board_;
  std::int64_t period_ns_;
  TraceRing* trace_;
  bool tracing_ = false;
  LoopTiming timing_;
  std::uint64_t heap_during_ = 0;
};

}  // namespace arcsym::firmware
