// Assembly placement (the paper's eq. 11): where to put the part so that the mean-joint
// strategy's cyclic motion sits as close to the mid-joint position as possible and inside the
// joint limits, turn after turn.
//
// A candidate placement is judged by the real simulation: the eq. 8 fixed-point iteration for
// theta_Lambda at that placement, then `check_turns` consecutive turns of the mean-joint strategy
// from the IK start. The objective is |W^1/2 (theta_Lambda - theta_R)| (W_ii = 1/dev_i^2, the
// controller's weights); the constraints are reachability (the first pose's IK and every cycle),
// the tracking error bound, the joint limits with a margin on every checked turn, cyclicity from
// the second turn on (the virtual joint must wind once per turn, docs/reproduction.md), and a
// conditioning floor. The search minimises the objective plus a penalty that is 0 on feasible
// placements and >= kInfeasibleStep elsewhere, so any feasible placement beats any infeasible one.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "simulation.hpp"

namespace weldpath {

/// x, y, z [m] of the part frame's origin in the base frame, then yaw (about the base z), and
/// optionally roll and pitch [rad]: R = Rz(yaw) Ry(pitch) Rx(roll).
struct PlacementParams {
  double x = 0.0, y = 0.0, z = 0.0, yaw = 0.0, roll = 0.0, pitch = 0.0;
  std::array<double, 6> array() const { return {x, y, z, yaw, roll, pitch}; }
  static PlacementParams from_array(const std::array<double, 6>& a);
};

arcsym::Pose placement_pose(const PlacementParams& p);

/// Search box; roll and pitch are searched only when `tilt` is set (else held at lo == hi == 0).
struct PlacementBounds {
  PlacementParams lo{-0.4, -0.4, -0.3, -3.14159265358979, 0.0, 0.0};
  PlacementParams hi{0.4, 0.4, 0.5, 3.14159265358979, 0.0, 0.0};
  bool tilt = false;
};

/// "x0:x1,y0:y1,z0:z1,yaw0:yaw1[,roll0:roll1,pitch0:pitch1]" (m, rad); throws on a bad value.
PlacementBounds parse_bounds(const std::string& text);

inline constexpr double kInfeasibleStep = 10.0;     ///< penalty floor of an infeasible placement
inline constexpr double kUnreachablePenalty = 1e3;  ///< value of a placement that cannot run

/// The paper's theta_Lambda [pi/2, -pi/3, pi, 0, pi/3, 0] and 0 for the virtual joint: the IK
/// seed `weldpath simulate` uses, so both commands start from the same configuration.
arcsym::Vec7 paper_seed();

/// What the search minimises on feasible placements.
enum class PlaceObjective {
  distance,  ///< eq. 11: |W^1/2 (theta_Lambda - theta_R)| (the paper's, the default)
  margin,    ///< minus the smallest joint-limit margin over all checked turns [rad]
};

struct PlaceOptions {
  PlaceObjective objective = PlaceObjective::distance;
  /// Controller (gains, weights, model) for every run; strategy and dt are set per run.
  arcsym::ControllerConfig controller;
  arcsym::Vec7 seed = paper_seed();  ///< IK seed of the first pose
  double search_cycle_s = 0.040;     ///< cycle of the search's simulations (coarse)
  double verify_cycle_s = 0.004;     ///< cycle of the final check
  int check_turns = 10;              ///< consecutive turns simulated per candidate
  double margin = 0.1;               ///< joint-limit margin demanded on every turn [rad]
  double cyclic_tolerance = 1e-6;    ///< cyclic error bound from the second turn on [rad]
  /// The search demands a little more than the answer must show, since its optimum lies on a
  /// constraint and the fine cycle moves it slightly: margin + slack, cyclic tolerance / 10.
  double search_margin_slack = 0.01;
  int verify_candidates = 3;  ///< best distinct feasible search points tried at the fine cycle
  /// Tracking bounds: coarse ones for the search cycle, the project's for the verify cycle.
  double search_max_position_error = 1e-3, search_max_axis_error = 1e-3;
  double verify_max_position_error = 1e-6, verify_max_axis_error = 1e-6;
  double rcond_floor = 1e-3;  ///< conditioning floor (the controller's near-singular threshold)
  int mean_max_iterations =
      300;  ///< the fixed point contracts slowly at some placements (0.85 per iteration)
  double search_mean_tolerance = 1e-6;  ///< theta_Lambda accuracy of the search (~1e-5 rad)
  /// Anderson mixing depth of the search's eq. 8 iteration (SimulationOptions::
  /// mean_acceleration; 0: the plain iteration). The fine-cycle check always iterates plainly.
  int search_mean_acceleration = 3;
  double verify_mean_tolerance = 1e-9;  ///< and of the final check (weldpath simulate's default)
  PlacementBounds bounds;
  PlacementParams start;   ///< the search's first start (default: the paper's placement)
  int lattice_points = 3;  ///< per searched dimension, for the deterministic pre-scan
  int max_evals = 200;     ///< bound on search evaluations (lattice + local search)
  int jobs = 1;  ///< threads for the lattice and the heat map (results do not depend on it)
  /// Work run on a thread of its own while the answer is checked at the fine cycle, given the
  /// search's best placement (the answer unless that check moves it): the heat map around it.
  std::function<void(const PlacementParams&)> during_verify;
  /// Progress: (phase, evaluations so far, budget, best value so far, last evaluation).
  std::function<void(const std::string&, int, int, double, double)> on_progress;
};

struct PlacementEvaluation {
  PlacementParams params;
  double cycle_s = 0.0;
  bool reachable = false;  ///< the simulation ran (IK of the first pose converged)
  std::string reason;      ///< why the placement is infeasible (empty when feasible)
  arcsym::Vec6 theta_lambda = arcsym::Vec6::Zero();  ///< on the chosen 2 pi branches
  arcsym::Vec6 branch_shift = arcsym::Vec6::Zero();  ///< multiples of 2 pi added per joint
  double objective = 0.0;                            ///< |W^1/2 (theta_Lambda - theta_R)|
  double penalty = 0.0;                              ///< 0 when feasible
  /// (objective, or -min_margin under PlaceObjective::margin) + penalty: what the search
  /// minimises
  double value = 0.0;
  bool feasible = false;
  bool mean_converged = false;
  int mean_iterations = 0;
  double min_margin = 0.0;  ///< over all joints and all checked turns [rad]
  arcsym::Vec6 joint_min_margin = arcsym::Vec6::Zero();
  int turns_within_limits = 0;        ///< consecutive turns from the start inside limits - margin
  std::vector<double> cyclic_errors;  ///< per checked turn
  std::vector<double> turn_min_margins;
  /// Mean of joints 1-6 over the last checked turn: eq. 8 of the settled motion (equals
  /// theta_lambda when the motion is cyclic from the start).
  arcsym::Vec6 last_turn_mean = arcsym::Vec6::Zero();
  double max_position_error = 0.0, max_axis_error = 0.0, min_rcond = 0.0;
  double wall_time_s = 0.0;
};

enum class Stage { search, verify };  ///< which cycle and tracking bounds a check uses

/// Simulate the mean-joint strategy at `p` (search or verify cycle) and judge it. Never throws
/// for an unreachable or failing placement (it is reported as such).
///
/// Revolute joints repeat every 2 pi, and shifting both theta and theta-bar of one joint by 2 pi
/// shifts the whole mean-joint run by exactly that (z depends on theta - theta-bar only), so each
/// joint's motion may sit on any of its 2 pi branches; the wider joints (6: +-266 deg) have two.
/// The evaluation picks, per joint, the branch with the largest limit margin (then the one
/// nearest theta_R) and reports theta_Lambda and the margins on it; `first_guess` (=
/// theta_lambda) makes `weldpath simulate` start on that branch. `first_guess` here seeds the
/// eq. 8 iteration (default theta_R).
PlacementEvaluation evaluate_placement(const WeldPath& path, const PlaceOptions& o,
                                       const PlacementParams& p, Stage stage = Stage::search,
                                       const arcsym::Vec6* first_guess = nullptr);

/// The SimulationOptions evaluate_placement uses (so `weldpath simulate` can repeat a check).
SimulationOptions placement_simulation_options(const PlaceOptions& o, const PlacementParams& p,
                                               double cycle_s, int turns, double mean_tolerance);

/// |W^1/2 (theta - theta_R)| with the controller's weights.
double placement_objective(const arcsym::ControllerConfig& c, const arcsym::Vec6& theta_lambda);

struct PlaceResult {
  PlacementEvaluation best;      ///< the answer, as the search judged it (search cycle)
  PlacementEvaluation verified;  ///< the same placement at the verify cycle
  int verify_attempts = 0;       ///< search candidates checked at the fine cycle, best first
  int evaluations = 0;
  std::string algorithm;                     ///< what ran, for placement.json
  std::vector<PlacementEvaluation> history;  ///< every search evaluation, in order
  double wall_time_s = 0.0;
};

/// Deterministic search: a lattice pre-scan of the box, then NLopt's bounded Nelder-Mead from
/// the best lattice points (and the start) on the penalised objective; every evaluation
/// counts against max_evals. Throws std::runtime_error (one line) when no evaluated placement
/// could even be simulated (the path is out of reach everywhere in the box).
PlaceResult optimise_placement(const WeldPath& path, const PlaceOptions& o);

/// Objective over an nx x ny grid of x, y (the box's) at `at`'s other coordinates, row-major
/// (y outer); evaluated at the search cycle with `jobs` threads.
std::vector<PlacementEvaluation> objective_grid(const WeldPath& path, const PlaceOptions& o,
                                                const PlacementParams& at, int nx, int ny);

}  // namespace weldpath
