// Firmware = core, without qemu: WeldController on simulated drives runs a whole weld (the demo's
// pipe-bride turn, and a five-DOF path as a path file gives it) and every joint it commands on
// the path, the virtual joint included, equals the core's offline run (control_cycle from the
// validated start, sample after sample) to 1e-12 rad. The samples and the start are the
// intake's: the PathValidator's output, as weldctl queues them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "arcsym/firmware/path_validator.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"
#include "firmware_run.hpp"

namespace arcsym::firmware {
namespace {

using testing::demo_config;
using testing::firmware_run;
using testing::ValidatedPath;

constexpr double kTolerance = 1e-12;  // rad

Vec7 home7(const WeldctlConfig& cfg) {
  Vec7 h = Vec7::Zero();
  h.head<6>() = cfg.cell.home;
  return h;
}

ValidatedPath validate_pipe_bride(const WeldctlConfig& cfg, const PipeBrideRun& run,
                                  ValidationFigures* figures = nullptr) {
  PathValidator v(cfg);
  v.begin(home7(cfg));
  ValidatedPath out;
  const double dt = cfg.controller.dt;
  const int n = static_cast<int>(std::floor(pipe_bride_run_duration(run) / dt)) + 1;
  RingSample rs;
  for (int k = 0; k < n; ++k) {
    if (!v.push_complete(pipe_bride_run_sample(run, k * dt), rs)) break;
    out.samples.push_back(rs);
  }
  EXPECT_FALSE(v.rejected()) << v.reason();
  out.start = v.start_theta();
  if (figures != nullptr) *figures = v.figures();
  return out;
}

ValidatedPath validate_five_dof(const WeldctlConfig& cfg, const std::vector<PartSample>& in) {
  PathValidator v(cfg);
  v.begin(home7(cfg));
  ValidatedPath out;
  RingSample rs;
  for (const PartSample& s : in)
    if (v.push(s, rs)) out.samples.push_back(rs);
  if (v.finish(rs)) out.samples.push_back(rs);
  EXPECT_FALSE(v.rejected()) << v.reason();
  out.start = v.start_theta();
  return out;
}

/// The core's offline run of the validated samples from the start: theta after each sample.
std::vector<Vec7> offline(const WeldctlConfig& cfg, const ValidatedPath& p) {
  const Controller core = make_controller(controller_config(cfg));
  std::vector<Vec7> out;
  Vec7 theta = p.start;
  for (const RingSample& s : p.samples) {
    theta = control_cycle(core, theta, s.sample).theta_next;
    out.push_back(theta);
  }
  return out;
}

void expect_same(const std::vector<Vec7>& fw, const std::vector<Vec7>& core) {
  // Every sample executed, and each command the core's (over the common part first, so a run
  // that stopped early still says where and by how much it left the core's).
  EXPECT_EQ(fw.size(), core.size())
      << "the firmware executed " << fw.size() << " of " << core.size() << " samples";
  double worst = 0.0, virtual_travel = 0.0;
  std::size_t worst_at = 0;
  for (std::size_t k = 0; k < std::min(fw.size(), core.size()); ++k) {
    const double d = (fw[k] - core[k]).cwiseAbs().maxCoeff();
    if (!(d <= worst)) worst = d, worst_at = k;
    virtual_travel = std::max(virtual_travel, std::abs(core[k](6) - core[0](6)));
  }
  EXPECT_LE(worst, kTolerance) << "firmware and core part at sample " << worst_at << " by " << worst
                               << " rad";
  // The virtual joint moves on these runs, so carrying it from cycle to cycle matters.
  EXPECT_GT(virtual_travel, 1e-2);
}

TEST(FirmwareEqualsCore, TheDemosPipeBrideTurnIsCommandedAsTheCoreComputesIt) {
  const WeldctlConfig cfg = demo_config();
  PipeBrideRun run;
  run.path.period_s = 56.0;  // the demo's turn: the paper's 280 s time-scaled by 5
  run.ramp_s = 1.0;
  const ValidatedPath p = validate_pipe_bride(cfg, run);
  ASSERT_EQ(p.samples.size(), static_cast<std::size_t>(std::floor(57.0 / 0.004)) + 1);
  expect_same(firmware_run(cfg, p), offline(cfg, p));
}

TEST(FirmwareEqualsCore, TheValidatorsFiguresAreThoseOfTheCommandsTheFirmwareExecutes) {
  // What `weldpath check` and the intake's accept report (the largest joint rate and
  // acceleration, the smallest margin) are the differences of the commands executed: rates from
  // the validated start, accelerations from rest.
  const WeldctlConfig cfg = demo_config();
  PipeBrideRun run;
  run.path.period_s = 56.0;
  run.ramp_s = 1.0;
  ValidationFigures f;
  const ValidatedPath p = validate_pipe_bride(cfg, run, &f);
  const std::vector<Vec7> cmd = firmware_run(cfg, p);
  ASSERT_EQ(cmd.size(), p.samples.size());
  ASSERT_EQ(f.samples, p.samples.size());
  const double dt = cfg.controller.dt;
  Vec6 prev = p.start.head<6>(), prev_rate = Vec6::Zero();
  Vec6 max_rate = Vec6::Zero(), max_accel = Vec6::Zero(), min_margin = Vec6::Constant(1e9);
  for (const Vec7& c : cmd) {
    const Vec6 q = c.head<6>();
    const Vec6 rate = (q - prev) / dt;
    max_rate = max_rate.cwiseMax(rate.cwiseAbs());
    max_accel = max_accel.cwiseMax(((rate - prev_rate) / dt).cwiseAbs());
    min_margin = min_margin.cwiseMin(limit_margins(cfg.cell.model.limits, q));
    prev = q;
    prev_rate = rate;
  }
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(f.max_rate(i), max_rate(i), 1e-9 * max_rate(i)) << "joint " << i + 1;
    EXPECT_NEAR(f.max_acceleration(i), max_accel(i), 1e-9 * max_accel(i)) << "joint " << i + 1;
    EXPECT_EQ(f.min_margin(i), min_margin(i)) << "joint " << i + 1;
  }
}

TEST(FirmwareEqualsCore, AFiveDofPathFromAFileIsCommandedAsTheCoreComputesIt) {
  // A path file's content: tip and tool axis only (the validator completes the frame and the
  // twist by forward differences), here the demo's turn written out as such a file would hold
  // it, from rest to rest.
  const WeldctlConfig cfg = demo_config();
  PipeBrideRun run;
  run.path.period_s = 56.0;
  run.ramp_s = 1.0;
  std::vector<PartSample> in;
  for (int k = 0; k * 0.004 <= pipe_bride_run_duration(run); ++k) {
    const PathSample s = pipe_bride_run_sample(run, k * 0.004);
    in.push_back({s.pose.p, s.pose.R.col(2)});
  }
  const ValidatedPath p = validate_five_dof(cfg, in);
  ASSERT_EQ(p.samples.size(), in.size());
  ASSERT_TRUE(p.samples.back().last);
  expect_same(firmware_run(cfg, p), offline(cfg, p));
}

}  // namespace
}  // namespace arcsym::firmware
