/// \file
/// The cell file (TOML) -> Cell. Read once before anything moves, so it may allocate. Every problem
/// is one line "FILE:LINE: reason" (a URDF's own problems: "URDF: reason", naming the joint or
/// link), and unknown keys are errors. The format is described in docs/cells.md; the shipped
/// cells are in firmware/cells/.
/// Start-up only: reading allocates; errors are returned as values ("FILE:LINE: reason"), never
/// thrown.
#pragma once

#include <string>

#include "arcsym/cell/cell.hpp"
#include "arcsym/cell/urdf_reader.hpp"

namespace arcsym::cell {

/// A cell file read: the cell, or why it could not be read.
struct CellResult {
  bool ok = false;    ///< the file was read and the cell is valid
  std::string error;  ///< "file:line: reason" when !ok
  Cell cell;          ///< the cell (when ok)
};

/// Reads a cell file. A cell that names a URDF needs `urdf` (host programs pass
/// arcsym::urdf::read_urdf_chain); without one, such a cell is refused with the command that
/// turns it into a cell with the joints written out (`weldpath cell resolve`).
CellResult load_cell_file(const std::string& path, UrdfReader urdf = nullptr);

/// The same from text; relative paths in it (the URDF) are taken from `base_dir`.
CellResult parse_cell(const std::string& text, const std::string& source_name,
                      const std::string& base_dir, UrdfReader urdf = nullptr);

/// The cell as a cell file with the robot's joints written out ([[robot.joint]] origin, axis;
/// [robot.flange]) and every other value explicit: what `weldpath cell resolve` writes, so that
/// programs without a URDF reader (the target's) read exactly the robot the host resolved.
std::string resolved_cell_text(const Cell& cell);

/// What makes two cells the same cell to the controller and the planner: resolved_cell_text()
/// without its comments and names (the cell's name and description, the joints' names), so the
/// robot, torch, limits, theta_R, home and drives, every number to 17 digits. A URDF cell and
/// the cell `weldpath cell resolve` makes of it give the same text; so do the built-in Puma cell
/// and firmware/cells/puma560-torch.toml. Its SHA-256 is the cell's identity on the intake.
std::string cell_identity_text(const Cell& cell);

}  // namespace arcsym::cell
