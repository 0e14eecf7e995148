/// \file
/// weldctl.toml -> WeldctlConfig. Runs once at start-up, before the cycle, so it may allocate.
/// Every problem is reported as "FILE:LINE: what is wrong", and unknown keys are errors too
/// (a misspelt gain must not be silently ignored).
/// Start-up only: reading allocates; errors are returned as values ("FILE:LINE: reason"), never
/// thrown.
#pragma once

#include <string>

#include "arcsym/cell/cell.hpp"
#include "arcsym/cell/urdf_reader.hpp"
#include "arcsym/firmware/weldctl_config.hpp"

namespace arcsym::firmware {

/// A weldctl.toml read: the configuration, or why it could not be read.
struct ConfigResult {
  bool ok = false;       ///< the file was read and the configuration is valid
  std::string error;     ///< "file:line: reason" when !ok
  WeldctlConfig config;  ///< the configuration (when ok)
};

/// The cell weldctl runs, and the supervisor's speed bounds set to its drive ratings (which
/// weldctl.toml's [supervision] may lower, never raise).
void apply_cell(const cell::Cell& cell, WeldctlConfig& c);

/// `urdf` reads a cell that names a URDF ([cell] file = ...); the static target programs pass none.
ConfigResult load_config_file(const std::string& path, cell::UrdfReader urdf = nullptr);
/// Relative paths in the text ([cell] file) are taken from the directory of `source_name`.
ConfigResult parse_config(const std::string& text, const std::string& source_name,
                          cell::UrdfReader urdf = nullptr);

}  // namespace arcsym::firmware
