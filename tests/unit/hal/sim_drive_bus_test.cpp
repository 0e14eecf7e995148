// The in-process simulated drives behind DriveBus (for firmware unit tests).
#include <gtest/gtest.h>

#include "arcsym/hal/sim/sim_drive_bus.hpp"

namespace hal = arcsym::hal;

TEST(SimDriveBus, FollowsAndQuantises) {
  hal::sim::SimConfig c;
  hal::sim::SimDriveBus bus(c);
  hal::CycleFeedback fb{};
  EXPECT_EQ(bus.cycle({}, fb), hal::BusStatus::NotReady);
  ASSERT_EQ(bus.bring_up(), hal::BusStatus::Ok);
  const hal::JointVector q = {0.001, 0.002, -0.003, 0.004, 0.005, 0.006};
  ASSERT_EQ(bus.cycle(q, fb), hal::BusStatus::Ok);
  const auto enc = hal::puma560_encoders();
  for (std::size_t i = 0; i < hal::kAxes; ++i) {
    EXPECT_EQ(fb.axes[i].position_counts, hal::joint_to_counts(enc[i], q[i]).counts);
    EXPECT_EQ(fb.axes[i].state, hal::canopen::Cia402State::OperationEnabled);
  }
}

TEST(SimDriveBus, VelocityLimitAndFirstOrderLag) {
  hal::sim::SimConfig c;
  c.tau_s = 0.02;
  hal::sim::SimDriveBus bus(c);
  ASSERT_EQ(bus.bring_up(), hal::BusStatus::Ok);
  hal::CycleFeedback fb{};
  hal::JointVector q{};
  q[0] = 1.0;
  bus.cycle(q, fb);
  // One 4 ms step of a 20 ms lag covers 1 - exp(-0.2) = 18 % of 1 rad, but the 2 rad/s limit
  // allows only 0.008 rad.
  EXPECT_NEAR(fb.axes[0].position_rad, 0.008, 1e-5);
}

TEST(SimDriveBus, InjectedFaultsAreReportedAndStopTheOthers) {
  hal::sim::SimConfig c;
  hal::sim::SimDriveBus bus(c);
  ASSERT_EQ(bus.bring_up(), hal::BusStatus::Ok);
  hal::CycleFeedback fb{};
  bus.inject_heartbeat_loss(1);
  int cycles = 0;
  hal::FaultEvent e{};
  while (!bus.next_fault(e) && cycles < 100) {
    bus.cycle({}, fb);
    ++cycles;
  }
  EXPECT_EQ(e.kind, hal::FaultKind::HeartbeatLost);
  EXPECT_EQ(e.node, 2);
  EXPECT_EQ(cycles, 16);  // first cycle with more than 60 ms of silence at 4 ms per cycle
  EXPECT_EQ(fb.axes[0].state, hal::canopen::Cia402State::QuickStopActive);
  bus.inject_fault(4, 0x8611, 0x21);
  ASSERT_TRUE(bus.next_fault(e));
  EXPECT_EQ(e.emcy_code, 0x8611);
  EXPECT_EQ(e.node, 5);
}
