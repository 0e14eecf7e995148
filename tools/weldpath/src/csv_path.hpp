// CSV weld paths: a header `t,px,py,pz,qx,qy,qz`, then one row per point: time [s], tip
// position [m] and tool axis (any length > 0; normalised here), part frame. Lines starting
// with '#' and blank lines are skipped.
#pragma once

#include <string>
#include <vector>

#include "path_files.hpp"

namespace weldpath {

/// Throws std::runtime_error "FILE:LINE: reason" (bad header, count, number, time order, axis).
std::vector<TimedPoint> read_csv_path(const std::string& file);

}  // namespace weldpath
