// Same bits, host and target: weldpath's offline prediction of the demo's run, seeded as weldctl
// reads its joints from the drives (simulate --seed-from-drives), equals bit for bit what
// WeldController commands on drives that start at the cell's home, when it is fed the samples
// the intake generates for PATH_PIPE_BRIDE and the start its validator solves from the enabled
// command. Seeded with the exact home instead, the two part by a few 1e-15 rad: the start solve
// converges to other last bits from a seed half an encoder count away.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "../firmware/firmware_run.hpp"
#include "arcsym/firmware/path_validator.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"
#include "cell_option.hpp"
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
    o.controller = cfg.controller;
    o.theta_bar = cfg.controller.theta_bar;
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

}  // namespace
}  // namespace weldpath
