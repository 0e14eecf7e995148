// weldctl.toml: a full file parses to the values it states; each kind of mistake is refused
// with the line it is on.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <sstream>

#include "arcsym/firmware/config_file.hpp"
#include "arcsym/firmware/timing_histogram.hpp"
#include "scratch_dir.hpp"

namespace arcsym::firmware {
namespace {

TEST(ConfigFile, FullFileParses) {
  const ConfigResult r = parse_config(R"(
[controller]
cycle_ms = 1.0
strategy = "mean"
theta_bar = [1.5, -1.0, 3.1, 0.0, 1.0, 0.0]
k_null = 2.0

[supervision]
limit_margin_rad = 0.1
max_velocity = [1, 1, 1, 2, 2, 2]

[bus]
interface = "vcan0"
heartbeat_ms = 10
heartbeat_timeout_ms = 35

[server]
address = "127.0.0.1"
port = 6000

[placement]
xyz = [0.1, 0.0, 0.0]
yaw = 0.5
)",
                                      "test.toml");
  ASSERT_TRUE(r.ok) << r.error;
  const WeldctlConfig& c = r.config;
  EXPECT_DOUBLE_EQ(c.controller.dt, 0.001);
  EXPECT_EQ(c.controller.strategy, Strategy::mean);
  EXPECT_DOUBLE_EQ(c.controller.theta_bar(2), 3.1);
  EXPECT_DOUBLE_EQ(c.controller.k_null, 2.0);
  EXPECT_DOUBLE_EQ(c.supervision.limit_margin_rad, 0.1);
  EXPECT_DOUBLE_EQ(c.supervision.max_velocity(3), 2.0);
  EXPECT_EQ(c.cell.drives[5].node_id, 6);  // the built-in Puma cell's
  EXPECT_EQ(c.bus.timing.heartbeat_timeout_ms, 35);
  EXPECT_EQ(c.listen_port, 6000);
  EXPECT_DOUBLE_EQ(c.placement.p.x(), 0.1);
  EXPECT_NEAR(c.placement.R(1, 0), std::sin(0.5), 1e-15);
}

TEST(ConfigFile, ThePowerSourceAndTheArcTimingAreRead) {
  ConfigResult r = parse_config(
      "[power_source]\nnode = 10\npreflow_s = 0.2\nignition_timeout_s = 0.5\nburnback_s = 0.1\n"
      "postflow_s = 1.0\nwire_feed_m_min = 9.5\n",
      "arc.toml");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.config.power_source.node, 10);
  EXPECT_EQ(r.config.power_source.preflow_s, 0.2);
  EXPECT_EQ(r.config.power_source.ignition_timeout_s, 0.5);
  EXPECT_EQ(r.config.power_source.burnback_s, 0.1);
  EXPECT_EQ(r.config.power_source.postflow_s, 1.0);
  EXPECT_EQ(r.config.power_source.wire_feed_m_min, 9.5);
  EXPECT_EQ(parse_config("", "none.toml").config.power_source.node, 0);  // none by default
  r = parse_config("[power_source]\nnode = 2\n", "arc.toml");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("arc.toml:2"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("node id of drive 2"), std::string::npos) << r.error;
  r = parse_config("[power_source]\nnode = 10\nwire_feed_m_min = 40\n", "arc.toml");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("wire_feed_m_min"), std::string::npos) << r.error;
  r = parse_config("[power_source]\nnode = 10\npostflow = 1\n", "arc.toml");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("postflow"), std::string::npos) << r.error;
}

TEST(ConfigFile, EmptyFileGivesTheDefaults) {
  const ConfigResult r = parse_config("", "empty.toml");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_DOUBLE_EQ(r.config.controller.dt, 0.004);
  EXPECT_EQ(r.config.controller.strategy, Strategy::mid);
  EXPECT_EQ(r.config.listen_address, "127.0.0.1");
}

