// Same bits, host and target: weldpath's offline prediction of the demo's run, seeded as weldctl
// reads its joints from the drives (simulate --seed-from-drives), equals bit for bit what
// WeldController commands on drives that start at the cell's home, when it is fed the samples
// the intake generates for PATH_PIPE_BRIDE and the start its validator solves from the enabled
// command. Seeded with the exact home instead, the two part by a few 1e-15 rad: the start solve
// converges to other last bits from a seed half an encoder count away. And the same for a
// five-DOF path as a file or a program gives it (tip and electrode axis only), with and without
// avoidance: simulate starts it as the validator does (the first frame's roll; with strategy
// none, the start solve's seed), so the prediction is the executed run bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "arcsym/firmware/path_validator.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"
#include "cell_option.hpp"
#include "firmware_run.hpp"
#include "path_interpolation.hpp"
#include "sampled_prediction.hpp"
#include "simulation.hpp"
#include "weld_path.hpp"

namespace weldpath {
namespace {

namespace fw = arcsym::firmware;

/// Largest |prediction - command| over the path, joints 1-6 and the virtual joint.
double worst_difference(const SimulationResult& pred, const std::vector<arcsym::Vec7>& executed) {
  EXPECT_EQ(executed.size() + 1, pred.rows.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < executed.size() && k + 1 < pred.rows.size(); ++k)
    worst = std::max(worst, (executed[k] - pred.rows[k + 1].theta).cwiseAbs().maxCoeff());
  return worst;
}

struct Runs {
  fw::WeldctlConfig cfg = fw::testing::demo_config();
  arcsym::PipeBrideRun run;
  std::vector<arcsym::Vec7> executed;

  Runs() {
    run.path.period_s = 56.0;
    run.ramp_s = 1.0;
    // What weldctl does: validate from the enabled command, the intake's samples k < T / dt.
    fw::PathValidator v(cfg);
    v.begin(fw::testing::enabled_command(cfg));
    fw::testing::ValidatedPath p;
    const double dt = cfg.controller.dt;
    const long n = std::lround(pipe_bride_run_duration(run) / dt);
    fw::RingSample rs;
    for (long k = 0; k < n; ++k)
      if (v.push_complete(arcsym::pipe_bride_run_sample(run, static_cast<double>(k) * dt), rs))
        p.samples.push_back(rs);
    EXPECT_FALSE(v.rejected()) << v.reason();
    p.start = v.start_theta();
    executed = fw::testing::firmware_run(cfg, p);
  }

