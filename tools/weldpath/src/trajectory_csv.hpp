// trajectory.csv: t,theta1..theta7,px,py,pz,qx,qy,qz, one row per cycle, shortest round-trip
// decimal form of each double (so the file carries the exact bits of the run).
#pragma once

#include <string>
#include <vector>

#include "simulation.hpp"

namespace weldpath {

/// Writes the rows; throws std::runtime_error naming the file when it cannot.
void write_trajectory_csv(const std::string& file, const std::vector<TrajectoryRow>& rows);

/// The same file holding only rows[pick[0]], rows[pick[1]], ... (each index < rows.size()).
void write_trajectory_csv(const std::string& file, const std::vector<TrajectoryRow>& rows,
                          const std::vector<std::size_t>& pick);

}  // namespace weldpath
