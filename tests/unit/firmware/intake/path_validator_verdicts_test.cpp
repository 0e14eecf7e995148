// The PathValidator's verdicts that had no test: a zero tool axis, a start inside the limit
// margin, a conditioning floor the path cannot meet, and a core that cannot follow (tip or axis).
// Each names its fault, the sample and the figure; nothing after the rejected sample is handed out.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "arcsym/firmware/path_validator.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"

namespace arcsym::firmware {
namespace {

Vec7 home() {
  Vec7 h = Vec7::Zero();
  h.head<6>() = WeldctlConfig{}.cell.home;
  return h;
}

WeldctlConfig slow_config() {
  WeldctlConfig c;
  c.controller.dt = 0.04;  // the paper's 280 s turn at 40 ms: starts from rest within the limits
  c.controller.strategy = Strategy::none;
  return c;
}

/// Pushes `n` complete pipe-bride samples; returns how many were handed out.
int push_pipe_bride(PathValidator& v, int n) {
  const PipeBride pb;
  RingSample rs;
  int out = 0;
  for (int k = 0; k < n; ++k) out += v.push_complete(pipe_bride_sample(pb, k * 0.04), rs);
  return out;
}

void expect_verdict(const PathValidator& v, PathFault f, std::uint32_t index, const char* text) {
  ASSERT_TRUE(v.rejected());
  EXPECT_EQ(v.fault(), f) << v.reason();
  EXPECT_EQ(v.fault_index(), index) << v.reason();
  const std::string sample = "sample " + std::to_string(index) + ": ";
  EXPECT_EQ(std::string(v.reason()).rfind(sample, 0), 0u) << v.reason();
  EXPECT_NE(std::strstr(v.reason(), text), nullptr) << v.reason();
}

TEST(PathValidatorVerdicts, AZeroToolAxisIsRejectedAtItsSample) {
  PathValidator v(slow_config());
  v.begin(home());
  const PathSample s0 = pipe_bride_sample(PipeBride{}, 0.0);
  RingSample rs;
  EXPECT_FALSE(v.push({s0.pose.p, s0.pose.R.col(2)}, rs));  // held for its successor
  EXPECT_FALSE(v.push({s0.pose.p, Vec3(0.0, 0.0, 1e-12)}, rs));
  expect_verdict(v, PathFault::zero_axis, 1, "tool axis q has zero length");
  EXPECT_FALSE(v.finish(rs));
  EXPECT_EQ(v.validated(), 0u);
}

TEST(PathValidatorVerdicts, AStartWithinTheLimitMarginIsRejectedBeforeAnythingRuns) {
  // The pipe-bride's start is reachable, but no joint band is left with a 1.5 rad margin.
  WeldctlConfig c = slow_config();
  c.supervision.limit_margin_rad = 1.5;
  PathValidator v(c);
  v.begin(home());
  EXPECT_EQ(push_pipe_bride(v, 3), 0);
  expect_verdict(v, PathFault::start_outside_band, 0, "(limits minus margin)");
  EXPECT_NE(std::strstr(v.reason(), "start configuration puts joint"), nullptr) << v.reason();
  EXPECT_FALSE(v.started());
}

TEST(PathValidatorVerdicts, TheJointNamedOutsideTheBandIsTheOneOutsideIt) {
  // The message's joint, angle and band agree with the configuration: the band printed is that
  // joint's limits minus the margin, and the angle lies outside it.
  WeldctlConfig c = slow_config();
  c.supervision.limit_margin_rad = 1.5;
  PathValidator v(c);
  v.begin(home());
  EXPECT_EQ(push_pipe_bride(v, 3), 0);
  ASSERT_EQ(v.fault(), PathFault::start_outside_band) << v.reason();
  const char* at = std::strstr(v.reason(), "puts joint ");
  ASSERT_NE(at, nullptr) << v.reason();
  int joint = 0;
  double angle = 0.0, lo = 0.0, hi = 0.0;
  ASSERT_EQ(
      std::sscanf(at, "puts joint %d at %lf rad, outside [%lf, %lf]", &joint, &angle, &lo, &hi), 4)
      << v.reason();
  ASSERT_GE(joint, 1);
  ASSERT_LE(joint, 6);
  const JointLimits& limits = c.cell.model.limits;
  EXPECT_NEAR(lo, limits.min(joint - 1) + 1.5, 5e-5) << v.reason();
  EXPECT_NEAR(hi, limits.max(joint - 1) - 1.5, 5e-5) << v.reason();
  EXPECT_TRUE(angle < lo || angle > hi) << v.reason();
}

TEST(PathValidatorVerdicts, AConditioningFloorThePathCannotMeetIsASingularity) {
  WeldctlConfig c = slow_config();
  c.controller.min_rcond = 0.9;  // the Puma's Jacobian is never that well conditioned
  PathValidator v(c);
  v.begin(home());
  EXPECT_EQ(push_pipe_bride(v, 3), 0);
  expect_verdict(v, PathFault::singularity, 0, "below the floor 0.9 (singularity)");
}

TEST(PathValidatorVerdicts, AConditioningExactlyAtTheFloorIsNotASingularity) {
  // The floor is the lowest conditioning allowed: with the floor set to the path's worst
  // conditioning to the bit it is accepted; one ulp higher, the same sample is a singularity.
  PathValidator probe(slow_config());
  probe.begin(home());
  ASSERT_EQ(push_pipe_bride(probe, 50), 50) << probe.reason();
  const double worst = probe.figures().min_rcond;
  WeldctlConfig c = slow_config();
  c.controller.min_rcond = worst;
  PathValidator at(c);
  at.begin(home());
  EXPECT_EQ(push_pipe_bride(at, 50), 50) << at.reason();
  c.controller.min_rcond = std::nextafter(worst, 1.0);
  PathValidator above(c);
  above.begin(home());
  EXPECT_LT(push_pipe_bride(above, 50), 50);
  EXPECT_EQ(above.fault(), PathFault::singularity) << above.reason();
}

TEST(PathValidatorVerdicts, TheSixJointStartSeedReachesTheFirstSamplesTipAndAxis) {
  // A five-DOF path for the six-joint strategy with the part placed away from the base: the
  // seed first_frame() picks (a posture of the roll the augmented chain chose) already puts the
  // tip on the first sample, placed in the base frame, and the electrode along its axis.
  WeldctlConfig c = slow_config();
  c.placement.p = Vec3(0.05, -0.03, 0.02);
  c.placement.R = Eigen::AngleAxisd(0.1, Vec3::UnitZ()).toRotationMatrix();
  const Pose base = pipe_bride_sample(PipeBride{}, 0.0).pose;  // where the tip must be
  PartSample first;
  first.p = c.placement.R.transpose() * (base.p - c.placement.p);
  first.q = c.placement.R.transpose() * base.R.col(2);
  const PathValidator v(c);
  const FirstFrame f = v.first_frame(home(), first);
  const Pose at = forward_kinematics(c.cell.model.chain, f.seed);
  EXPECT_LT((at.p - base.p).norm(), 1e-9) << at.p.transpose() << " vs " << base.p.transpose();
  EXPECT_LT((at.R.col(2) - base.R.col(2)).norm(), 1e-9);
}

TEST(PathValidatorVerdicts, AJointLimitVerdictNamesAJointOutsideItsBand) {
  // For each joint in turn, the lower limit raised so the path's closest approach to it falls
  // inside the margin: a joint-limit verdict mid-path must name a joint whose printed angle lies
  // outside the band printed beside it, and that band is the joint's own.
  PathValidator probe(slow_config());
  probe.begin(home());
  ASSERT_EQ(push_pipe_bride(probe, 200), 200) << probe.reason();
  const Vec6 closest = probe.figures().min_margin;
  int verdicts = 0;
  for (int j = 0; j < 6; ++j) {
    WeldctlConfig c = slow_config();
    const double margin = c.supervision.limit_margin_rad;
    c.cell.model.limits.min(j) += closest(j) - margin + 1e-3;
    PathValidator v(c);
    v.begin(home());
    push_pipe_bride(v, 200);
    if (v.fault() != PathFault::joint_limit) continue;  // that approach was to the upper limit
    ++verdicts;
    const char* at = std::strstr(v.reason(), "joint ");
    ASSERT_NE(at, nullptr) << v.reason();
    int joint = 0;
    double angle = 0.0, lo = 0.0, hi = 0.0;
    ASSERT_EQ(std::sscanf(at, "joint %d would reach %lf rad, outside [%lf, %lf]", &joint, &angle,
                          &lo, &hi),
              4)
        << v.reason();
    ASSERT_GE(joint, 1);
    ASSERT_LE(joint, 6);
    EXPECT_TRUE(angle < lo || angle > hi) << v.reason();
    EXPECT_NEAR(lo, c.cell.model.limits.min(joint - 1) + margin, 5e-5) << v.reason();
    EXPECT_NEAR(hi, c.cell.model.limits.max(joint - 1) - margin, 5e-5) << v.reason();
  }
  EXPECT_GT(verdicts, 0) << "no joint's closest approach was to its lower limit";
}

TEST(PathValidatorVerdicts, ACoreThatCannotFollowIsATrackingError) {
  // The same path is accepted at the default tolerances; with a tip tolerance of 1e-15 m the
  // core's sub-micrometre tracking error is beyond it.
  PathValidator ok(slow_config());
  ok.begin(home());
  EXPECT_EQ(push_pipe_bride(ok, 50), 50) << ok.reason();
  ValidatorTolerances tol;
  tol.max_position_error = 1e-15;
  PathValidator v(slow_config(), tol);
  v.begin(home());
  const int handed = push_pipe_bride(v, 50);
  ASSERT_LT(handed, 50);
  expect_verdict(v, PathFault::tracking_error, static_cast<std::uint32_t>(handed),
                 "the core cannot follow: tip error");
  EXPECT_EQ(v.validated(), static_cast<std::uint32_t>(handed));
}

TEST(PathValidatorVerdicts, AnAxisTheCoreCannotFollowIsATrackingErrorToo) {
  // The tip within its tolerance, the electrode axis not: the axis alone decides.
  ValidatorTolerances tol;
  tol.max_axis_error = 1e-15;
  PathValidator v(slow_config(), tol);
  v.begin(home());
  const int handed = push_pipe_bride(v, 50);
  ASSERT_LT(handed, 50);
  expect_verdict(v, PathFault::tracking_error, static_cast<std::uint32_t>(handed),
                 "the core cannot follow: tip error");
  EXPECT_NE(std::strstr(v.reason(), "(tolerance 0.001), axis error"), nullptr) << v.reason();
}

}  // namespace
}  // namespace arcsym::firmware
