// APT-CL cutter-location files, the neutral five-axis format CAM systems export: the tool
// moves through `GOTO/x,y,z,i,j,k` points (tip position, then the tool axis pointing from the
// tip towards the holder, as the torch's q). Read here:
//   GOTO/x,y,z[,i,j,k]   a point; without i,j,k the last axis (GOTO or TLAXIS) holds
//   TLAXIS/i,j,k         the axis for later three-value GOTOs
//   UNITS/MM | UNITS/INCHES   positions' unit from here on (default: millimetres, the usual
//                        unit of metric CAM output; say UNITS/INCHES otherwise)
//   $$ ...               comment to the end of the line; a line ending in a single '$'
//                        continues on the next
// Every other statement (FEDRAT/, RAPID, PARTNO, CUTTER/, SPINDL/, FINI, ...) is ignored.
#pragma once

#include <string>
#include <vector>

#include "path_files.hpp"

namespace weldpath {

struct AptPath {
  std::vector<PathPoint> points;  ///< metres, unit axes
  std::string units = "mm";       ///< of the last UNITS statement (or the default)
};

/// Throws std::runtime_error "FILE:LINE: reason".
AptPath read_aptcl(const std::string& file);

}  // namespace weldpath
