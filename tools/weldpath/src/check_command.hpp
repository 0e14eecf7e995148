// `weldpath check`: validate and dry-run a path offline with the firmware's own validator
// (arcsym::firmware::PathValidator, the code weldctl runs on every path it accepts), then
// report reachability, limit margins, rates and, for a closed path, how many turns fit.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace weldpath {

struct CheckArgs {
  std::string path;    ///< pipe-bride, or a .csv / APT-CL file
  std::string cell;    ///< cell file (empty: the built-in Puma cell)
  std::string config;  ///< weldctl.toml: judge with exactly weldctl's configuration
  double cycle_ms = 4.0;
  std::string placement;
  std::string strategy = "mid";
  double margin = -1.0;     ///< < 0: weldctl's default supervision margin
  double speed = 0.01;      ///< APT-CL travel speed [m/s]
  double ramp_s = -1.0;     ///< < 0: 0 for the pipe-bride (the paper's run), 0.5 s for files
  bool retime = false;      ///< files: slow a path shorter than its ramps down (else refuse it)
  double period_s = 280.0;  ///< pipe-bride: one turn [s]
  int turns = 1;            ///< pipe-bride: turns in the run
  int max_turns = 3;        ///< closed paths: turns tried for "turns possible"
};

void add_check_command(CLI::App& app, CheckArgs& args);

/// 0: the path would be accepted; 1: rejected (the reason is printed).
int run_check(const CheckArgs& args);

}  // namespace weldpath
