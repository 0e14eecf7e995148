// `weldpath config`: a weldctl.toml for a cell and a placement, written from a template (the
// shipped firmware/config/weldctl.toml) with the template's comments and layout kept: the part's
// placement (numbers, or the placement.json `weldpath place` wrote, whose theta_Lambda becomes
// theta_bar for the mean-joint strategy), the strategy, theta_bar, k, the cell file, and any
// other key with --set / --unset. The result is read back with weldctl's own reader before it
// is written, so a file weldctl would refuse is never written.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace weldpath {

struct ConfigArgs {
  std::string from;       ///< the template
  std::string out;        ///< empty: standard output
  std::string cell;       ///< [cell] file, as weldctl is to read it
  std::string placement;  ///< x,y,z,yaw[,roll,pitch] or a placement.json
  std::string strategy;
  std::string theta_bar;
  std::string k_null;
  std::vector<std::string> set;    ///< section.key=value
  std::vector<std::string> unset;  ///< section.key
};

void add_config_command(CLI::App& app, ConfigArgs& args);
int run_config(const ConfigArgs& args);

}  // namespace weldpath
