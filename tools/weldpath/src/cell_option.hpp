// --cell FILE, the robot, torch and drives every weldpath command works on (default: the
// built-in Puma cell of the paper, the same as firmware/cells/puma560-torch.toml), read with the
// firmware's cell reader and, for a cell that names a URDF, urdfdom.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "arcsym/cell/cell.hpp"
#include "arcsym/kinematics/controller.hpp"

namespace weldpath {

void add_cell_option(CLI::App* command, std::string& cell_file);

/// The cell of --cell (empty: the built-in one); throws std::runtime_error with the reader's
/// "FILE:LINE: reason".
arcsym::cell::Cell load_cell(const std::string& cell_file);

/// The cell's home pose with the virtual joint at 0: the first IK's default seed.
arcsym::Vec7 home_seed(const arcsym::cell::Cell& cell);

/// `joints` as weldctl reads them back from the cell's drives: each robot joint rounded to its
/// encoder's counts (the virtual joint as it is). weldctl holds the drives where they report
/// they are and solves a path's start from that command, so a prediction seeded here is the
/// executed run bit for bit (a seed half a count away converges to a start that is not).
arcsym::Vec7 as_read_from_drives(const arcsym::cell::Cell& cell, const arcsym::Vec7& joints);

}  // namespace weldpath
