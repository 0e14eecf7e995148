/// \file
/// The whole of weldctl after argument parsing: bus-load check, drives, threads, the cycle,
/// the final report. Returns the process exit status.
/// Part of the weldctl program (not an installed library): start-up allocates (configuration,
/// threads), the cycle does not; nothing throws.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "arcsym/firmware/weldctl_config.hpp"

namespace arcsym::firmware {

/// weldctl's run options from its command line.
struct AppOptions {
  std::uint64_t max_cycles = 0;    ///< 0: until quit
  bool check_only = false;         ///< validate configuration and bus load, then return
  bool bench = false;              ///< timing run on a streamed pipe-bride path
  double bench_duration_s = 10.0;  ///< bench: how long the timing run lasts [s]
  std::string json_out;            ///< bench: where the histograms go
  std::string record_csv;          ///< executed trajectory, one row per cycle outside idle
  bool exit_after_run = false;     ///< quit once a path run has ended (idle or fault again)
  /// > 0: self-test of this many seconds (the post-update health check): no intake; the drives
  /// approach the pipe-bride start from where they are, follow the streamed path, stop, and
  /// one verdict line `weldctl: self-test passed: ...` or `weldctl: self-test failed: REASON`
  /// goes to stdout.
  double self_test_s = 0.0;
  /// > 0: the self-test's deadline [s] instead of its own (the approach and the path's time, plus
  /// 5 s and a quarter); a test on a slow emulated target waits for the outcome it asks for
  double self_test_deadline_s = 0.0;
};

/// Exit statuses:
///   0  done (self-test: passed)
///   2  bad configuration (self-test: the pipe-bride start is unreachable at the placement too)
///   3  bus load refused
///   4  the bus cannot be opened or the drives did not come up
///   5  the run ended in a fault (self-test: the controller entered fault, e.g. a drive fault, a
///      lost heartbeat, a following error)
///   6  self-test: any other failure (a supervisor stop such as a joint or velocity limit, a path
///      underrun, too few samples followed, the deadline passed, a heap allocation in the cycle,
///      an interrupt)
/// In self-test mode every failure, 2-4 included, also prints the `self-test failed:` line.
int run_weldctl(const WeldctlConfig& cfg, const AppOptions& opts, std::atomic<bool>& quit);

/// Prints the self-test's failure verdict, `weldctl: self-test failed: REASON`, as one line on
/// stdout (control characters in REASON become spaces) and flushes it.
void print_self_test_failure(const char* reason);

}  // namespace arcsym::firmware
