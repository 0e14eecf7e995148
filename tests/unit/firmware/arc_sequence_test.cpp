// ArcSequence on its own, cycle by cycle at 4 ms: the outputs of every state (gas, trigger, wire),
// the exact number of cycles each timed state lasts, when the torch may travel, and each failure
// (no arc within the ignition timeout, the arc lost, the source faulted) with what follows it.
#include <gtest/gtest.h>

#include "arcsym/firmware/arc_sequence.hpp"

namespace arcsym::firmware {
namespace {

constexpr double kDt = 0.004;

PowerSourceSettings settings() {
  PowerSourceSettings s;
  s.node = 10;
  s.preflow_s = 0.3;           // 75 cycles
  s.ignition_timeout_s = 0.2;  // 50 cycles
  s.burnback_s = 0.08;         // 20 cycles
  s.postflow_s = 0.5;          // 125 cycles
  s.wire_feed_m_min = 8.0;
  return s;
}

hal::ArcFeedback source(bool established, bool fault = false) {
  hal::ArcFeedback f;
  f.present = true;
  f.ready = !fault;
  f.established = established;
  f.fault = fault;
  return f;
}

// Steps until the state differs from `s`; returns the cycles it took (the changing one included).
int cycles_in(ArcSequence& a, ArcState s, bool want, const hal::ArcFeedback& fb, ArcStep& last) {
  for (int k = 1; k < 100000; ++k) {
    last = a.step(want, 0.0, fb);
    if (a.state() != s) return k;
  }
  return -1;
}

TEST(ArcSequence, AWeldFromGasToGasWithTheTimesConfigured) {
  ArcSequence a(settings(), kDt);
  ArcStep st = a.step(true, 0.0, source(false));
  EXPECT_EQ(a.state(), ArcState::preflow);
  EXPECT_TRUE(st.changed);
  EXPECT_TRUE(st.command.gas);
  EXPECT_FALSE(st.command.arc_on);
  EXPECT_EQ(st.command.wire_feed_m_min, 0.0);
  EXPECT_FALSE(st.may_travel);
  // Pre-flow: 75 cycles of gas only, then the strike.
  EXPECT_EQ(cycles_in(a, ArcState::preflow, true, source(false), st), 75);
  EXPECT_EQ(a.state(), ArcState::striking);
  EXPECT_TRUE(st.command.gas && st.command.arc_on);
  EXPECT_EQ(st.command.wire_feed_m_min, 8.0);  // the configured default
  EXPECT_FALSE(st.may_travel);
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(a.step(true, 0.0, source(false)).may_travel);
  st = a.step(true, 0.0, source(true));
  EXPECT_EQ(a.state(), ArcState::welding);
  EXPECT_TRUE(st.may_travel);
  EXPECT_EQ(st.failure, StopReason::none);
  for (int k = 0; k < 1000; ++k) EXPECT_TRUE(a.step(true, 0.0, source(true)).may_travel);
  // The segment ends: burn-back (trigger held, wire stopped) for 20 cycles, the torch waiting.
  st = a.step(false, 0.0, source(true));
  EXPECT_EQ(a.state(), ArcState::burnback);
  EXPECT_TRUE(st.command.arc_on && st.command.gas);
  EXPECT_EQ(st.command.wire_feed_m_min, 0.0);
  EXPECT_FALSE(st.may_travel);
  EXPECT_EQ(cycles_in(a, ArcState::burnback, false, source(true), st), 20);
  EXPECT_EQ(a.state(), ArcState::postflow);
  EXPECT_TRUE(st.may_travel);  // the torch leaves under the gas
  EXPECT_TRUE(st.command.gas);
  EXPECT_FALSE(st.command.arc_on);
  EXPECT_EQ(cycles_in(a, ArcState::postflow, false, source(false), st), 125);
  EXPECT_EQ(a.state(), ArcState::off);
  EXPECT_FALSE(st.command.gas || st.command.arc_on || st.command.wire_inch);
}

TEST(ArcSequence, ASegmentsOwnWireFeedIsTheSetPoint) {
  ArcSequence a(settings(), kDt);
  ArcStep st;
  for (int k = 0; k < 76; ++k) st = a.step(true, 11.5, source(false));
  EXPECT_EQ(a.state(), ArcState::striking);
  EXPECT_EQ(st.command.wire_feed_m_min, 11.5);
}

TEST(ArcSequence, NoArcWithinTheIgnitionTimeoutFailsAndReleasesTheTrigger) {
  ArcSequence a(settings(), kDt);
  ArcStep st;
  for (int k = 0; k < 76; ++k) st = a.step(true, 0.0, source(false));
  ASSERT_EQ(a.state(), ArcState::striking);
  // 50 cycles of striking are allowed; the 51st without an arc fails.
  for (int k = 0; k < 50; ++k) {
    st = a.step(true, 0.0, source(false));
    ASSERT_EQ(st.failure, StopReason::none) << k;
    ASSERT_EQ(a.state(), ArcState::striking);
  }
  st = a.step(true, 0.0, source(false));
  EXPECT_EQ(st.failure, StopReason::arc_not_established);
  EXPECT_EQ(a.state(), ArcState::postflow);
  EXPECT_FALSE(st.command.arc_on);
  EXPECT_EQ(st.command.wire_feed_m_min, 0.0);
  EXPECT_TRUE(st.command.gas);
  // Still wanted (the run is stopping): no new strike, the post-flow runs out.
  for (int k = 0; k < 200; ++k) {
    st = a.step(true, 0.0, source(false));
    EXPECT_FALSE(st.command.arc_on);
    EXPECT_EQ(st.failure, StopReason::none);
  }
  EXPECT_EQ(a.state(), ArcState::off);
  // Once the want has gone, the next segment strikes again.
  a.step(false, 0.0, source(false));
  a.step(true, 0.0, source(false));
  EXPECT_EQ(a.state(), ArcState::preflow);
}

TEST(ArcSequence, AnArcLostWhileWeldingFails) {
  ArcSequence a(settings(), kDt);
  for (int k = 0; k < 76; ++k) a.step(true, 0.0, source(false));
  a.step(true, 0.0, source(true));
  ASSERT_EQ(a.state(), ArcState::welding);
  const ArcStep st = a.step(true, 0.0, source(false));
  EXPECT_EQ(st.failure, StopReason::arc_lost);
  EXPECT_FALSE(st.command.arc_on);
  EXPECT_FALSE(st.may_travel);
  EXPECT_EQ(a.state(), ArcState::postflow);
}

TEST(ArcSequence, AFaultOfTheSourceFailsInEveryStateThatUsesIt) {
  for (int before : {1, 76, 80}) {  // pre-flow, striking, welding
    ArcSequence a(settings(), kDt);
    for (int k = 0; k < before; ++k) a.step(true, 0.0, source(k >= 77));
    const ArcState was = a.state();
    const ArcStep st = a.step(true, 0.0, source(false, true));
    EXPECT_EQ(st.failure, StopReason::arc_fault) << to_string(was);
    EXPECT_FALSE(st.command.arc_on);
  }
  // Asked to strike with the source in fault: refused before the gas opens.
  ArcSequence a(settings(), kDt);
  const ArcStep st = a.step(true, 0.0, source(false, true));
  EXPECT_EQ(st.failure, StopReason::arc_fault);
  EXPECT_FALSE(st.command.gas);
  EXPECT_EQ(a.state(), ArcState::off);
}

TEST(ArcSequence, AStopBurnsTheWireBackFirst) {
  ArcSequence a(settings(), kDt);
  for (int k = 0; k < 76; ++k) a.step(true, 0.0, source(false));
  a.step(true, 0.0, source(true));
  ASSERT_EQ(a.state(), ArcState::welding);
  a.stop();
  EXPECT_EQ(a.state(), ArcState::burnback);
  ArcStep st;
  EXPECT_EQ(cycles_in(a, ArcState::burnback, false, source(true), st), 20);
  EXPECT_EQ(a.state(), ArcState::postflow);
  // A stop during the pre-flow closes the gas after the post-flow, never strikes.
  ArcSequence b(settings(), kDt);
  b.step(true, 0.0, source(false));
  b.stop();
  EXPECT_EQ(b.state(), ArcState::postflow);
  EXPECT_FALSE(b.step(false, 0.0, source(false)).command.arc_on);
}

TEST(ArcSequence, WithoutAPowerSourceNothingIsSwitchedAndTheTorchAlwaysTravels) {
  PowerSourceSettings s = settings();
  s.node = 0;
  ArcSequence a(s, kDt);
  for (int k = 0; k < 500; ++k) {
    const ArcStep st = a.step(k % 200 < 150, 0.0, hal::ArcFeedback{});
    EXPECT_TRUE(st.may_travel);
    EXPECT_FALSE(st.command.gas || st.command.arc_on);
    EXPECT_EQ(st.failure, StopReason::none);
  }
  EXPECT_EQ(a.state(), ArcState::off);
}

}  // namespace
}  // namespace arcsym::firmware
