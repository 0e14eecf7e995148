// weldctl.toml -> WeldctlConfig. Runs once at start-up, before the cycle, so it may allocate.
// Every problem is reported as "FILE:LINE: what is wrong", and unknown keys are errors too
// (a misspelt gain must not be silently ignored).
#pragma once

#include <string>

#include "arcsym/firmware/weldctl_config.hpp"

namespace arcsym::firmware {

struct ConfigResult {
  bool ok = false;
  std::string error;  ///< "file:line: reason" when !ok
  WeldctlConfig config;
};

ConfigResult load_config_file(const std::string& path);
ConfigResult parse_config(const std::string& text, const std::string& source_name);

}  // namespace arcsym::firmware
