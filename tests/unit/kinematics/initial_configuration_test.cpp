// The start-pose IK's account of itself: the iterations it reports are the ones it ran over its
// two solves (the solve, and the re-solve from the 2 pi branch nearest theta-bar): one each when
// the seed already is the answer, exactly the bound each when it cannot converge; and the errors
// it reports are those of the joints it returns.
#include <gtest/gtest.h>

#include <numbers>

#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/initial_configuration.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"

namespace arcsym {
namespace {

Controller six_joint_controller() {
  ControllerConfig cfg;
  cfg.strategy = Strategy::none;
  return make_controller(cfg);
}

Vec7 paper_seed() {
  Vec7 seed;
  seed << std::numbers::pi / 2, -std::numbers::pi / 3, std::numbers::pi, 0, std::numbers::pi / 3, 0,
      0;
  return seed;
}

TEST(InitialConfiguration, ASeedThatIsTheAnswerTakesOneIterationPerSolve) {
  const Controller c = six_joint_controller();
  const Vec7 seed = paper_seed();
  const IkResult ik =
      solve_initial_configuration(c, forward_kinematics(c.config.model.chain, seed), seed);
  EXPECT_TRUE(ik.converged);
  EXPECT_EQ(ik.iterations, 2);
  EXPECT_LT(ik.position_error, 1e-15);
}

TEST(InitialConfiguration, TheReportedErrorsAreThoseOfTheReturnedJoints) {
  const Controller c = six_joint_controller();
  const Pose target = pipe_bride_sample(PipeBride{}, 0.0).pose;
  const IkResult ik = solve_initial_configuration(c, target, paper_seed());
  ASSERT_TRUE(ik.converged);
  EXPECT_GT(ik.iterations, 2);
  EXPECT_LT(ik.iterations, 2 * IkOptions{}.max_iterations);
  const Pose at = forward_kinematics(c.config.model.chain, ik.theta);
  EXPECT_NEAR(ik.position_error, (at.p - target.p).norm(), 1e-15);
  EXPECT_LT(ik.position_error, 1e-12);
}

TEST(InitialConfiguration, AnUnreachablePoseRunsExactlyTheBoundInEachSolve) {
  const Controller c = six_joint_controller();
  Pose far = pipe_bride_sample(PipeBride{}, 0.0).pose;
  far.p = Vec3(5.0, 0.0, 0.0);  // metres beyond the Puma's reach
  IkOptions o;
  o.max_iterations = 7;
  const IkResult ik = solve_initial_configuration(c, far, paper_seed(), o);
  EXPECT_FALSE(ik.converged);
  EXPECT_EQ(ik.iterations, 2 * 7);
  EXPECT_GT(ik.position_error, 1.0);
}

}  // namespace
}  // namespace arcsym