struct Bad {
  const char* text;
  const char* expect;  // substring of the error, which starts with "bad.toml:<line>:"
  int line;
};

class BadConfig : public ::testing::TestWithParam<Bad> {};

TEST_P(BadConfig, IsRefusedWithLineAndReason) {
  const Bad b = GetParam();
  const ConfigResult r = parse_config(b.text, "bad.toml");
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error.rfind("bad.toml:" + std::to_string(b.line) + ":", 0), 0u) << r.error;
  EXPECT_NE(r.error.find(b.expect), std::string::npos) << r.error;
}

INSTANTIATE_TEST_SUITE_P(
    Mistakes, BadConfig,
    ::testing::Values(
        Bad{"[controller]\ncycle_ms = -4\n", "cycle_ms must be in", 2},
        Bad{"[controller]\n\nk_nul = 1\n", "unknown key controller.k_nul", 3},
        Bad{"[controler]\ncycle_ms = 4\n", "unknown section [controler]", 1},
        Bad{"[controller]\nstrategy = \"best\"\n", "strategy must be none, mid or mean", 2},
        Bad{"[controller]\nstrategy = \"mean\"\n", "needs controller.theta_bar", 1},
        // Node ids, limits and encoders are the cell's: one place for weldctl and the emulator.
        Bad{"[bus]\nnode_ids = [1, 1, 3, 4, 5, 6]\n", "bus.node_ids belongs to the cell file", 2},
        Bad{"\n[limits]\nmin = [0, 0, 0, 0, 0, 0]\n", "[limits] belongs to the cell file", 2},
        Bad{"[encoders]\ngear_ratio = [1, 1, 1, 1, 1, 1]\n", "[encoders] belongs to the cell file",
            1},
        Bad{"[cell]\nfile = \"no-such-cell.toml\"\n",
            "cell.file: no-such-cell.toml: cannot open the cell file", 2},
        // The supervisor may be stricter than the cell's drives, never looser (Puma joint 1: 3).
        Bad{"[supervision]\nmax_velocity = [3.5, 2, 2, 4, 4, 4]\n",
            "supervision.max_velocity[0] (3.5 rad/s) exceeds what drive 1 of cell puma560-torch "
            "can do (3 rad/s)",
            2},
        Bad{"[server]\nport = \"x\"\n", "port must be an integer", 2},
        Bad{"[supervision]\nmax_velocity = [1, 1, 1, 1, 1, 0]\n", "max_velocity[5]", 2},
        Bad{"[controller]\ncycle_ms = 4 4\n", "expected a comment or whitespace, saw '4'", 2},
        // The approach's peak joint speed above the slowest joint's velocity limit.
        Bad{"[supervision]\nmax_velocity = [2, 2, 2, 4, 4, 4]\napproach_speed = 3.0\n",
            "supervision.approach_speed (3 rad/s, the approach's peak joint speed) exceeds the "
            "smallest supervision.max_velocity (2 rad/s, joint 1)",
            3},
        Bad{"[supervision]\napproach_speed = 8\n", "exceeds the smallest supervision.max_velocity",
            2},
        Bad{"[supervision]\nmax_velocity = [2, 2, 2, 0.4, 4, 4]\n",  // the default 0.5
            "approach_speed (0.5 rad/s, the approach's peak joint speed) exceeds the smallest "
            "supervision.max_velocity (0.4 rad/s, joint 4)",
            2}));

