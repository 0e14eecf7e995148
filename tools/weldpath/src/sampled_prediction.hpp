// A program's or a path file's five-DOF samples as the offline simulation runs them, started the
// way weldctl's validator starts them, so that what `simulate` predicts is what the cycle
// executes (to the bit from the same seed).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "path_files.hpp"
#include "simulation.hpp"
#include "weld_path.hpp"

namespace weldpath {

/// The samples (part frame, one per cycle dt) as a WeldPath whose first frame's roll about the
/// tool axis is the one weldctl's PathValidator chooses from the joints o.seed
/// (firmware::PathValidator::first_frame, with o.controller and o.placement); with strategy
/// none that also moves the start solve's seed, which o.seed becomes. A path whose last sample
/// repeats its first is closed (its turns chain) only for o.turns > 1: one turn is one pass of
/// every sample, as weldctl runs it. Throws std::runtime_error for no samples.
std::unique_ptr<WeldPath> sampled_prediction_path(const std::vector<PathPoint>& samples, double dt,
                                                  const std::string& name, SimulationOptions& o);

}  // namespace weldpath
