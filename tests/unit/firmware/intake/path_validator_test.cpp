// The validator: the pipe-bride passes and its dry run is the cycle's; each unsafe input is
// refused at the sample that makes it unsafe, with a reason that says so.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "arcsym/firmware/path_validator.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"

namespace arcsym::firmware {
namespace {

Vec7 home() {
  Vec7 h;
  h.head<6>() = WeldctlConfig{}.cell.home;
  h(6) = 0.0;
  return h;
}

WeldctlConfig config(double dt) {
  WeldctlConfig c;
  c.controller.dt = dt;
  return c;
}

/// Five-DOF samples of the pipe-bride: what a file or a client would send.
std::vector<PartSample> pipe_bride_points(const PipeBride& pb, double dt, int n) {
  std::vector<PartSample> v;
  for (int k = 0; k < n; ++k) {
    const PathSample s = pipe_bride_sample(pb, k * dt);
    v.push_back({s.pose.p, s.pose.R.col(2)});
  }
  return v;
}

/// Runs push() over every sample and finish(); returns the samples handed out.
std::vector<RingSample> run(PathValidator& v, const std::vector<PartSample>& pts) {
  std::vector<RingSample> out;
  v.begin(home());
  RingSample rs;
  for (const PartSample& s : pts)
    if (v.push(s, rs)) out.push_back(rs);
  if (v.finish(rs)) out.push_back(rs);
  return out;
}

TEST(PathValidator, PipeBrideAtTheRealCycleIsAcceptedAndMatchesTheCore) {
  // Without avoidance the first turn stays inside the limits at this placement (the mid and
  // mean strategies leave them: docs/reproduction.md).
  WeldctlConfig cfg = config(0.004);
  cfg.controller.strategy = Strategy::none;
  PathValidator v(cfg);
  v.begin(home());
  const PipeBride pb;
  RingSample rs;
  const int n = 70000;
  Vec7 theta = Vec7::Zero();
  const Controller core = make_controller(controller_config(cfg));
  for (int k = 0; k < n; ++k) {
    ASSERT_TRUE(v.push_complete(pipe_bride_sample(pb, k * 0.004), rs)) << v.reason();
    ASSERT_EQ(rs.index, static_cast<std::uint32_t>(k));
    if (k == 0) theta = v.start_theta();
    theta = control_cycle(core, theta, rs.sample).theta_next;
    // The dry run is the core's run: the validator approves what the cycle will command.
    ASSERT_LE((v.dry_run_theta() - theta).cwiseAbs().maxCoeff(), 1e-12) << "sample " << k;
  }
  EXPECT_FALSE(v.finish(rs));  // complete samples are out already
  EXPECT_FALSE(v.rejected()) << v.reason();
  EXPECT_EQ(v.validated(), 70000u);
  EXPECT_GT(v.figures().min_margin.minCoeff(), cfg.supervision.limit_margin_rad);
  EXPECT_LT(v.figures().max_position_error, 1e-6);
  char line[512];
  v.summary(line, sizeof line);
  EXPECT_NE(std::strstr(line, "70000 samples"), nullptr) << line;
}

TEST(PathValidator, MidStrategyAtTheDefaultPlacementComesTooCloseToJointThree) {
  PathValidator v(config(0.004));
  v.begin(home());
  const PipeBride pb;
  RingSample rs;
  int k = 0;
  while (k < 70000 && v.push_complete(pipe_bride_sample(pb, k * 0.004), rs)) ++k;
  ASSERT_TRUE(v.rejected());
  EXPECT_EQ(v.fault(), PathFault::joint_limit);
  EXPECT_NE(std::strstr(v.reason(), "joint 3"), nullptr) << v.reason();
  EXPECT_EQ(v.validated(), static_cast<std::uint32_t>(k));
}

TEST(PathValidator, FiveDofSamplesAreCompletedWithAForwardDifferenceTwist) {
  const double dt = 0.04;
  PathValidator v(config(dt));
  const PipeBride pb;  // 280 s at 40 ms: slow enough to start from rest
  const auto out = run(v, pipe_bride_points(pb, dt, 200));
  ASSERT_FALSE(v.rejected()) << v.reason();
  ASSERT_EQ(out.size(), 200u);
  EXPECT_TRUE(out.back().last);
  EXPECT_FALSE(out[198].last);
  EXPECT_EQ(out.back().sample.twist, Twist::Zero());
  // Tip velocity by forward difference: r w along the circle.
  const double speed = pb.radius_m * 2 * std::numbers::pi / pb.period_s;
  EXPECT_NEAR(out[10].sample.twist.tail<3>().norm(), speed, 1e-6);
  // Tool axis equals the given q, in the base frame (placement identity).
  const PathSample s = pipe_bride_sample(pb, 10 * dt);
  EXPECT_LT((out[10].sample.pose.R.col(2) - s.pose.R.col(2)).norm(), 1e-12);
}

TEST(PathValidator, NaNIsRejectedAtItsSample) {
  PathValidator v(config(0.04));
  auto pts = pipe_bride_points(PipeBride{}, 0.04, 50);
  pts[17].p.y() = std::numeric_limits<double>::quiet_NaN();
  const auto out = run(v, pts);
  ASSERT_TRUE(v.rejected());
  EXPECT_EQ(v.fault(), PathFault::not_finite);
  EXPECT_EQ(v.fault_index(), 17u);
  EXPECT_EQ(out.size(), 16u);  // sample 16 waits for 17's pose and never leaves
  EXPECT_NE(std::strstr(v.reason(), "sample 17"), nullptr) << v.reason();
}

TEST(PathValidator, TipJumpIsRejectedWithTheFigures) {
  PathValidator v(config(0.04));
  auto pts = pipe_bride_points(PipeBride{}, 0.04, 50);
  for (std::size_t k = 30; k < pts.size(); ++k) pts[k].p.z() += 0.02;
  run(v, pts);
  ASSERT_TRUE(v.rejected());
  EXPECT_EQ(v.fault(), PathFault::position_jump);
  EXPECT_EQ(v.fault_index(), 30u);
  EXPECT_NE(std::strstr(v.reason(), "0.01 m"), nullptr) << v.reason();
}

TEST(PathValidator, AxisJumpIsRejected) {
  PathValidator v(config(0.04));
  auto pts = pipe_bride_points(PipeBride{}, 0.04, 50);
  pts[5].q = Eigen::AngleAxisd(0.2, Vec3::UnitX()) * pts[5].q;
  run(v, pts);
  ASSERT_TRUE(v.rejected());
  EXPECT_EQ(v.fault(), PathFault::axis_jump);
  EXPECT_EQ(v.fault_index(), 5u);
}

TEST(PathValidator, PoseFiveMetresAwayIsUnreachable) {
  PathValidator v(config(0.04));
  PipeBride pb;
  pb.center = Vec3(5.0, 0.6, -0.59);
  const auto out = run(v, pipe_bride_points(pb, 0.04, 10));
  ASSERT_TRUE(v.rejected());
  EXPECT_EQ(v.fault(), PathFault::unreachable);
  EXPECT_EQ(v.fault_index(), 0u);
  EXPECT_TRUE(out.empty());
}

TEST(PathValidator, TooFastAPathIsRefusedForItsJointRates) {
  // The whole turn in 2.8 s: the joints would have to turn far beyond their limits' rates.
  const double dt = 0.004;
  PathValidator v(config(dt));
  PipeBride pb;
  pb.period_s = 2.8;
  run(v, pipe_bride_points(pb, dt, 700));
  ASSERT_TRUE(v.rejected());
  EXPECT_TRUE(v.fault() == PathFault::acceleration_limit || v.fault() == PathFault::velocity_limit)
      << v.reason();
}

TEST(PathValidator, EmptyPathIsRejectedAndBeginResets) {
  PathValidator v(config(0.04));
  RingSample rs;
  v.begin(home());
  EXPECT_FALSE(v.finish(rs));
  EXPECT_EQ(v.fault(), PathFault::empty);
  const auto out = run(v, pipe_bride_points(PipeBride{}, 0.04, 5));
  EXPECT_FALSE(v.rejected()) << v.reason();
  EXPECT_EQ(out.size(), 5u);
}

}  // namespace
}  // namespace arcsym::firmware