TEST(ConfigFile, TheCellFileSetsRobotDrivesAndDefaults) {
  // A cell with other node ids and drive ratings: weldctl takes the ids, scaling, PDO setup and
  // ratings from it, and the supervisor's bounds default to the ratings.
  std::ifstream f(std::string(ARCSYM_SOURCE_DIR) + "/firmware/cells/puma560-torch.toml");
  std::stringstream ss;
  ss << f.rdbuf();
  std::string cell = ss.str();
  for (int i = 1; i <= 6; ++i) {
    const std::string from = "node_id = " + std::to_string(i) + "\n";
    cell.replace(cell.find(from), from.size(), "node_id = " + std::to_string(20 + i) + "\n");
  }
  cell.replace(cell.find("max_velocity = 5.0"), 18, "max_velocity = 1.5");  // drive 4
  const std::string dir = arcsym::testing::scratch_dir().string();
  std::ofstream(dir + "/other.toml") << cell;
  const ConfigResult r = parse_config("[cell]\nfile = \"other.toml\"\n", dir + "/weldctl.toml");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.config.cell.drives[0].node_id, 21);
  EXPECT_EQ(r.config.cell.drives[5].node_id, 26);
  EXPECT_DOUBLE_EQ(r.config.supervision.max_velocity(3), 1.5);
  EXPECT_DOUBLE_EQ(r.config.supervision.max_velocity(0), 3.0);
  // What the master and the sim bus are given is this cell's, not the built-in one's.
  const cell::CellConfigs derived = cell_configs(r.config);
  EXPECT_EQ(derived.master.node_ids[0], 21);
  EXPECT_EQ(derived.master.drives[2].max_position_counts,
            r.config.cell.drives[2].setup.max_position_counts);
  EXPECT_EQ(derived.sim.node_ids[5], 26);
  EXPECT_EQ(derived.sim.initial_rad[1], r.config.cell.home(1));
  EXPECT_EQ(controller_config(r.config).theta_bar, r.config.cell.model.theta_R);
  // A duplicate node id in the cell is refused through weldctl.toml, with both files named.
  cell.replace(cell.find("node_id = 22"), 12, "node_id = 21");
  std::ofstream(dir + "/dup.toml") << cell;
  const ConfigResult d = parse_config("\n[cell]\nfile = \"dup.toml\"\n", dir + "/weldctl.toml");
  ASSERT_FALSE(d.ok);
  EXPECT_NE(d.error.find("weldctl.toml:3: cell.file: " + dir + "/dup.toml:"), std::string::npos)
      << d.error;
  EXPECT_NE(d.error.find("drive[1].node_id 21 is already the node of another drive"),
            std::string::npos)
      << d.error;
}

TEST(ConfigFile, ApproachSpeedUpToTheSlowestJointsLimitIsAccepted) {
  const ConfigResult r = parse_config(
      "[supervision]\nmax_velocity = [3, 2.5, 3, 4, 4, 4]\napproach_speed = 2.5\n", "ok.toml");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_DOUBLE_EQ(r.config.supervision.approach_speed, 2.5);
}

TEST(ConfigFile, TheIntakeKeyFileIsTakenFromTheConfigsDirectoryAndTheLimitsAreRead) {
  const ConfigResult r = parse_config(
      "[server]\naddress = \"0.0.0.0\"\nkey_file = \"intake.key\"\nmax_clients = 8\n"
      "max_frame_bytes = 1024\nhandshake_timeout_ms = 100\nidle_timeout_ms = 200\n"
      "frame_timeout_ms = 300\nsend_timeout_ms = 400\n",
      "/etc/arcsym/weldctl.toml");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.config.key_file, "/etc/arcsym/intake.key");
  EXPECT_FALSE(r.config.intake_key.set);  // loaded by weldctl at start-up, not by the parser
  const IntakeLimits& l = r.config.intake_limits;
  EXPECT_EQ(l.max_clients, 8u);
  EXPECT_EQ(l.max_frame_bytes, 1024u);
  EXPECT_EQ(l.handshake_timeout_ms, 100u);
  EXPECT_EQ(l.idle_timeout_ms, 200u);
  EXPECT_EQ(l.frame_timeout_ms, 300u);
  EXPECT_EQ(l.send_timeout_ms, 400u);
  // More clients than the intake has slots, or a frame larger than the protocol's, is refused.
  EXPECT_FALSE(parse_config("[server]\nmax_clients = 17\n", "bad.toml").ok);
  EXPECT_FALSE(parse_config("[server]\nmax_frame_bytes = 5000\n", "bad.toml").ok);
}