  SimulationResult predict(const arcsym::Vec7& seed) const {
    SimulationOptions o;  // weldpath simulate --strategy mean --mean-iterations 0 ...
    o.controller = controller_config(cfg);
    o.theta_bar = o.controller.theta_bar;
    o.mean_max_iterations = 0;
    o.placement = cfg.placement;
    o.seed = seed;
    return simulate(*make_pipe_bride_run(run), o);
  }
};

TEST(SameBits, ThePredictionSeededFromTheDrivesIsTheExecutedRunBitForBit) {
  const Runs r;
  ASSERT_EQ(r.executed.size(), 14250u);
  const double exact = worst_difference(
      r.predict(as_read_from_drives(r.cfg.cell, home_seed(r.cfg.cell))), r.executed);
  EXPECT_EQ(exact, 0.0);
  // The exact home as the seed: the documented few 1e-15 rad, which the drives' seed removes.
  const double home = worst_difference(r.predict(home_seed(r.cfg.cell)), r.executed);
  std::printf("prediction vs executed: %.3g rad seeded from the drives, %.3g from the exact home\n",
              exact, home);
  EXPECT_GT(home, 0.0);
  EXPECT_LT(home, 1e-12);
}

/// A quarter of the pipe-bride as an APT-CL export would give it: 21 points (tip and electrode
/// axis, part frame) travelled at 10 mm/s with 0.5 s ramps, through weldpath's spline and time
/// law as load_path_file samples a file, one sample per cycle.
std::vector<PathPoint> five_dof_samples(double dt) {
  arcsym::PipeBride pb;
  std::vector<PathPoint> points;
  for (int i = 0; i <= 20; ++i) {
    const arcsym::PathSample s = arcsym::pipe_bride_sample(pb, 0.25 * pb.period_s * i / 20.0);
    points.push_back({s.pose.p, s.pose.R.col(2)});
  }
  const Timing timing;
  const std::vector<Knot> knots = knots_from_polyline(points, timing);
  return sample_retimed(SmoothPath(knots), TimeLaw::make(knots.back().tau, timing.ramp_s), dt);
}

class SameBitsFiveDof : public ::testing::TestWithParam<arcsym::Strategy> {};

/// The demo's configuration with the strategy under test; without avoidance at weldctl's default
/// placement, where the whole turn stays inside the limits (at the demo's, joint 5 leaves them).
fw::WeldctlConfig config_for(arcsym::Strategy s) {
  if (s != arcsym::Strategy::none) {
    fw::WeldctlConfig cfg = fw::testing::demo_config();
    cfg.controller.strategy = s;
    return cfg;
  }
  const fw::ConfigResult r = fw::parse_config(
      "[controller]\nstrategy = \"none\"\n[bus]\ninterface = \"sim\"\n", "none.toml");
  EXPECT_TRUE(r.ok) << r.error;
  return r.config;
}

TEST_P(SameBitsFiveDof, APathFileIsPredictedBitForBit) {
  const fw::WeldctlConfig cfg = config_for(GetParam());
  const double dt = cfg.controller.dt;
  const std::vector<PathPoint> samples = five_dof_samples(dt);
  // weldctl: PATH_SAMPLES through the validator from the enabled command, then the cycle.
  fw::PathValidator v(cfg);
  v.begin(fw::testing::enabled_command(cfg));
  fw::testing::ValidatedPath p;
  fw::RingSample rs;
  for (const PathPoint& s : samples)
    if (v.push({s.p, s.q}, rs)) p.samples.push_back(rs);
  if (v.finish(rs)) p.samples.push_back(rs);
  ASSERT_FALSE(v.rejected()) << v.reason();
  p.start = v.start_theta();
  const std::vector<arcsym::Vec7> executed = fw::testing::firmware_run(cfg, p);
  // weldpath simulate on the same samples, seeded as weldctl reads the drives.
  SimulationOptions o;
  o.controller = controller_config(cfg);
  o.theta_bar = o.controller.theta_bar;
  o.mean_max_iterations = 0;
  o.placement = cfg.placement;
  o.seed = as_read_from_drives(cfg.cell, home_seed(cfg.cell));
  const SimulationResult pred = simulate(*sampled_prediction_path(samples, dt, "five-dof", o), o);
  EXPECT_EQ(worst_difference(pred, executed), 0.0);
  // Completed from the part frame's x axis instead (as simulate did), the first frame's roll
  // differs: the prediction is another run (without avoidance, whose six joints track the whole
  // frame, its first pose is not even reachable from the seed).
  SimulationOptions from_x = o;
  from_x.seed = as_read_from_drives(cfg.cell, home_seed(cfg.cell));
  std::string other;
  try {
    const double d =
        worst_difference(simulate(*make_sampled_path(samples, dt, "five-dof"), from_x), executed);
    EXPECT_GT(d, 1e-9);
    other = std::to_string(d) + " rad";
  } catch (const std::runtime_error& e) {
    other = e.what();
  }
  std::printf("five-DOF prediction vs executed: 0 from the validator's first frame; from x: %s\n",
              other.c_str());
}

/// A whole turn as a file gives it: 41 points, the last the first again, at 10 mm/s with 0.5 s
/// ramps. weldctl runs every sample once, the last at rest; simulate with one turn must too (as
/// a closed path it would drop the repeat and give the last sample the wrap's twist). With the
/// avoiding strategies: without avoidance joint 4 leaves its limits on the whole turn (the
/// paper's point), which the validator refuses at sample 8174.
void expect_closed_file_predicted(arcsym::Strategy strategy) {
  const fw::WeldctlConfig cfg = config_for(strategy);
  const double dt = cfg.controller.dt;
  arcsym::PipeBride pb;
  std::vector<PathPoint> points;
  for (int i = 0; i <= 40; ++i) {
    const arcsym::PathSample s = arcsym::pipe_bride_sample(pb, pb.period_s * (i % 40) / 40.0);
    points.push_back({s.pose.p, s.pose.R.col(2)});
  }
  const Timing timing;
  const std::vector<Knot> knots = knots_from_polyline(points, timing);
  const std::vector<PathPoint> samples =
      sample_retimed(SmoothPath(knots), TimeLaw::make(knots.back().tau, timing.ramp_s), dt);
  ASSERT_LT((samples.back().p - samples.front().p).norm(), 1e-9);  // closed
  fw::PathValidator v(cfg);
  v.begin(fw::testing::enabled_command(cfg));
  fw::testing::ValidatedPath p;
  fw::RingSample rs;
  for (const PathPoint& s : samples)
    if (v.push({s.p, s.q}, rs)) p.samples.push_back(rs);
  if (v.finish(rs)) p.samples.push_back(rs);
  ASSERT_FALSE(v.rejected()) << v.reason();
  p.start = v.start_theta();
  const std::vector<arcsym::Vec7> executed = fw::testing::firmware_run(cfg, p);
  ASSERT_EQ(executed.size(), samples.size());
  SimulationOptions o;
  o.controller = controller_config(cfg);
  o.theta_bar = o.controller.theta_bar;
  o.mean_max_iterations = 0;
  o.placement = cfg.placement;
  o.seed = as_read_from_drives(cfg.cell, home_seed(cfg.cell));
  o.turns = 1;
  const auto path = sampled_prediction_path(samples, dt, "closed", o);
  EXPECT_FALSE(path->closed());
  EXPECT_EQ(worst_difference(simulate(*path, o), executed), 0.0);
  // Two turns: the same file chains, one sample shorter a turn.
  o.turns = 2;
  EXPECT_TRUE(sampled_prediction_path(samples, dt, "closed", o)->closed());
}

TEST(SameBitsClosedFile, AClosedPathFileRunOnceIsPredictedBitForBitWithMidJoints) {
  expect_closed_file_predicted(arcsym::Strategy::mid);
}

TEST(SameBitsClosedFile, AClosedPathFileRunOnceIsPredictedBitForBitWithMeanJoints) {
  expect_closed_file_predicted(arcsym::Strategy::mean);
}

INSTANTIATE_TEST_SUITE_P(Strategies, SameBitsFiveDof,
                         ::testing::Values(arcsym::Strategy::none, arcsym::Strategy::mid,
                                           arcsym::Strategy::mean),
                         [](const ::testing::TestParamInfo<arcsym::Strategy>& i) {
                           return std::string(arcsym::strategy_name(i.param));
                         });

}  // namespace
}  // namespace weldpath
