// Firmware = core, without qemu: WeldController on simulated drives runs a whole weld (the demo's
// pipe-bride turn, and a five-DOF path as a path file gives it) and every joint it commands on
// the path, the virtual joint included, equals the core's offline run (control_cycle from the
// validated start, sample after sample) to 1e-12 rad. The samples and the start are the
// intake's: the PathValidator's output, as weldctl queues them.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "arcsym/firmware/config_file.hpp"
#include "arcsym/firmware/path_validator.hpp"
#include "arcsym/firmware/weld_controller.hpp"
#include "arcsym/hal/sim/sim_drive_bus.hpp"
#include "arcsym/pipe_bride.hpp"

namespace arcsym::firmware {
namespace {

constexpr double kTolerance = 1e-12;  // rad

/// The demo's weldctl configuration (tools/arcsym.d/demo.sh): the mean-joint strategy at the
/// placement `weldpath place` found, its theta_Lambda, k = 5; read as weldctl reads it.
WeldctlConfig demo_config() {
  const ConfigResult r = parse_config(
      "[controller]\n"
      "cycle_ms = 4.0\n"
      "strategy = \"mean\"\n"
      "theta_bar = [1.074223, -0.697492, 2.736508, -0.065876, 1.264820, -0.883912]\n"
      "k_null = 5\n"
      "[bus]\n"
      "interface = \"sim\"\n"
      "[placement]\n"
      "xyz = [0.356592, 0.0620453, 0.151352]\n"
      "yaw = 0.282006\n",
      "demo.toml");
  EXPECT_TRUE(r.ok) << r.error;
  return r.config;
}

/// What the intake hands the cycle: validated samples (base frame) and the start configuration.
struct ValidatedPath {
  std::vector<RingSample> samples;
  Vec7 start = Vec7::Zero();
};

Vec7 home7(const WeldctlConfig& cfg) {
  Vec7 h = Vec7::Zero();
  h.head<6>() = cfg.home;
  return h;
}

ValidatedPath validate_pipe_bride(const WeldctlConfig& cfg, const PipeBrideRun& run) {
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
  const Controller core = make_controller(cfg.controller);
  std::vector<Vec7> out;
  Vec7 theta = p.start;
  for (const RingSample& s : p.samples) {
    theta = control_cycle(core, theta, s.sample).theta_next;
    out.push_back(theta);
  }
  return out;
}

/// WeldController on simulated drives: the ring fed as it drains (as the intake streams), START
/// posted with the validated start; the command of each path sample recorded (joints published,
/// virtual joint from the status).
std::vector<Vec7> firmware_run(const WeldctlConfig& cfg, const ValidatedPath& p) {
  hal::sim::SimConfig sc;
  for (std::size_t i = 0; i < 6; ++i) sc.initial_rad[i] = cfg.home(static_cast<int>(i));
  sc.cycle_ns = static_cast<std::int64_t>(cfg.controller.dt * 1e9);
  hal::sim::SimDriveBus bus(sc);
  EXPECT_EQ(bus.bring_up(), hal::BusStatus::Ok);
  auto ring = std::make_unique<WeldPathRing>();
  CommandMailbox mailbox;
  WeldLogRing log;
  WeldController ctl(cfg, *ring, mailbox, log);
  hal::JointVector targets{};
  for (std::size_t i = 0; i < 6; ++i) targets[i] = cfg.home(static_cast<int>(i));
  hal::CycleFeedback fb;
  bus.cycle(targets, fb);
  ctl.enable(fb);

  std::size_t fed = 0;
  auto feed = [&] {
    while (fed < p.samples.size() && ring->push(p.samples[fed])) ++fed;
  };
  feed();
  EXPECT_TRUE(
      mailbox.post({Command::start, static_cast<std::uint32_t>(p.samples.size()), 1, p.start}));
  std::vector<Vec7> out;
  const std::size_t limit = p.samples.size() + 200000;  // the approach and the stop included
  for (std::size_t k = 0; k < limit; ++k) {
    bus.cycle(targets, fb);
    hal::FaultEvent ev;
    const bool have = bus.next_fault(ev);
    const std::uint32_t before = ctl.status().path_index;
    const TickOutput o = ctl.tick(fb, have ? &ev : nullptr);
    EXPECT_FALSE(o.quick_stop);
    targets = o.targets;
    const ControllerStatus& st = ctl.status();
    if (st.path_index != before) {  // one path sample executed this cycle
      Vec7 c;
      for (int i = 0; i < 6; ++i) c(i) = targets[static_cast<std::size_t>(i)];
      c(6) = st.virtual_joint;
      out.push_back(c);
    }
    feed();
    if (st.state == ControllerState::idle || st.state == ControllerState::fault) break;
  }
  EXPECT_EQ(ctl.status().state, ControllerState::idle);
  EXPECT_EQ(ctl.status().last_stop, StopReason::path_complete);
  return out;
}

void expect_same(const std::vector<Vec7>& fw, const std::vector<Vec7>& core) {
  ASSERT_EQ(fw.size(), core.size());
  double worst = 0.0, virtual_travel = 0.0;
  std::size_t worst_at = 0;
  for (std::size_t k = 0; k < fw.size(); ++k) {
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
