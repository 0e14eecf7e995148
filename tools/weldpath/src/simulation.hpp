// Offline simulation of a weld: the core's per-cycle function run over whole turns of a path,
// and the figures the paper reads off its plots (joint ranges, limit margins, cyclicity).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/initial_configuration.hpp"
#include "weld_path.hpp"

namespace weldpath {

struct SimulationOptions {
  arcsym::ControllerConfig controller;  ///< strategy, gains, dt; theta_bar ignored for `mean`
  int turns = 1;
  arcsym::Pose placement;                    ///< part frame in the robot base frame
  arcsym::Vec7 seed = arcsym::Vec7::Zero();  ///< initial guess for the first pose's IK
  /// theta-bar for `mid` (default: the model's theta_R) or the first guess of the `mean`
  /// iteration (default: theta_R).
  std::optional<arcsym::Vec6> theta_bar;
  int mean_max_iterations = 60;  ///< eq. 8 fixed-point iteration bound
  double mean_tolerance = 1e-9;  ///< stop when theta_Lambda moves less than this [rad]
  /// 0: the plain eq. 8 iteration (theta-bar <- the last turn's mean, as the paper does it);
  /// m > 0 (at most 5): Anderson mixing over the last m steps, the same fixed point to the same
  /// tolerance in fewer turns (the placement search uses it; other bits than the plain one).
  int mean_acceleration = 0;
  double limit_margin = 0.0;  ///< margin the limits check demands [rad]
  /// Threads that take the path's samples before the cycles run (the cycles are one chain and
  /// run on the calling thread); the placement search, which runs candidates side by side,
  /// keeps 1.
  int threads = 1;
  /// Called after each mean-joint iteration (iteration, change) for a progress display.
  std::function<void(int, double)> on_mean_iteration;
};

/// One recorded cycle: state at the cycle's start and the tool frame it gives.
struct TrajectoryRow {
  double t = 0.0;
  arcsym::Vec7 theta = arcsym::Vec7::Zero();
  arcsym::Vec3 p = arcsym::Vec3::Zero();
  arcsym::Vec3 q = arcsym::Vec3::Zero();
};

struct JointFigures {
  arcsym::Vec6 range = arcsym::Vec6::Zero();       ///< max - min
  arcsym::Vec6 min_margin = arcsym::Vec6::Zero();  ///< closest approach to a limit
  arcsym::Vec6 min = arcsym::Vec6::Zero();
  arcsym::Vec6 max = arcsym::Vec6::Zero();
  double cyclic_error = 0.0;  ///< max_i |theta_i(end) - theta_i(start)|, joints 1-6
  double start_s = 0.0;       ///< run time of the first row [s]
  double end_s = 0.0;         ///< run time of the last row [s]
  bool ends_at_rest = false;  ///< the turn ends with the run's stop ramp
  bool limits_respected = true;
};

struct SimulationResult {
  arcsym::Strategy strategy = arcsym::Strategy::mid;
  arcsym::Vec6 theta_bar = arcsym::Vec6::Zero();
  int mean_iterations = 0;  ///< eq. 8 iterations used (mean strategy)
  bool mean_converged = false;
  arcsym::IkResult start;           ///< the first pose's configuration
  std::vector<TrajectoryRow> rows;  ///< turns * steps + 1 rows
  int steps_per_turn = 0;
  JointFigures whole;
  std::vector<JointFigures> per_turn;
  double max_position_error = 0.0;
  double max_axis_error = 0.0;
  double min_rcond = 1.0;
  int near_singular_cycles = 0;
  int bad_input_cycles = 0;
};

/// Runs the simulation; throws std::runtime_error with a one-line reason when it cannot start
/// (start pose unreachable, cycle not dividing the path's duration, ...).
SimulationResult simulate(const WeldPath& path, const SimulationOptions& options);

/// FNV-1a over the bytes of every trajectory value: equal checksums mean bit-identical runs.
std::uint64_t trajectory_checksum(const std::vector<TrajectoryRow>& rows);

arcsym::Strategy parse_strategy(const std::string& s);  ///< throws on an unknown name
std::vector<std::string> strategy_names();              ///< for command-line choices

}  // namespace weldpath
