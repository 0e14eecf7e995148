/// \file
/// weldctl --bench-cycle's report: the loop's timing histograms, the real-time set-up and the
/// run's outcome as one JSON file (read by the benchmark tools and docs/performance.md).
#pragma once

#include <cstdint>
#include <string>

#include "arcsym/firmware/controller_status.hpp"
#include "arcsym/firmware/cycle_loop.hpp"
#include "arcsym/firmware/realtime_setup.hpp"
#include "arcsym/firmware/weldctl_config.hpp"

namespace arcsym::firmware::app {

/// Writes the report to path; false when the file cannot be written.
bool write_json(const std::string& path, const WeldctlConfig& cfg, const LoopTiming& t,
                const RealtimeReport& rt, std::uint64_t heap, const ControllerStatus& st);

}  // namespace arcsym::firmware::app
