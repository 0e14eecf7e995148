// Bus-load accounting against numbers computed by hand (see bus_load.hpp for the formula).
#include <gtest/gtest.h>

#include <string>

#include "arcsym/hal/bus_load.hpp"
#include "arcsym/hal/canopen/master_config.hpp"

namespace hal = arcsym::hal;

TEST(BusLoad, FrameLengths) {
  EXPECT_EQ(hal::frame_bits_unstuffed(0), 47u);
  EXPECT_EQ(hal::frame_bits_unstuffed(8), 111u);
  EXPECT_EQ(hal::frame_bits_worst(8), 135u);  // DESIGN.md's figure
  EXPECT_EQ(hal::frame_bits_worst(0), 55u);
  EXPECT_EQ(hal::frame_bits_worst(6), 115u);
  for (std::uint8_t n = 0; n <= 8; ++n) EXPECT_EQ(hal::frame_bits_worst(n), 55u + 10u * n);
  EXPECT_EQ(hal::frame_bits_worst(8, true), 160u);  // 67 + 64 + floor(117 / 4)
}

namespace {
hal::BusLoad default_load(std::uint32_t bitrate, std::int64_t cycle_ns, hal::BusKind kind) {
  hal::FrameClass f[4];
  const std::size_t n = hal::drive_bus_traffic(6, 20'000'000, f, 4);
  hal::BusLoadConfig c;
  c.bitrate_bps = bitrate;
  c.cycle_ns = cycle_ns;
  c.kind = kind;
  return hal::compute_bus_load(c, std::span<const hal::FrameClass>(f, n));
}
}  // namespace

TEST(BusLoad, DefaultConfiguration) {
  // Per 4 ms: 6 RPDO1 (115 bits worst) + SYNC (55) + 6 TPDO1 (115) + 6 heartbeats (65), the
  // 20 ms heartbeats all assumed in the same window: 690 + 55 + 690 + 390 = 1825 of 4000 bits.
  const hal::BusLoad l = default_load(1'000'000, 4'000'000, hal::BusKind::Classical);
  EXPECT_EQ(l.frames_per_cycle, 13u);
  EXPECT_EQ(l.bits_worst, 1825u);
  EXPECT_EQ(l.bits_unstuffed, 570u + 47u + 570u + 330u);
  EXPECT_EQ(l.bits_available, 4000u);
  EXPECT_DOUBLE_EQ(l.load_worst, 1825.0 / 4000.0);
  EXPECT_DOUBLE_EQ(l.busy_us_worst, 1825.0);
  EXPECT_TRUE(l.acceptable);
}

