// The offline simulator: the paper's observations for the strategies, and repeatability.
#include <gtest/gtest.h>

#include <memory>
#include <numbers>
#include <stdexcept>

#include "simulation.hpp"
#include "turn_report.hpp"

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

// The final pass fed from a second thread (rows built and samples taken ahead of the cycles)
// gives the bits of the single-threaded pass: several turns through the sample ring, the mean
// strategy from its precomputed turn, and a ramped run whose one pass holds several turns.
TEST(Simulation, TheFedPassGivesTheBitsOfTheSingleThreadedOne) {
  const auto closed = make_pipe_bride();
  arcsym::PipeBrideRun run;
  run.turns = 2;
  const auto ramped = make_pipe_bride_run(run);
  struct Case {
    const WeldPath* path;
    arcsym::Strategy strategy;
    int turns;
    double dt;
  };
  for (const Case& c : {Case{closed.get(), arcsym::Strategy::mid, 3, 0.04},
                        Case{closed.get(), arcsym::Strategy::mean, 2, 0.04},
                        Case{ramped.get(), arcsym::Strategy::mid, 1, 0.02}}) {
    SimulationOptions o = options(c.strategy, c.turns);
    o.controller.dt = c.dt;
    o.threads = 1;
    const SimulationResult one = simulate(*c.path, o);
    o.threads = 2;
    const SimulationResult fed = simulate(*c.path, o);
    ASSERT_EQ(one.rows.size(), fed.rows.size());
    EXPECT_EQ(trajectory_checksum(one.rows), trajectory_checksum(fed.rows));
    EXPECT_EQ(one.max_position_error, fed.max_position_error);
    EXPECT_EQ(one.min_rcond, fed.min_rcond);
    ASSERT_EQ(one.per_turn.size(), fed.per_turn.size());
    for (std::size_t j = 0; j < one.per_turn.size(); ++j)
      EXPECT_EQ(one.per_turn[j].min_margin, fed.per_turn[j].min_margin) << "turn " << j + 1;
  }
}

// A path that fails part-way (a program's sample that throws) fails the fed pass the same way:
// the feeder's exception reaches the caller, nothing hangs or terminates.
TEST(Simulation, APathThatThrowsMidPassFailsTheFedPassWithItsMessage) {
  struct Failing : WeldPath {
    std::unique_ptr<WeldPath> inner = make_pipe_bride();
    arcsym::PathSample sample(double t) const override {
      if (t > 100.0) throw std::runtime_error("sample past 100 s refused");
      return inner->sample(t);
    }
    double duration() const override { return inner->duration(); }
    bool closed() const override { return true; }
    std::string name() const override { return "failing"; }
  } path;
  for (int threads : {1, 2}) {
    SimulationOptions o = options(arcsym::Strategy::mid, 1);
    o.controller.dt = 0.04;
    o.threads = threads;
    try {
      simulate(path, o);
      ADD_FAILURE() << "no error with " << threads << " thread(s)";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "sample past 100 s refused") << threads << " thread(s)";
    }
  }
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

TEST(Simulation, ARampedRunOfSeveralTurnsIsReportedTurnByTurnWhereThePathEndsEachTurn) {
  // Three 20 s turns from rest to rest with 1 s ramps: turn j ends at 20 j + 0.5 s (the ramp's
  // half second of lost path time), the last at 61 s; at each end the tip is back where the
  // weld began.
  const auto path = make_pipe_bride_run({arcsym::PipeBride{.period_s = 20.0}, 3, 1.0});
  SimulationOptions o = options(arcsym::Strategy::mid, 1);
  o.controller.k_null = 14.0;
  const SimulationResult r = simulate(*path, o);
  ASSERT_EQ(r.per_turn.size(), 3u);
  const double ends[3] = {20.5, 40.5, 61.0};
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(r.per_turn[j].start_s, j == 0 ? 0.0 : ends[j - 1], 1e-9);
    EXPECT_NEAR(r.per_turn[j].end_s, ends[j], 1e-9);
    const auto row = static_cast<std::size_t>(std::llround(ends[j] / o.controller.dt));
    EXPECT_LT((r.rows[row].p - r.rows[0].p).norm(), 1e-6) << "turn " << j + 1;
  }
  // Between the ends the tip is elsewhere on the circle (a boundary at the wrong time fails).
  const auto mid_turn = static_cast<std::size_t>(std::llround(30.5 / o.controller.dt));
  EXPECT_GT((r.rows[mid_turn].p - r.rows[0].p).norm(), 0.1);
  EXPECT_DOUBLE_EQ(r.whole.cyclic_error, r.per_turn.back().cyclic_error);
  EXPECT_FALSE(r.per_turn[1].ends_at_rest);
  EXPECT_TRUE(r.per_turn[2].ends_at_rest);  // the stop ramp
}

