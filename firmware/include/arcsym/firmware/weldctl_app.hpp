// The whole of weldctl after argument parsing: bus-load check, drives, threads, the cycle,
// the final report. Returns the process exit status.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "arcsym/firmware/weldctl_config.hpp"

namespace arcsym::firmware {

struct AppOptions {
  std::uint64_t max_cycles = 0;  ///< 0: until quit
  bool check_only = false;       ///< validate configuration and bus load, then return
  bool bench = false;            ///< timing run on a streamed pipe-bride path
  double bench_duration_s = 10.0;
  std::string json_out;         ///< bench: where the histograms go
  std::string record_csv;       ///< executed trajectory, one row per cycle outside idle
  bool exit_after_run = false;  ///< quit once a path run has ended (idle or fault again)
};

/// Exit statuses: 0 done, 2 bad configuration, 3 bus load refused, 4 bring-up failed,
/// 5 the run ended in a fault.
int run_weldctl(const WeldctlConfig& cfg, const AppOptions& opts, std::atomic<bool>& quit);

}  // namespace arcsym::firmware