// Found by the fuzz harness weldctl_toml: toml++ asserted (a debug build aborted) on a key that
// starts with '=' before reporting it; the file must be refused with its line instead.
TEST(ConfigFile, KeyOfNoCharactersIsRefusedWithItsLine) {
  for (const char* text : {"[=]\n", "[ = 0.001\nport = 1\n", "[server]\n[=]\n"}) {
    const ConfigResult r = parse_config(text, "bad.toml");
    EXPECT_FALSE(r.ok) << text;
    EXPECT_EQ(r.error.rfind("bad.toml:", 0), 0u) << r.error;
  }
}

// Found by the fuzz harness weldctl_toml: toml++ 3.3.0's whitespace test reaches
// __builtin_unreachable on a code point such as U+00A1 (UTF-8 C2 A1) between tokens, so such a
// file is refused before toml++ reads it; in comments and strings non-ASCII text stays fine.
TEST(ConfigFile, NonAsciiCharacterBetweenTokensIsRefusedWithItsLine) {
  for (const char* text :
       {"[server]\nport = 1\xc2\xa1\n", "[placement]\nxyz = [0.0,\xc2\xa1 0.0, 0.0]\n",
        "[realtime]\ncpu = 0\n\xd0\x96 = 1\n"}) {
    const ConfigResult r = parse_config(text, "bad.toml");
    EXPECT_FALSE(r.ok) << text;
    EXPECT_NE(r.error.find("a non-ASCII character outside a comment or string"), std::string::npos)
        << r.error;
    EXPECT_EQ(r.error.rfind("bad.toml:", 0), 0u) << r.error;
  }
  const ConfigResult ok = parse_config(
      "# 45\xc2\xb0 comments may say anything\n[bus]\ninterface = \"vcan\xc2\xa1\"\n", "ok.toml");
  EXPECT_TRUE(ok.ok) << ok.error;
}

TEST(TimingHistogram, PercentilesComeFromTheBins) {
  TimingHistogram h;
  for (int i = 1; i <= 1000; ++i) h.record(i * 1000);  // 1 us .. 1000 us
  h.record(50'000'000);                                // 50 ms: overflow
  EXPECT_EQ(h.count(), 1001u);
  EXPECT_EQ(h.overflow(), 1u);
  EXPECT_EQ(h.max_ns(), 50'000'000u);
  EXPECT_NEAR(h.percentile_ns(0.5), 501'000, 2000);
  EXPECT_NEAR(h.percentile_ns(0.99), 992'000, 2000);
  EXPECT_EQ(h.percentile_ns(1.0), 50'000'000u);
}

TEST(TimingHistogram, MaximaBeyondFourSecondsAreNotSaturated) {
  // A 32-bit nanosecond maximum would read 4294967 us after a 6 s stall (a SIGSTOP).
  TimingHistogram h;
  h.record(3'000);
  h.record(6'000'000'000);
  EXPECT_EQ(h.max_ns(), 6'000'000'000u);
  EXPECT_EQ(h.percentile_ns(1.0), 6'000'000'000u);
  EXPECT_EQ(h.overflow(), 1u);
  h.record(std::numeric_limits<std::int64_t>::max());  // bounded: one more overflow
  EXPECT_EQ(h.max_ns(), static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()));
  EXPECT_EQ(h.overflow(), 2u);
  // The status message's 32-bit fields saturate instead of wrapping: UINT32_MAX means >= 4.29 s.
  EXPECT_EQ(saturate_ns32(77'000), 77'000u);
  EXPECT_EQ(saturate_ns32(6'000'000'000), 0xFFFFFFFFu);
}

}  // namespace
}  // namespace arcsym::firmware
