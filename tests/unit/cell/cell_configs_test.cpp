// derive_configs: every module's configuration comes from the one cell (the shipped Puma cell with
// its node ids, speeds, limits, home and drive limits changed, so that a value taken from a
// default instead of the cell shows), and joint limits become drive counts in one way whatever
// the encoder's sign.
#include <gtest/gtest.h>

#include "arcsym/cell/cell_configs.hpp"
#include "arcsym/cell/cell_file.hpp"

namespace arcsym::cell {
namespace {

#ifndef ARCSYM_SOURCE_DIR
#error "ARCSYM_SOURCE_DIR must name the source tree"
#endif

/// The shipped Puma cell with other limits and home, node ids 11..16, drives rated 3.14 rad/s
/// (joint 4: 1.25) and other software position limits.
Cell altered_cell() {
  const CellResult r =
      load_cell_file(std::string(ARCSYM_SOURCE_DIR) + "/firmware/cells/puma560-torch.toml");
  EXPECT_TRUE(r.ok) << r.error;
  Cell c = r.cell;
  c.model.limits.min << -6.2, -3.1, -3.0, -6.1, -6.0, -5.9;
  c.model.limits.max << 6.2, 3.1, 3.0, 6.1, 6.0, 5.9;
  c.model.theta_R = 0.5 * (c.model.limits.min + c.model.limits.max);
  c.home << 0.1, -1.5, 1.4, -1.2, -1.5, 0.2;
  for (std::size_t i = 0; i < 6; ++i) {
    c.drives[i].node_id = static_cast<std::uint8_t>(11 + i);
    c.drives[i].max_velocity = 3.14;
    c.drives[i].setup.max_position_counts = static_cast<std::int32_t>(1000 + i);
  }
  c.drives[3].max_velocity = 1.25;
  return c;
}

TEST(CellConfigs, EveryConfigurationTakesTheCellsDrivesAndRobot) {
  const Cell c = altered_cell();
  BusSettings bus;
  bus.timing.heartbeat_ms = 25;
  bus.timing.heartbeat_timeout_ms = 90;
  bus.timing.bitrate = 500'000;
  bus.kind = hal::BusKind::Vcan;
  bus.power_source_node = 40;
  ControllerSettings s;
  s.dt = 0.002;
  s.k_null = 3.0;
  const CellConfigs d = derive_configs(c, s, bus);

  for (std::size_t i = 0; i < 6; ++i) {
    const int j = static_cast<int>(i);
    EXPECT_EQ(d.master.node_ids[i], c.drives[i].node_id);
    EXPECT_EQ(d.sim.node_ids[i], c.drives[i].node_id);
    EXPECT_EQ(d.master.joints[i].gear_ratio, c.drives[i].encoder.gear_ratio);
    EXPECT_EQ(d.sim.joints[i].direction, c.drives[i].encoder.direction);
    EXPECT_EQ(d.master.drives[i].max_position_counts, c.drives[i].setup.max_position_counts);
    // The simulated drives are as fast as the cell's, not the sim bus's own default.
    EXPECT_EQ(d.sim.max_velocity_rad_s[i], c.drives[i].max_velocity) << "joint " << j + 1;
    EXPECT_EQ(d.sim.initial_rad[i], c.home(j));
    EXPECT_EQ(d.controller.model.limits.max(j), c.model.limits.max(j));
    EXPECT_EQ(d.controller.allowable_deviation(j),
              0.5 * (c.model.limits.max(j) - c.model.limits.min(j)));
    EXPECT_EQ(d.controller.theta_bar(j), c.model.theta_R(j));
  }
  EXPECT_EQ(d.sim.max_velocity_rad_s[3], 1.25);
  EXPECT_EQ(d.master.cycle_ns, 2'000'000);
  EXPECT_EQ(d.sim.cycle_ns, 2'000'000);
  EXPECT_EQ(d.master.producer_heartbeat_ms, 25);
  EXPECT_EQ(d.master.master_heartbeat_ms, 25);
  EXPECT_EQ(d.master.consumer_heartbeat_ms, 90);
  EXPECT_EQ(d.master.drive_consumer_heartbeat_ms, 90);
  EXPECT_EQ(d.sim.consumer_heartbeat_ms, 90);
  EXPECT_EQ(d.master.bitrate_bps, 500'000u);
  EXPECT_EQ(d.master.bus_kind, hal::BusKind::Vcan);
  EXPECT_EQ(d.master.power_source_node, 40);
  EXPECT_TRUE(d.sim.power_source);
  EXPECT_EQ(d.controller.dt, 0.002);
  EXPECT_EQ(d.controller.k_null, 3.0);
  EXPECT_EQ(d.controller.strategy, Strategy::mid);
}

TEST(CellConfigs, AGivenThetaBarReplacesThetaR) {
  const Cell c = altered_cell();
  ControllerSettings s;
  s.strategy = Strategy::mean;
  s.theta_bar << 0.5, -0.5, 0.25, 0.0, 1.0, -1.0;
  EXPECT_EQ(derive_configs(c, s, {}).controller.theta_bar, c.model.theta_R);
  s.theta_bar_given = true;
  const ControllerConfig cc = derive_configs(c, s, {}).controller;
  EXPECT_EQ(cc.theta_bar, s.theta_bar);
  EXPECT_EQ(cc.strategy, Strategy::mean);
  EXPECT_FALSE(derive_configs(c, s, {}).sim.power_source);
}

TEST(CellConfigs, JointLimitCountsPutTheSmallerCountFirstForEitherDirection) {
  hal::JointEncoder e;
  e.counts_per_motor_rev = 1000.0;
  e.gear_ratio = 2.0;
  e.offset_counts = 7;
  for (const int dir : {1, -1}) {
    e.direction = static_cast<std::int8_t>(dir);
    const CountLimits l = joint_limit_counts(e, -0.5, 1.5);
    EXPECT_TRUE(l.in_range);
    const std::int32_t a = hal::joint_to_counts(e, -0.5).counts;
    const std::int32_t b = hal::joint_to_counts(e, 1.5).counts;
    EXPECT_EQ(l.min_counts, std::min(a, b)) << "direction " << dir;
    EXPECT_EQ(l.max_counts, std::max(a, b)) << "direction " << dir;
    EXPECT_LT(l.min_counts, l.max_counts);
  }
  e.direction = 1;
  e.counts_per_motor_rev = 1e9;
  e.gear_ratio = 1e6;
  EXPECT_FALSE(joint_limit_counts(e, -1.0, 1.0).in_range);
}

}  // namespace
}  // namespace arcsym::cell