namespace arcsym::firmware {
namespace {

// A time-scaled demo (one turn in 28 s at 4 ms): from rest at full path speed the first cycle
// asks for more acceleration than the joints have; the run with cosine ramps does not.
int validate_run(const PipeBrideRun& run, PathValidator& v) {
  v.begin(home());
  RingSample rs;
  const int n = static_cast<int>(std::lround(pipe_bride_run_duration(run) / v.dt()));
  int k = 0;
  while (k < n && v.push_complete(pipe_bride_run_sample(run, k * v.dt()), rs)) ++k;
  return k;
}

TEST(PathValidator, TimeScaledPipeBrideNeedsItsRamps) {
  WeldctlConfig cfg = config(0.004);
  cfg.controller.strategy = Strategy::none;
  PathValidator v(cfg);
  PipeBrideRun run;
  run.path.period_s = 28.0;
  run.ramp_s = 0.0;
  validate_run(run, v);
  ASSERT_TRUE(v.rejected());
  EXPECT_EQ(v.fault(), PathFault::acceleration_limit) << v.reason();
  EXPECT_EQ(v.fault_index(), 0u);
  EXPECT_NE(std::strstr(v.reason(), "from rest"), nullptr) << v.reason();
  run.ramp_s = 2.0;
  EXPECT_EQ(validate_run(run, v), 7500);
  EXPECT_FALSE(v.rejected()) << v.reason();
}

// The acceleration verdict of a joint at its limit, as a message reads it: joint, figure, limit.
struct AccelerationVerdict {
  int joint = 0;
  double accel = 0.0, limit = 0.0;
};

AccelerationVerdict acceleration_verdict(const WeldctlConfig& cfg) {
  PathValidator v(cfg);
  PipeBrideRun run;
  run.path.period_s = 28.0;
  run.ramp_s = 0.0;
  validate_run(run, v);
  AccelerationVerdict a;
  EXPECT_EQ(v.fault(), PathFault::acceleration_limit) << v.reason();
  const char* at = std::strstr(v.reason(), "joint ");
  EXPECT_NE(at, nullptr) << v.reason();
  if (at == nullptr) return a;
  EXPECT_EQ(
      std::sscanf(at, "joint %d acceleration %lf rad/s^2 beyond %lf", &a.joint, &a.accel, &a.limit),
      3)
      << v.reason();
  return a;
}

TEST(PathValidator, TheJointNamedForVelocityIsTheOneBeyondItsOwnLimit) {
  // The time-scaled turn with its ramps, under rate limits it exceeds once up to speed: as for
  // acceleration, the joint named keeps being named when every other joint gets 100 times its
  // limit, and its figure is beyond its own limit.
  const auto verdict = [](const WeldctlConfig& cfg, int& joint, double& rate, double& limit) {
    PathValidator v(cfg);
    PipeBrideRun run;
    run.path.period_s = 28.0;
    run.ramp_s = 2.0;
    validate_run(run, v);
    ASSERT_EQ(v.fault(), PathFault::velocity_limit) << v.reason();
    const char* at = std::strstr(v.reason(), "joint ");
    ASSERT_NE(at, nullptr) << v.reason();
    ASSERT_EQ(std::sscanf(at, "joint %d rate %lf rad/s beyond %lf", &joint, &rate, &limit), 3)
        << v.reason();
  };
  WeldctlConfig cfg = config(0.004);
  cfg.controller.strategy = Strategy::none;
  cfg.supervision.max_velocity.setConstant(0.2);
  int first = 0, joint = 0;
  double rate = 0.0, limit = 0.0;
  verdict(cfg, first, rate, limit);
  ASSERT_GE(first, 1);
  ASSERT_LE(first, 6);
  for (int j = 0; j < 6; ++j)
    if (j != first - 1) cfg.supervision.max_velocity(j) *= 100.0;
  verdict(cfg, joint, rate, limit);
  EXPECT_EQ(joint, first);
  EXPECT_NEAR(limit, 0.2, 1e-6);
  EXPECT_GT(rate, limit);
}

TEST(PathValidator, TheJointNamedForAccelerationIsTheOneBeyondItsOwnLimit) {
  // The time-scaled turn from rest: find the joint it names, then give every other joint a
  // limit 100 times higher. The verdict must still name that joint (the one beyond its limit),
  // with its own limit, not the joint whose figure plus limit is largest.
  WeldctlConfig cfg = config(0.004);
  cfg.controller.strategy = Strategy::none;
  const AccelerationVerdict first = acceleration_verdict(cfg);
  ASSERT_GE(first.joint, 1);
  ASSERT_LE(first.joint, 6);
  for (int j = 0; j < 6; ++j)
    if (j != first.joint - 1) cfg.supervision.max_acceleration(j) *= 100.0;
  const AccelerationVerdict a = acceleration_verdict(cfg);
  EXPECT_EQ(a.joint, first.joint);
  const double own = cfg.supervision.max_acceleration(first.joint - 1);
  EXPECT_NEAR(a.limit, own, 1e-3 * own);
  EXPECT_GT(a.accel, a.limit);
}

}  // namespace
}  // namespace arcsym::firmware

namespace arcsym::firmware {
namespace {

// Five-DOF samples under the six-joint strategy: the roll about q is the validator's choice,
// and it must be one the six joints reach (here the default x hint alone is not).
TEST(PathValidator, FiveDofSamplesUnderTheSixJointStrategyGetAReachableRoll) {
  WeldctlConfig cfg = config(0.04);
  cfg.controller.strategy = Strategy::none;
  PathValidator v(cfg);
  const auto out = run(v, pipe_bride_points(PipeBride{}, 0.04, 300));
  EXPECT_FALSE(v.rejected()) << v.reason();
  ASSERT_EQ(out.size(), 300u);
  EXPECT_EQ(v.start_theta()(6), 0.0);  // the six-joint run holds the virtual joint
  EXPECT_LT(v.figures().max_axis_error, 1e-6);
}

}  // namespace
}  // namespace arcsym::firmware
