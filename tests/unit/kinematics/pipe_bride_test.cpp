// The pipe-bride path of eqs. 9-10 with the R(2,3) typo fixed, and closed-loop tracking of it.
#include <gtest/gtest.h>

#include <numbers>

#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/initial_configuration.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"

namespace arcsym {
namespace {

TEST(PipeBride, RotationIsOrthonormalAndIsRzAlphaRxBeta) {
  const PipeBride p;
  for (double t = 0.0; t <= 280.0; t += 7.0) {
    const Mat3 R = pipe_bride_rotation(p, t);
    EXPECT_LT((R * R.transpose() - Mat3::Identity()).norm(), 1e-15) << t;
    EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
    const double alpha = std::numbers::pi / 2 + 2 * std::numbers::pi / 280.0 * t;
    const Mat3 ref =
        (Eigen::AngleAxisd(alpha, Vec3::UnitZ()) * Eigen::AngleAxisd(p.beta, Vec3::UnitX()))
            .toRotationMatrix();
    EXPECT_LT((R - ref).norm(), 1e-15);
  }
}

TEST(PipeBride, TwistIsTheExactDerivative) {
  const PipeBride p;
  const double h = 1e-4;
  for (double t = 0.0; t < 280.0; t += 13.0) {
    const PathSample a = pipe_bride_sample(p, t - h), b = pipe_bride_sample(p, t + h);
    const Twist fd = twist_between(a.pose, b.pose, 2 * h);
    EXPECT_LT((fd - pipe_bride_sample(p, t).twist).norm(), 1e-10) << t;
  }
  const PathSample s0 = pipe_bride_sample(p, 0.0);
  EXPECT_LT((s0.pose.p - Vec3(0.1, 0.6, -0.59)).norm(), 1e-15);
}

TEST(PipeBride, TrackedTurnKeepsTipAndAxisErrorsBelowOneMicro) {
  for (Strategy strategy : {Strategy::none, Strategy::mid}) {
    ControllerConfig cfg;
    cfg.strategy = strategy;
    const Controller c = make_controller(cfg);
    const PipeBride p;
    Vec7 seed;
    seed << std::numbers::pi / 2, -std::numbers::pi / 3, std::numbers::pi, 0, std::numbers::pi / 3,
        0, 0;
    const IkResult ik = solve_initial_configuration(c, pipe_bride_sample(p, 0).pose, seed);
    ASSERT_TRUE(ik.converged);
    Vec7 theta = ik.theta;
    double worst_p = 0.0, worst_axis = 0.0;
    for (int k = 0; k < 70000; ++k) {
      const CycleResult r = control_cycle(c, theta, pipe_bride_sample(p, k * cfg.dt));
      ASSERT_NE(r.status, CycleStatus::bad_input);
      worst_p = std::max(worst_p, r.position_error);
      worst_axis = std::max(worst_axis, r.axis_error);
      theta = r.theta_next;
    }
    EXPECT_LT(worst_p, 1e-6) << static_cast<int>(strategy);
    EXPECT_LT(worst_axis, 1e-6) << static_cast<int>(strategy);
    EXPECT_GT(worst_p, 0.0);  // a real measurement, not a copy of the target
  }
}

TEST(Controller, NonFiniteInputHoldsPosition) {
  const Controller c = make_controller(ControllerConfig{});
  Vec7 theta;
  theta << 1.0, -0.8, 3.0, 0.2, 0.7, 0.1, 0.0;
  PathSample s = pipe_bride_sample(PipeBride{}, 0.0);
  s.pose.p.x() = std::numeric_limits<double>::quiet_NaN();
  const CycleResult r = control_cycle(c, theta, s);
  EXPECT_EQ(r.status, CycleStatus::bad_input);
  EXPECT_EQ(r.theta_next, theta);
  EXPECT_TRUE(r.rate.isZero());
}

}  // namespace
}  // namespace arcsym

namespace arcsym {
namespace {

TEST(PipeBrideRun, StartsAndEndsAtRestAndCoversTheTurns) {
  PipeBrideRun run;
  run.path.period_s = 56.0;
  run.turns = 2;
  run.ramp_s = 1.0;
  const double total = pipe_bride_run_duration(run);
  EXPECT_DOUBLE_EQ(total, 113.0);
  EXPECT_TRUE(pipe_bride_run_sample(run, 0.0).twist.isZero());
  EXPECT_LT(pipe_bride_run_sample(run, total).twist.norm(), 1e-15);
  // Ends where it started (two whole turns) and is the plain path in the middle.
  EXPECT_LT(
      (pipe_bride_run_sample(run, total).pose.p - pipe_bride_sample(run.path, 0).pose.p).norm(),
      1e-12);
  const PathSample mid = pipe_bride_run_sample(run, 30.5);
  EXPECT_LT((mid.pose.p - pipe_bride_sample(run.path, 30.0).pose.p).norm(), 1e-15);
  // The twist is the derivative of the pose everywhere, ramps included.
  const double h = 1e-5;
  for (double t : {0.2, 0.5, 0.99, 1.01, 50.0, 112.3, 112.9}) {
    const Twist fd = twist_between(pipe_bride_run_sample(run, t - h).pose,
                                   pipe_bride_run_sample(run, t + h).pose, 2 * h);
    EXPECT_LT((fd - pipe_bride_run_sample(run, t).twist).norm(), 1e-8) << t;
  }
}

}  // namespace
}  // namespace arcsym
