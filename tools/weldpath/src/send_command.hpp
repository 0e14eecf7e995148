// `weldpath send`: feed a path to weldctl over the intake protocol and follow the run
// (progress on stderr, faults, the run's end).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace weldpath {

struct SendArgs {
  std::string to = "127.0.0.1:5555";
  std::string key;  ///< the intake's key file (weldctl's server.key_file); empty: none
  std::string path = "pipe-bride";  ///< pipe-bride, a .csv / APT-CL file or a program (.toml)
  std::string cell;                 ///< programs: the cell weldctl runs (empty: the built-in)
  double period_s = 280.0;          ///< pipe-bride: one turn [s]
  int turns = 1;
  double ramp_s = -1.0;  ///< < 0: pipe-bride 0, files 0.5 s
  bool retime = false;   ///< files: slow a path shorter than its ramps down (else refuse it)
  double speed = 0.01;   ///< APT-CL travel speed [m/s]
  int telemetry_ms = 100;
  bool quiet = false;
};

void add_send_command(CLI::App& app, SendArgs& args);

/// 0: the path completed; 1: rejected, stopped or faulted (the reason is printed).
int run_send(const SendArgs& args);

}  // namespace weldpath
