// The offline simulator: the paper's observations for the strategies, and repeatability.
#include <gtest/gtest.h>

#include <numbers>

#include "simulation.hpp"

namespace weldpath {
namespace {

SimulationOptions options(arcsym::Strategy s, int turns) {
  SimulationOptions o;
  o.controller.strategy = s;
  o.turns = turns;
  o.seed << std::numbers::pi / 2, -std::numbers::pi / 3, std::numbers::pi, 0, std::numbers::pi / 3,
      0, 0;
  return o;
}

TEST(Simulation, WithoutAvoidanceJointSixSweepsAFullTurnAndASecondTurnLeavesTheLimits) {
  const auto path = make_pipe_bride();
  const SimulationResult r = simulate(*path, options(arcsym::Strategy::none, 2));
  ASSERT_EQ(r.rows.size(), 2u * 70000u + 1u);
  EXPECT_NEAR(r.per_turn[0].range(5), 2 * std::numbers::pi, 0.05);
  EXPECT_TRUE(r.per_turn[0].limits_respected);
  EXPECT_FALSE(r.per_turn[1].limits_respected);
  EXPECT_LT(r.max_position_error, 1e-6);
  EXPECT_LT(r.max_axis_error, 1e-6);
  for (int k = 0; k < static_cast<int>(r.rows.size()); k += 997) EXPECT_EQ(r.rows[k].theta(6), 0.0);
}

TEST(Simulation, SameInputsGiveBitIdenticalTrajectories) {
  const auto path = make_pipe_bride();
  const SimulationResult a = simulate(*path, options(arcsym::Strategy::mid, 1));
  const SimulationResult b = simulate(*path, options(arcsym::Strategy::mid, 1));
  EXPECT_EQ(trajectory_checksum(a.rows), trajectory_checksum(b.rows));
  // And the checksum does see a change of one bit in one value.
  SimulationResult c = b;
  c.rows[35000].theta(3) = std::nextafter(c.rows[35000].theta(3), 10.0);
  EXPECT_NE(trajectory_checksum(a.rows), trajectory_checksum(c.rows));
}

TEST(Simulation, MeanStrategyIteratesToAFixedPoint) {
  const auto path = make_pipe_bride();
  SimulationOptions o = options(arcsym::Strategy::mean, 1);
  o.controller.dt = 0.04;  // 7,000 cycles a turn: the iteration's logic, at a tenth of the cost
  int calls = 0;
  o.on_mean_iteration = [&calls](int, double) { ++calls; };
  const SimulationResult r = simulate(*path, o);
  EXPECT_TRUE(r.mean_converged);
  EXPECT_EQ(calls, r.mean_iterations);
  EXPECT_GT(r.mean_iterations, 1);
  // theta-bar is the mean of the turn run with it, to the iteration's tolerance.
  arcsym::Vec6 mean = arcsym::Vec6::Zero();
  for (int k = 0; k < r.steps_per_turn; ++k) mean += r.rows[k].theta.head<6>();
  mean /= r.steps_per_turn;
  EXPECT_LT((mean - r.theta_bar).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Simulation, AndersonMixingReachesTheSameFixedPointInFewerTurns) {
  // At a placement where the plain iteration contracts slowly, the mixed one must stop at the
  // same theta_Lambda (both to the tolerance: |g(x) - x| below it) in fewer turns; a mixing
  // that converged elsewhere, or not at all, or that gave up the plain test, fails here.
  const auto path = make_pipe_bride();
  SimulationOptions o = options(arcsym::Strategy::mean, 1);
  o.controller.dt = 0.04;
  o.placement.p << 0.2, 0.0, 0.2;
  o.mean_max_iterations = 300;
  o.mean_tolerance = 1e-9;
  const SimulationResult plain = simulate(*path, o);
  o.mean_acceleration = 3;
  const SimulationResult mixed = simulate(*path, o);
  ASSERT_TRUE(plain.mean_converged);
  ASSERT_TRUE(mixed.mean_converged);
  EXPECT_LT(mixed.mean_iterations, plain.mean_iterations);
  EXPECT_LT((mixed.theta_bar - plain.theta_bar).cwiseAbs().maxCoeff(), 1e-7);
  arcsym::Vec6 mean = arcsym::Vec6::Zero();
  for (int k = 0; k < mixed.steps_per_turn; ++k) mean += mixed.rows[k].theta.head<6>();
  mean /= mixed.steps_per_turn;
  EXPECT_LT((mean - mixed.theta_bar).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Simulation, RejectsACycleThatDoesNotDivideThePath) {
  const auto path = make_pipe_bride();
  SimulationOptions o = options(arcsym::Strategy::mid, 1);
  o.controller.dt = 0.0033;
  EXPECT_THROW(simulate(*path, o), std::runtime_error);
}

TEST(Simulation, UnreachablePlacementIsAClearError) {
  const auto path = make_pipe_bride();
  SimulationOptions o = options(arcsym::Strategy::mid, 1);
  o.placement.p = arcsym::Vec3(5.0, 0.0, 0.0);  // 5 m away: out of reach
  try {
    simulate(*path, o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unreachable"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace weldpath
