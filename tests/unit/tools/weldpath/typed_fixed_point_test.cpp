// The placement and theta_Lambda typed into the demo (tools/arcsym.d/demo.sh), the target's
// weldctl.toml, the weldctl target test and docs/reproduction.md are still the fixed point of
// eq. 8 at that placement: one mean-joint pass started from the typed theta_Lambda gives it back.
// A change of the method (or of the model) that moves the optimum fails here, instead of leaving
// the demo to run on a stale theta-bar.
#include <gtest/gtest.h>

#include <cstdio>

#include "cli_values.hpp"
#include "place_optimizer.hpp"
#include "simulation.hpp"
#include "weld_path.hpp"

namespace weldpath {
namespace {

// As typed (6 decimals, so a fixed point to ~5e-7 rad): keep in step with the files above.
constexpr const char* kPlacement = "0.356592,0.0620453,0.151352,0.282006";
const arcsym::Vec6 kThetaLambda =
    (arcsym::Vec6() << 1.074223, -0.697492, 2.736508, -0.065876, 1.264820, -0.883912).finished();

arcsym::Vec6 one_mean_pass(double period_s, double k_null) {
  arcsym::PipeBride pb;
  pb.period_s = period_s;
  const auto path = make_pipe_bride(pb);
  SimulationOptions o;
  o.controller.strategy = arcsym::Strategy::mean;
  o.controller.dt = 0.004;
  o.controller.k_null = k_null;
  o.turns = 1;
  o.placement = parse_placement(kPlacement);
  o.seed = paper_seed();
  o.theta_bar = kThetaLambda;
  o.mean_max_iterations = 1;  // theta_bar = the mean of one turn run with the typed one
  return simulate(*path, o).theta_bar;
}

TEST(TypedFixedPoint, TheDocumentedRunGivesTheTypedThetaLambdaBack) {
  // weldpath place's verification conditions: 280 s per turn, k = 1, 4 ms.
  const arcsym::Vec6 mean = one_mean_pass(280.0, 1.0);
  std::printf("one eq. 8 pass moves the typed theta_Lambda by %.3g rad\n",
              (mean - kThetaLambda).cwiseAbs().maxCoeff());
  EXPECT_LT((mean - kThetaLambda).cwiseAbs().maxCoeff(), 2e-6)
      << "mean " << mean.transpose() << "\ntyped " << kThetaLambda.transpose();
}

TEST(TypedFixedPoint, TheDemosTimeScaledRunKeepsIt) {
  // The demo: the turn 5 times faster and k 5 times larger, so the self-motion keeps pace; on
  // 5 times fewer cycles its own mean lies 1.4e-4 rad from the typed theta_Lambda (measured),
  // near enough that the demo runs at (nearly) the mean-joint optimum it claims.
  const arcsym::Vec6 mean = one_mean_pass(56.0, 5.0);
  std::printf("at the demo's 56 s and k = 5 its mean is %.3g rad from the typed theta_Lambda\n",
              (mean - kThetaLambda).cwiseAbs().maxCoeff());
  EXPECT_LT((mean - kThetaLambda).cwiseAbs().maxCoeff(), 5e-4)
      << "mean " << mean.transpose() << "\ntyped " << kThetaLambda.transpose();
}

}  // namespace
}  // namespace weldpath
