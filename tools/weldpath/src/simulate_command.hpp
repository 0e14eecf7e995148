// `weldpath simulate`: options, and the run that writes trajectory.csv, summary.json and plots.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace weldpath {

struct SimulateArgs {
  std::string path = "pipe-bride";  ///< pipe-bride, or a CSV / APT-CL file as `check` reads
  std::string cell;                 ///< cell file; empty: the built-in Puma cell
  double speed = 0.01;              ///< APT-CL travel speed [m/s]
  std::string strategy = "mid";
  int turns = 1;
  double period_s = 280.0;  ///< pipe-bride: duration of one turn
  double ramp_s = -1.0;     ///< pipe-bride: > 0 runs all turns as one pass from rest to rest;
                            ///< files: the ramps (< 0: 0.5 s)
  bool retime = false;      ///< files: slow a path shorter than its ramps down (else refuse it)
  double cycle_ms = 4.0;
  std::string out;
  std::string placement;
  std::string theta_bar;
  std::string seed;
  bool seed_from_drives = false;  ///< round the seed through the drives' encoders
  double k_null = 1.0;
  double gain = 0.0;
  double margin = 0.0;
  int mean_iterations = 60;
  bool no_plots = false;
  bool no_animation = false;  ///< the pictures without robot.gif
  bool quiet = false;
};

void add_simulate_command(CLI::App& app, SimulateArgs& args);

/// Returns the process exit status; throws std::runtime_error on a failure to report.
int run_simulate(const SimulateArgs& args);

}  // namespace weldpath
