/// \file
/// weldctl's self-test (the post-update health check) and bench path: the streamed pipe-bride
/// feeder, its start configuration, the watcher that stops the run and the one-line verdict.
/// Part of the weldctl program: the watcher and the feeder run on ordinary threads beside the
/// cycle and neither allocates nor formats text while it runs.
#pragma once

#include <atomic>
#include <cstdint>

#include "arcsym/firmware/command_mailbox.hpp"
#include "arcsym/firmware/controller_status.hpp"
#include "arcsym/firmware/path_ring.hpp"
#include "arcsym/firmware/weldctl_app.hpp"
#include "arcsym/firmware/weldctl_config.hpp"

namespace arcsym::firmware::app {

/// The token of the self-test's (and the bench's) start command.
inline constexpr std::uint32_t kSelfTestStartToken = 1;
/// The token of the self-test watcher's stop command.
inline constexpr std::uint32_t kSelfTestStopToken = 2;

/// Bench feeder: streams pipe-bride samples into the ring until stop. The path speeds up from
/// rest over one second (a cosine ramp of the path parameter's rate), as a real weld does, so
/// the first cycles respect the acceleration limits.
void feed_pipe_bride(WeldPathRing& ring, const WeldctlConfig& cfg, const std::atomic<bool>& stop);

/// The configuration at the pipe-bride's first sample at the configured placement, solved from
/// the configured home pose (virtual joint 0); false when it is unreachable.
bool pipe_bride_start(const WeldctlConfig& cfg, Vec7& out);

/// What the self-test's watcher saw. Written by the watcher thread, read after it is joined.
struct SelfTestWatch {
  std::uint32_t samples_needed = 0;
  std::uint32_t approach_planned = 0;  ///< cycles
  double deadline_s = 0.0;             ///< from the cycle's start
  bool stop_posted = false;
  bool finished = false;  ///< idle again after the start, or fault
  bool deadline_passed = false;
  ControllerStatus at_deadline;
  bool interrupted = false;  ///< quit (a signal) before the run finished
};

/// The self-test's watcher, on an ordinary thread while the cycle runs (no heap, no text I/O):
/// posts the operator stop once enough samples were followed, ends the run once the controller
/// is idle again (or in fault), and gives up at the deadline (a stop, then at most two seconds
/// for it). Sets quit when it is done.
void watch_self_test(SelfTestWatch& w, const StatusBoard& board, CommandMailbox& mailbox,
                     std::atomic<bool>& quit);

/// The verdict: prints the one line and returns the exit status (0, 5 or 6).
int self_test_verdict(const WeldctlConfig& cfg, const AppOptions& opts, const SelfTestWatch& w,
                      const ControllerStatus& st, std::uint64_t heap);

}  // namespace arcsym::firmware::app