TEST(TurnReport, RunsOfTurnsAreWrittenAsAPersonWritesThem) {
  EXPECT_EQ(turns_text(1), "1 turn");
  EXPECT_EQ(turns_text(4), "4 turns");
  EXPECT_EQ(turns_of_text(4, 14.0, 1.0), "4 turns of 14 s, ramps 1 s");
  EXPECT_EQ(turns_of_text(1, 280.0, 0.0), "1 turn of 280 s, no ramps");
  EXPECT_EQ(turns_of_text(2, 0.25, 0.125), "2 turns of 0.25 s, ramps 0.125 s");
  // The demo's run, as the robot pictures' title names it.
  EXPECT_EQ(make_pipe_bride_run({arcsym::PipeBride{.period_s = 14.0}, 4, 1.0})->name(),
            "pipe-bride (4 turns of 14 s, ramps 1 s)");
}

TEST(TurnReport, SaysInWordsWhetherEachTurnEndsWhereThePreviousEnded) {
  EXPECT_EQ(turn_line(2, {1.5e-7, 0.25, true}),
            "turn 2 ends where turn 1 ended, to 1.5e-07 rad; closest to a joint limit 14.32 deg");
  EXPECT_NE(turn_line(1, {4.29, 0.25, true}).find("start-up"), std::string::npos);
  EXPECT_NE(turn_line(3, {2e-3, 0.25, true}).find("not repeating yet"), std::string::npos);
  EXPECT_NE(turn_line(2, {1e-9, -0.01, false}).find("EXCEEDED"), std::string::npos);
  EXPECT_EQ(repeat_line({{4.29, 0.2, true}, {1.5e-7, 0.2, true}, {6e-15, 0.2, true}}),
            "the weld repeats from turn 2 on: turns 2-3 end where the one before ended, to "
            "1.5e-07 rad at worst");
  EXPECT_EQ(repeat_line({{4.29, 0.2, true}, {0.2, 0.2, true}, {6e-15, 0.2, true}}),
            "the weld repeats from turn 3 on: turn 3 ends where the one before ended, to 6e-15 "
            "rad at worst");
  EXPECT_NE(repeat_line({{4.29, 0.2, true}, {0.2, 0.2, true}}).find("does not repeat"),
            std::string::npos);
  EXPECT_NE(repeat_line({{4.29, 0.2, true}}).find("no full-speed turn"), std::string::npos);
  // The stop turn is named, not judged: turns 2-3 repeat, turn 4 slows to rest.
  const std::vector<TurnFigures> with_stop = {
      {4.29, 0.2, true}, {1.4e-7, 0.2, true}, {2e-15, 0.2, true}, {0.011, 0.2, true, true}};
  EXPECT_EQ(repeat_line(with_stop),
            "the weld repeats from turn 2 on: turns 2-3 end where the one before ended, to "
            "1.4e-07 rad at worst; turn 4 ends with the stop ramp");
  EXPECT_NE(turn_line(4, with_stop[3]).find("ends at rest after the stop ramp"), std::string::npos);
}

}  // namespace
}  // namespace weldpath
