// Eq. 5: the null-space term descends z and leaves the tool tip and axis where they are.
#include <gtest/gtest.h>

#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "test_support.hpp"

namespace arcsym {
namespace {

TEST(Redundancy, PureSelfMotionNeverIncreasesZAndKeepsTipAndAxis) {
  const Controller c = make_controller(ControllerConfig{});
  const DhChain& chain = c.config.model.chain.dh();
  std::mt19937_64 rng(9);
  int checked = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Vec7 theta = test::random_joints(rng, 2.5);
    const ChainState s0 = chain_state(chain, theta);
    if (lq_solve<7>(s0.J, Vec6::Zero(), 1e-9).rcond < 1e-2) continue;  // keep off singularities
    ++checked;
    double z = objective_value(c.objective, theta);
    const double dt = 1e-3;
    for (int k = 0; k < 2000; ++k) {
      const ChainState s = chain_state(chain, theta);
      const RateSolution r = resolve_augmented(s.J, Twist::Zero(), theta, c.objective, 1e-9);
      theta += dt * r.rate;
      const double z_next = objective_value(c.objective, theta);
      ASSERT_LE(z_next, z + 1e-15) << "trial " << trial << " step " << k;
      z = z_next;
    }
    const Pose end = forward_kinematics(chain, theta);
    // Explicit Euler on the self-motion drifts by O(dt) in total: 2000 steps of 1 ms.
    EXPECT_LT((end.p - s0.tool.p).norm(), 1e-3);
    EXPECT_LT(axis_angle(end.R, s0.tool.R), 1e-3);
    // And to first order exactly: the rate is in the null space of J.
    const ChainState s = chain_state(chain, theta);
    const RateSolution r = resolve_augmented(s.J, Twist::Zero(), theta, c.objective, 1e-9);
    EXPECT_LT((s.J * r.rate).norm(), 1e-12 * (1.0 + r.rate.norm()));
  }
  EXPECT_GT(checked, 30);
}

TEST(Redundancy, SelfMotionDriftShrinksWithTheStep) {
  // The drift of the tip under self-motion is the integrator's, not the method's: halving dt
  // halves it.
  const Controller c = make_controller(ControllerConfig{});
  const DhChain& chain = c.config.model.chain.dh();
  Vec7 theta0;
  theta0 << 1.2, -0.8, 2.9, 0.3, 0.9, 0.5, 0.0;
  double drift[2];
  const double dts[2] = {2e-3, 1e-3};
  for (int i = 0; i < 2; ++i) {
    Vec7 theta = theta0;
    const int steps = static_cast<int>(2.0 / dts[i]);
    for (int k = 0; k < steps; ++k) {
      const ChainState s = chain_state(chain, theta);
      theta += dts[i] * resolve_augmented(s.J, Twist::Zero(), theta, c.objective, 1e-9).rate;
    }
    drift[i] = (forward_kinematics(chain, theta).p - forward_kinematics(chain, theta0).p).norm();
  }
  EXPECT_GT(drift[0], 0.0);
  EXPECT_NEAR(drift[0] / drift[1], 2.0, 0.2);
}

TEST(Redundancy, SixJointSolveTracksTheTwistWithTheVirtualJointHeld) {
  const ControllerConfig cfg;
  std::mt19937_64 rng(4);
  const Vec7 theta = test::random_joints(rng, 2.0);
  const ChainState s = chain_state(cfg.model.chain, theta);
  Twist t;
  t << 0.1, -0.2, 0.05, 0.01, 0.02, -0.03;
  const RateSolution r = resolve_six_joint(s.J, t, 1e-9);
  EXPECT_EQ(r.rate(6), 0.0);
  EXPECT_LT((s.J * r.rate - t).norm(), 1e-12);
}

}  // namespace
}  // namespace arcsym