TEST(BusLoad, RefusesAboveSeventyPercentOnClassicalCan) {
  // 500 kbit/s at 4 ms: 1825 of 2000 bits = 91 %.
  const hal::BusLoad slow = default_load(500'000, 4'000'000, hal::BusKind::Classical);
  EXPECT_FALSE(slow.acceptable);
  // 2.5 ms at 1 Mbit/s: 1825 / 2500 = 73 % > 70 %; 3 ms: 60.8 % passes.
  EXPECT_FALSE(default_load(1'000'000, 2'500'000, hal::BusKind::Classical).acceptable);
  EXPECT_TRUE(default_load(1'000'000, 3'000'000, hal::BusKind::Classical).acceptable);
  char msg[400];
  hal::BusLoadConfig c;
  c.bitrate_bps = 500'000;
  hal::format_bus_load(c, slow, msg, sizeof msg);
  EXPECT_NE(std::string(msg).find("REFUSED"), std::string::npos) << msg;
  EXPECT_NE(std::string(msg).find("91.2 %"), std::string::npos) << msg;
}

TEST(BusLoad, VcanReportsButDoesNotRefuse) {
  // 1 ms on vcan: 182.5 % of what a real 1 Mbit/s bus could carry; reported, not refused.
  const hal::BusLoad l = default_load(1'000'000, 1'000'000, hal::BusKind::Vcan);
  EXPECT_DOUBLE_EQ(l.load_worst, 1.825);
  EXPECT_FALSE(l.within_limit);
  EXPECT_TRUE(l.acceptable);
  hal::BusLoadConfig c;
  c.cycle_ns = 1'000'000;
  c.kind = hal::BusKind::Vcan;
  char msg[400];
  hal::format_bus_load(c, l, msg, sizeof msg);
  EXPECT_NE(std::string(msg).find("vcan has no bit timing"), std::string::npos) << msg;
  EXPECT_NE(std::string(msg).find("1000 kbit/s"), std::string::npos) << msg;
}

TEST(BusLoad, InvalidInputsAreNotAcceptable) {
  EXPECT_FALSE(default_load(0, 4'000'000, hal::BusKind::Classical).acceptable);
  EXPECT_FALSE(default_load(1'000'000, 0, hal::BusKind::Vcan).acceptable);
  hal::FrameClass nine{"bad", 1, 9, false, 0};
  EXPECT_FALSE(hal::compute_bus_load({}, std::span<const hal::FrameClass>(&nine, 1)).acceptable);
}

TEST(BusLoad, MasterTrafficFollowsTheMappingAndAddsTheMastersHeartbeat) {
  // The default master: the cycle's 13 frames, the drives' heartbeats, and its own 0x77F
  // heartbeat (1 byte, 65 bits worst) every 20 ms: 1825 + 65 = 1890 of 4000 bits.
  arcsym::hal::canopen::MasterConfig m;
  hal::FrameClass f[5];
  hal::BusLoad l = hal::compute_bus_load(
      arcsym::hal::canopen::bus_load_config(m),
      std::span<const hal::FrameClass>(f, arcsym::hal::canopen::master_traffic(m, f)));
  EXPECT_EQ(l.frames_per_cycle, 13u);
  EXPECT_EQ(l.bits_worst, 1890u);
  // A 7-byte TPDO1 on every axis: 6 x 10 bits more.
  for (auto& d : m.drives) {
    d.tpdo1.entries[2] = {0x6061, 0, 8};
    d.tpdo1.count = 3;
  }
  m.master_heartbeat_ms = 0;
  l = hal::compute_bus_load(
      arcsym::hal::canopen::bus_load_config(m),
      std::span<const hal::FrameClass>(f, arcsym::hal::canopen::master_traffic(m, f)));
  EXPECT_EQ(l.bits_worst, 1825u + 60u);
}

TEST(BusLoad, ThePowerSourceAddsItsTwoFramesAndItsHeartbeat) {
  // Its RPDO1 and TPDO1 every cycle, 3 bytes each (85 bits worst: 71 + 14 stuff bits), and its
  // 1-byte heartbeat (65 bits), which in the worst cycle falls into the cycle with the rest:
  // 1890 + 170 + 65 bits.
  arcsym::hal::canopen::MasterConfig m;
  m.power_source_node = 10;
  hal::FrameClass f[arcsym::hal::canopen::kMaxTrafficClasses];
  const std::size_t n = arcsym::hal::canopen::master_traffic(m, f);
  EXPECT_EQ(n, 8u);
  const hal::BusLoad l = hal::compute_bus_load(arcsym::hal::canopen::bus_load_config(m),
                                               std::span<const hal::FrameClass>(f, n));
  EXPECT_EQ(l.frames_per_cycle, 15u);
  EXPECT_EQ(l.bits_worst, 1890u + 170u + 65u);
  // A power source on a drive's node id, or on the master's, is refused.
  char why[200];
  m.power_source_node = 3;
  EXPECT_FALSE(arcsym::hal::canopen::check_master_config(m, why, sizeof why));
  EXPECT_NE(std::string(why).find("power source has a drive's node id"), std::string::npos) << why;
  m.power_source_node = m.master_node_id;
  EXPECT_FALSE(arcsym::hal::canopen::check_master_config(m, why, sizeof why));
  EXPECT_NE(std::string(why).find("master's node id"), std::string::npos) << why;
}
