// The placement optimiser: objective and theta_Lambda agree with the simulation, the 2 pi branch
// choice is a real mean-joint run, the search is deterministic and bounded, and an unreachable
// box gives one clear line.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cli_values.hpp"
#include "place_optimizer.hpp"

namespace weldpath {
namespace {

constexpr double kPi = std::numbers::pi;

/// Coarse and short: 70 ms cycles (4000 per turn), 3 turns per candidate.
PlaceOptions fast_options() {
  PlaceOptions o;
  o.search_cycle_s = 0.070;
  o.verify_cycle_s = 0.040;
  o.check_turns = 3;
  o.margin = 0.0;
  o.verify_max_position_error = 1e-3;  // the "verify" cycle is coarse too here
  o.verify_max_axis_error = 1e-3;
  o.jobs = 1;
  return o;
}

TEST(Placement, PoseConventionIsTheCommandLinesOne) {
  const PlacementParams p{0.1, -0.2, 0.3, 0.4, 0.05, -0.07};
  const arcsym::Pose a = placement_pose(p);
  const arcsym::Pose b = parse_placement("0.1,-0.2,0.3,0.4,0.05,-0.07");
  EXPECT_LT((a.R - b.R).norm(), 1e-15);
  EXPECT_LT((a.p - b.p).norm(), 1e-15);
  // Yaw only: the four-number form.
  const arcsym::Pose c = parse_placement("0,0,0,1.5");
  EXPECT_NEAR(c.R(0, 0), std::cos(1.5), 1e-15);
  EXPECT_NEAR(c.R(1, 0), std::sin(1.5), 1e-15);
  EXPECT_THROW(parse_placement("1,2,3"), std::invalid_argument);
}

TEST(Placement, ParsesBounds) {
  const PlacementBounds b = parse_bounds("-0.1:0.2,0:0,-1:1,-3:3");
  EXPECT_DOUBLE_EQ(b.lo.x, -0.1);
  EXPECT_DOUBLE_EQ(b.hi.x, 0.2);
  EXPECT_DOUBLE_EQ(b.hi.y, 0.0);
  EXPECT_FALSE(b.tilt);
  EXPECT_TRUE(parse_bounds("0:1,0:1,0:1,0:1,-0.1:0.1,-0.2:0.2").tilt);
  EXPECT_THROW(parse_bounds("0:1,0:1,0:1"), std::runtime_error);
  EXPECT_THROW(parse_bounds("1:0,0:1,0:1,0:1"), std::runtime_error);
  EXPECT_THROW(parse_bounds("a:1,0:1,0:1,0:1"), std::invalid_argument);
}

TEST(Placement, ObjectiveIsTheWeightedDistanceOfTheSimulatedThetaLambda) {
  const auto path = make_pipe_bride();
  const PlaceOptions o = fast_options();
  const PlacementParams p{0.2, 0.0, 0.2, 0.0};
  const PlacementEvaluation e = evaluate_placement(*path, o, p);
  ASSERT_TRUE(e.reachable) << e.reason;
  ASSERT_TRUE(e.mean_converged);
  EXPECT_DOUBLE_EQ(e.objective, placement_objective(o.controller, e.theta_lambda));
  // Each joint is within objective * dev_i of theta_R: a small objective means theta_Lambda ~
  // theta_R joint by joint (eq. 11).
  const arcsym::Vec6 dev = o.controller.allowable_deviation;
  for (int i = 0; i < 6; ++i)
    EXPECT_LE(std::abs(e.theta_lambda(i) - o.controller.model.theta_R(i)),
              e.objective * dev(i) + 1e-12);
  // The simulation, seeded with the reported theta_Lambda, lands on the same fixed point and
  // the same margins (the branch choice is a real run, not a relabelling).
  SimulationOptions so = placement_simulation_options(o, p, o.search_cycle_s, o.check_turns, 1e-9);
  so.theta_bar = e.theta_lambda;
  const SimulationResult r = simulate(*path, so);
  EXPECT_LT((r.theta_bar - e.theta_lambda).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((r.whole.min_margin - e.joint_min_margin).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_NEAR(placement_objective(o.controller, r.theta_bar), e.objective, 1e-4);
}

TEST(Placement, FeasibilityFollowsTheMarginAndTheTurns) {
  const auto path = make_pipe_bride();
  PlaceOptions o = fast_options();
  // The paper's placement: the mean-joint motion leaves the joint-4 and 6 limits (reproduction.md).
  const PlacementEvaluation paper = evaluate_placement(*path, o, PlacementParams{});
  ASSERT_TRUE(paper.reachable);
  EXPECT_FALSE(paper.feasible);
  EXPECT_GE(paper.penalty, kInfeasibleStep);
  EXPECT_LT(paper.min_margin, 0.0);
  EXPECT_EQ(paper.turns_within_limits, 0);
  EXPECT_FALSE(paper.reason.empty());
  // A placement whose cyclic motion fits with 0 margin, but not with 0.5 rad.
  const PlacementParams good{0.2, 0.0, 0.2, 0.0};
  const PlacementEvaluation ok = evaluate_placement(*path, o, good);
  EXPECT_TRUE(ok.feasible) << ok.reason;
  EXPECT_EQ(ok.penalty, 0.0);
  EXPECT_EQ(ok.value, ok.objective);
  EXPECT_EQ(ok.turns_within_limits, o.check_turns);
  for (std::size_t j = 1; j < ok.cyclic_errors.size(); ++j) EXPECT_LT(ok.cyclic_errors[j], 1e-6);
  o.margin = 0.5;
  const PlacementEvaluation tight = evaluate_placement(*path, o, good);
  EXPECT_FALSE(tight.feasible);
  EXPECT_EQ(tight.turns_within_limits, 0);
  EXPECT_GT(tight.value, ok.value + kInfeasibleStep);
}

TEST(Placement, SearchIsDeterministicBoundedAndIndependentOfThreads) {
  const auto path = make_pipe_bride();
  PlaceOptions o = fast_options();
  o.bounds = parse_bounds("0.1:0.3,-0.05:0.05,0.15:0.25,-0.2:0.2");
  o.start = {0.2, 0.0, 0.2, 0.0};
  o.max_evals = 12;
  o.lattice_points = 1;
  const PlaceResult a = optimise_placement(*path, o);
  o.jobs = 2;
  const PlaceResult b = optimise_placement(*path, o);
  EXPECT_LE(a.evaluations, o.max_evals);
  ASSERT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.best.params.array(), b.best.params.array());
  EXPECT_EQ(a.best.value, b.best.value);
  EXPECT_EQ(a.verified.theta_lambda, b.verified.theta_lambda);
  for (std::size_t i = 0; i < a.history.size(); ++i)
    EXPECT_EQ(a.history[i].value, b.history[i].value) << "evaluation " << i;
  // The start comes first and the best is the minimum of everything evaluated.
  EXPECT_EQ(a.history.front().params.array(), o.start.array());
  for (const PlacementEvaluation& e : a.history) EXPECT_GE(e.value, a.best.value);
  EXPECT_TRUE(a.best.feasible) << a.best.reason;
  EXPECT_LE(a.best.value, a.history.front().value);
  EXPECT_NE(a.algorithm.find("NELDERMEAD"), std::string::npos);
  // Inside the box.
  const auto x = a.best.params.array(), lo = o.bounds.lo.array(), hi = o.bounds.hi.array();
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_GE(x[i], lo[i]);
    EXPECT_LE(x[i], hi[i]);
  }
}

TEST(Placement, UnreachableBoxIsOneClearLine) {
  const auto path = make_pipe_bride();
  PlaceOptions o = fast_options();
  o.bounds = parse_bounds("3:4,3:4,0:0.1,0:0.1");
  o.start = {3.5, 3.5, 0.0, 0.0};
  o.max_evals = 8;
  try {
    optimise_placement(*path, o);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no placement in the searched box"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace weldpath
