// The arc in a run, on simulated drives with a simulated power source: the torch waits at the
// segment's first sample for the arc and at its end for the burn-back, yet commands exactly
// what it commands without a power source (the wait changes when, not what); an arc that never
// strikes, goes out or whose source faults stops the run under its reason, with the arc off; and
// the validator's side: arc segments checked, and an arc switched while the torch moves refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "arcsym/firmware/path_validator.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"
#include "firmware_run.hpp"

namespace arcsym::firmware {
namespace {

using testing::demo_config;
using testing::ValidatedPath;

constexpr std::uint32_t kRest = 300;  // samples held at the end of the turn (1.2 s at rest)

WeldctlConfig arc_config(bool with_source) {
  WeldctlConfig cfg = demo_config();
  cfg.power_source.node = with_source ? 10 : 0;
  cfg.power_source.preflow_s = 0.1;           // 25 cycles
  cfg.power_source.ignition_timeout_s = 0.3;  // 75 cycles (the simulated arc takes 120 ms)
  cfg.power_source.burnback_s = 0.08;         // 20 cycles
  cfg.power_source.postflow_s = 0.2;          // 50 cycles
  return cfg;
}

Vec7 home7(const WeldctlConfig& cfg) {
  Vec7 h = Vec7::Zero();
  h.head<6>() = cfg.cell.home;
  return h;
}

// The demo's pipe-bride turn (56 s) from rest to rest, then kRest samples at its end pose; the
// arc burns over the turn, from its first sample to its last.
ValidatedPath weld(const WeldctlConfig& cfg, std::uint32_t& turn_samples) {
  PipeBrideRun run;
  run.path.period_s = 56.0;
  run.ramp_s = 1.0;
  const double dt = cfg.controller.dt;
  std::vector<PathSample> samples;
  for (int k = 0; k * dt <= pipe_bride_run_duration(run); ++k)
    samples.push_back(pipe_bride_run_sample(run, k * dt));
  turn_samples = static_cast<std::uint32_t>(samples.size());
  PathSample rest = samples.back();
  rest.twist.setZero();
  for (std::uint32_t k = 0; k < kRest; ++k) samples.push_back(rest);
  PathValidator v(cfg);
  v.begin(home7(cfg));
  const ArcSegment seg{0, turn_samples, 0.0};
  char why[160] = "";
  EXPECT_TRUE(v.set_arc_segments(&seg, 1, why, sizeof why)) << why;
  ValidatedPath out;
  RingSample rs;
  for (const PathSample& s : samples) {
    if (!v.push_complete(s, rs)) break;
    out.samples.push_back(rs);
  }
  EXPECT_FALSE(v.rejected()) << v.reason();
  out.samples.back().last = true;
  out.start = v.start_theta();
  return out;
}

// A run with its arc log: the arc's state changes.
struct ArcRun : testing::SimRun {
  std::vector<LogRecord> arc_log;
};

enum class Inject { none, no_ignition, lose_arc, fault };

// WeldController on simulated drives and source; `inject` happens `at` cycles into welding (an
// ignition that never comes, from the start).
ArcRun run_arc(const WeldctlConfig& cfg, const ValidatedPath& p, Inject inject = Inject::none,
               int at = 0) {
  int welding = 0;
  bool first = true;
  ArcRun out;
  static_cast<testing::SimRun&>(out) = testing::run_on_sim_drives(
      cfg, p, [&](hal::sim::SimDriveBus& bus, const ControllerStatus& st) {
        if (first && inject == Inject::no_ignition) bus.power_source().inject_no_ignition();
        first = false;
        if (static_cast<ArcState>(st.arc_state) == ArcState::welding && ++welding == at) {
          if (inject == Inject::lose_arc) bus.power_source().lose_arc();
          if (inject == Inject::fault) bus.power_source().inject_fault();
        }
      });
  for (const LogRecord& r : out.log)
    if (r.kind == LogKind::arc) out.arc_log.push_back(r);
  return out;
}

std::vector<ArcState> states(const ArcRun& r) {
  std::vector<ArcState> s;
  for (const LogRecord& l : r.arc_log) s.push_back(static_cast<ArcState>(l.a));
  return s;
}

TEST(ArcRun, TheTorchWaitsForTheArcAndCommandsWhatTheDryRunCommands) {
  std::uint32_t turn = 0;
  const WeldctlConfig with = arc_config(true);
  const ValidatedPath p = weld(with, turn);
  const ArcRun dry = run_arc(arc_config(false), p);
  const ArcRun arc = run_arc(with, p);
  ASSERT_EQ(arc.end.last_stop, StopReason::path_complete);
  ASSERT_EQ(dry.end.last_stop, StopReason::path_complete);
  ASSERT_EQ(arc.commands.size(), p.samples.size());
  ASSERT_EQ(dry.commands.size(), p.samples.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < p.samples.size(); ++k)
    worst = std::max(worst, (arc.commands[k] - dry.commands[k]).cwiseAbs().maxCoeff());
  EXPECT_EQ(worst, 0.0) << "waiting for the arc changed what the torch is commanded";
  EXPECT_FALSE(arc.quick_stop);
  EXPECT_EQ(arc.end.arcs_established, 1u);
  // It waited: pre-flow (25 cycles) and the strike (120 ms = 30 cycles) at the start, the
  // burn-back (20) at the end, give or take the cycle that notices each change.
  EXPECT_GE(arc.end.arc_hold_cycles, 25u + 30u + 20u);
  EXPECT_LE(arc.end.arc_hold_cycles, 25u + 30u + 20u + 4u);
  EXPECT_EQ(dry.end.arc_hold_cycles, 0u);
  EXPECT_TRUE(dry.arc_log.empty());
  const std::vector<ArcState> want = {ArcState::preflow,  ArcState::striking, ArcState::welding,
                                      ArcState::burnback, ArcState::postflow, ArcState::off};
  EXPECT_EQ(states(arc), want);
  // The arc was struck at the first sample and ended at the first sample past the segment.
  ASSERT_EQ(arc.arc_log.size(), want.size());
  EXPECT_EQ(arc.arc_log[2].code, 0u);
  EXPECT_EQ(arc.arc_log[3].code, turn);
  EXPECT_GT(arc.arc_log[2].value, 100.0);  // the current of a burning arc [A]
  EXPECT_EQ(arc.outputs.digital, 0);       // all off at the end
}

TEST(ArcRun, AnArcThatNeverStrikesStopsTheRunBeforeTheTorchMovesAlongTheSeam) {
  std::uint32_t turn = 0;
  const WeldctlConfig cfg = arc_config(true);
  const ArcRun r = run_arc(cfg, weld(cfg, turn), Inject::no_ignition);
  EXPECT_EQ(r.end.last_stop, StopReason::arc_not_established);
  EXPECT_EQ(r.end.state, ControllerState::idle);
  EXPECT_FALSE(r.quick_stop);
  EXPECT_TRUE(r.commands.empty()) << r.commands.size() << " samples taken without an arc";
  EXPECT_EQ(r.end.arcs_established, 0u);
  EXPECT_EQ(r.outputs.digital, 0);
  const std::vector<ArcState> want = {ArcState::preflow, ArcState::striking, ArcState::postflow,
                                      ArcState::off};
  EXPECT_EQ(states(r), want);
}

TEST(ArcRun, AnArcLostMidSeamStopsTheRunUnderItsReason) {
  std::uint32_t turn = 0;
  const WeldctlConfig cfg = arc_config(true);
  const ArcRun r = run_arc(cfg, weld(cfg, turn), Inject::lose_arc, 1000);
  EXPECT_EQ(r.end.last_stop, StopReason::arc_lost);
  EXPECT_EQ(r.end.state, ControllerState::idle);
  EXPECT_FALSE(r.quick_stop);  // a controlled stop: the drives are fine
  EXPECT_GT(r.commands.size(), 900u);
  EXPECT_LT(r.commands.size(), 1100u);
  EXPECT_EQ(r.outputs.digital, 0);
}

TEST(ArcRun, AFaultOfThePowerSourceStopsTheRun) {
  std::uint32_t turn = 0;
  const WeldctlConfig cfg = arc_config(true);
  const ArcRun r = run_arc(cfg, weld(cfg, turn), Inject::fault, 500);
  EXPECT_EQ(r.end.last_stop, StopReason::arc_fault);
  EXPECT_EQ(r.end.state, ControllerState::idle);
  EXPECT_FALSE(r.quick_stop);
  EXPECT_EQ(r.outputs.digital, 0);
}

TEST(ArcRun, TheValidatorRefusesAnArcSwitchedWhileTheTorchMoves) {
  const WeldctlConfig cfg = arc_config(true);
  PipeBrideRun run;
  run.path.period_s = 14.0;
  run.ramp_s = 1.0;
  PathValidator v(cfg);
  v.begin(home7(cfg));
  const ArcSegment seg{1000, 2000, 0.0};  // 4 s in: at full speed
  char why[160] = "";
  ASSERT_TRUE(v.set_arc_segments(&seg, 1, why, sizeof why)) << why;
  RingSample rs;
  for (int k = 0; k < 1500 && !v.rejected(); ++k)
    v.push_complete(pipe_bride_run_sample(run, k * cfg.controller.dt), rs);
  ASSERT_TRUE(v.rejected());
  EXPECT_EQ(v.fault(), PathFault::arc_while_moving);
  EXPECT_EQ(v.fault_index(), 1000u);
  EXPECT_NE(std::string(v.reason()).find("the arc switches on while joint"), std::string::npos)
      << v.reason();
  // The joint named is one of the six, moving faster than it could stop in one cycle.
  int joint = 0;
  double rate = 0.0;
  const char* at = std::strstr(v.reason(), "while joint ");
  ASSERT_NE(at, nullptr);
  ASSERT_EQ(std::sscanf(at, "while joint %d moves at %lf", &joint, &rate), 2) << v.reason();
  ASSERT_GE(joint, 1);
  ASSERT_LE(joint, 6);
  EXPECT_GT(std::abs(rate), cfg.supervision.max_acceleration(joint - 1) * cfg.controller.dt)
      << v.reason();
  // With every other joint allowed a million times its acceleration (so only the joint named
  // could still not stop in one cycle), the same sample is refused naming the same joint.
  WeldctlConfig only = cfg;
  for (int j = 0; j < 6; ++j)
    if (j != joint - 1) only.supervision.max_acceleration(j) *= 1e6;
  PathValidator w(only);
  w.begin(home7(only));
  ASSERT_TRUE(w.set_arc_segments(&seg, 1, why, sizeof why)) << why;
  for (int k = 0; k < 1500 && !w.rejected(); ++k)
    w.push_complete(pipe_bride_run_sample(run, k * only.controller.dt), rs);
  ASSERT_EQ(w.fault(), PathFault::arc_while_moving) << w.reason();
  EXPECT_EQ(w.fault_index(), 1000u);
  int again = 0;
  const char* at2 = std::strstr(w.reason(), "while joint ");
  ASSERT_NE(at2, nullptr);
  ASSERT_EQ(std::sscanf(at2, "while joint %d", &again), 1) << w.reason();
  EXPECT_EQ(again, joint) << w.reason();
}

TEST(ArcRun, ArcSegmentsOutOfOrderOrAfterTheSamplesAreRefused) {
  const WeldctlConfig cfg = arc_config(true);
  PathValidator v(cfg);
  v.begin(home7(cfg));
  char why[160] = "";
  const ArcSegment overlap[2] = {{0, 100, 0.0}, {50, 200, 0.0}};
  EXPECT_FALSE(v.set_arc_segments(overlap, 2, why, sizeof why));
  EXPECT_NE(std::string(why).find("arc segment 2 (from sample 50) overlaps"), std::string::npos)
      << why;
  const ArcSegment empty{10, 10, 0.0};
  EXPECT_FALSE(v.set_arc_segments(&empty, 1, why, sizeof why));
  EXPECT_NE(std::string(why).find("empty"), std::string::npos) << why;
  const ArcSegment feed{0, 10, 31.0};
  EXPECT_FALSE(v.set_arc_segments(&feed, 1, why, sizeof why));
  EXPECT_NE(std::string(why).find("wire feed"), std::string::npos) << why;
  // The bounds themselves are allowed: segments that touch (one ends where the next begins),
  // and the wire feed's range [0, 30] m/min at both ends.
  const ArcSegment touching[2] = {{0, 100, 0.0}, {100, 200, 30.0}};
  EXPECT_TRUE(v.set_arc_segments(touching, 2, why, sizeof why)) << why;
  // A refusal names the segment it is about, counted from 1.
  const ArcSegment second_bad[2] = {{0, 10, 6.5}, {20, 30, -1.0}};
  EXPECT_FALSE(v.set_arc_segments(second_bad, 2, why, sizeof why));
  EXPECT_NE(std::string(why).find("arc segment 2: wire feed"), std::string::npos) << why;
  const ArcSegment second_empty[2] = {{0, 10, 6.5}, {20, 20, 6.5}};
  EXPECT_FALSE(v.set_arc_segments(second_empty, 2, why, sizeof why));
  EXPECT_NE(std::string(why).find("arc segment 2 is empty"), std::string::npos) << why;
  std::vector<ArcSegment> many(kMaxArcSegments + 1);
  for (std::size_t k = 0; k < many.size(); ++k)
    many[k] = {static_cast<std::uint32_t>(2 * k), static_cast<std::uint32_t>(2 * k + 1), 0.0};
  EXPECT_FALSE(v.set_arc_segments(many.data(), many.size(), why, sizeof why));
  EXPECT_TRUE(v.set_arc_segments(many.data(), kMaxArcSegments, why, sizeof why)) << why;
  EXPECT_EQ(v.arc_segments(), kMaxArcSegments);
  RingSample rs;
  PipeBrideRun run;
  v.push_complete(pipe_bride_run_sample(run, 0.0), rs);
  EXPECT_FALSE(v.set_arc_segments(many.data(), 1, why, sizeof why));
  EXPECT_NE(std::string(why).find("after the first sample"), std::string::npos) << why;
}

}  // namespace
}  // namespace arcsym::firmware
