// `weldpath place`: search the part's placement (the paper's eq. 11) and write placement.json,
// objective.png (heat map over x, y at the best height and yaw), objective.csv and history.csv.
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "place_optimizer.hpp"

namespace weldpath {

struct PlaceArgs {
  std::string path = "pipe-bride";
  std::string cell;  ///< cell file (empty: the built-in Puma cell)
  std::string out;
  double margin = 0.1;
  int max_evals = 200;
  std::string bounds;  ///< empty: the default box (PlacementBounds)
  bool tilt = false;   ///< also search roll and pitch in [-tilt_range, tilt_range]
  double tilt_range = 0.3;
  std::string start = "0,0,0,0";
  int turns = 10;
  double search_cycle_ms = 40.0;
  double verify_cycle_ms = 4.0;
  double rcond_floor = 1e-3;
  double k_null = 1.0;           ///< null-space gain k of h = -k grad z, as simulate --k-null
  double max_tip_error = 1e-6;   ///< tracking bound of the verify run [m]
  double max_axis_error = 1e-6;  ///< [rad]
  int lattice = 3;
  int heatmap = 15;
  int jobs = 0;                        ///< 0: hardware threads, at most 4
  std::string objective = "distance";  ///< distance (eq. 11) or margin
  int search_mixing = 3;  ///< Anderson depth of the search's eq. 8 iteration (0: plain)
  bool quiet = false;
  bool progress = false;  ///< the progress bar even when stderr is not a terminal
};

void add_place_command(CLI::App& app, PlaceArgs& args);

/// The weld path named on the command line: the built-in pipe-bride (path files join here when
/// their loaders land). Throws std::runtime_error on an unknown name.
std::unique_ptr<WeldPath> load_place_path(const std::string& name);

/// Exit status 0 when the verified placement is feasible, 3 when the best found is not (the
/// files are written either way); throws std::runtime_error (one line) on failure.
int run_place(const PlaceArgs& args);

/// placement.json of a result (also what `weldpath simulate --placement FILE` reads).
nlohmann::json placement_json(const PlaceResult& r, const PlaceOptions& o,
                              const std::string& path_name, const std::string& cell_name = "");

}  // namespace weldpath
