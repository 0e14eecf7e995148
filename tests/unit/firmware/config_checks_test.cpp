// weldctl.toml and cell-file checks that had no test: each mistake is refused with its line and
// a reason that names the key, and an unreadable file says so. Every expected text is a real
// part of the message (no empty substrings, which would match anything).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "arcsym/firmware/config_file.hpp"
#include "scratch_dir.hpp"

namespace arcsym::firmware {
namespace {

struct Mistake {
  const char* text;
  const char* expect;  // substring of the error after "bad.toml:<line>:"
  int line;
};

class ConfigMistake : public ::testing::TestWithParam<Mistake> {};

TEST_P(ConfigMistake, IsRefusedWithLineAndReason) {
  const Mistake m = GetParam();
  ASSERT_GT(std::string(m.expect).size(), 3u);
  const ConfigResult r = parse_config(m.text, "bad.toml");
  ASSERT_FALSE(r.ok) << "accepted:\n" << m.text;
  EXPECT_EQ(r.error.rfind("bad.toml:" + std::to_string(m.line) + ":", 0), 0u) << r.error;
  EXPECT_NE(r.error.find(m.expect), std::string::npos) << r.error;
}

INSTANTIATE_TEST_SUITE_P(
    Mistakes, ConfigMistake,
    ::testing::Values(
        Mistake{"[bus]\nheartbeat_ms = 50\nheartbeat_timeout_ms = 50\n",
                "bus.heartbeat_timeout_ms must exceed bus.heartbeat_ms", 3},
        Mistake{"[bus]\nheartbeat_ms = 50\nheartbeat_timeout_ms = 20\n",
                "bus.heartbeat_timeout_ms must exceed bus.heartbeat_ms", 3},
        Mistake{"[bus]\ninterface = \"can0123456789abc\"\n",  // 16 characters: IFNAMSIZ is 16
                "bus.interface must be a CAN interface name", 2},
        Mistake{"[bus]\ninterface = \"\"\n", "bus.interface must be a CAN interface name", 2},
        Mistake{"controller = 3\n", "[controller] must be a table", 1},
        Mistake{"[controller]\nk_null = \"fast\"\n", "controller.k_null must be a number", 2}));

TEST(ConfigChecks, AFifteenCharacterInterfaceNameIsAccepted) {
  const ConfigResult r = parse_config("[bus]\ninterface = \"can0123456789ab\"\n", "ok.toml");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.config.bus.interface, "can0123456789ab");
}

TEST(ConfigChecks, AnUnreadableFileIsNamed) {
  const std::string missing = ::testing::TempDir() + "/no-such-dir/weldctl.toml";
  const ConfigResult r = load_config_file(missing);
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error, missing + ": cannot open the configuration file");
}

/// The shipped Puma cell with one edit, given to weldctl through [cell] file.
ConfigResult with_cell_edit(const std::string& from, const std::string& to) {
  std::ifstream f(std::string(ARCSYM_SOURCE_DIR) + "/firmware/cells/puma560-torch.toml");
  std::stringstream ss;
  ss << f.rdbuf();
  std::string cell = ss.str();
  const std::size_t at = cell.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) cell.replace(at, from.size(), to);
  const std::string dir = arcsym::testing::scratch_dir().string();
  std::ofstream(dir + "/edited.toml") << cell;
  return parse_config("[cell]\nfile = \"edited.toml\"\n", dir + "/weldctl.toml");
}

TEST(ConfigChecks, ACellDriveDirectionMustBePlusOrMinusOne) {
  const ConfigResult r = with_cell_edit("direction = 1", "direction = 0");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("direction must be 1 or -1"), std::string::npos) << r.error;
  const ConfigResult r2 = with_cell_edit("direction = 1", "direction = 2");
  ASSERT_FALSE(r2.ok);
  EXPECT_NE(r2.error.find("direction"), std::string::npos) << r2.error;
}

TEST(ConfigChecks, ACellJointLimitMaxMustExceedItsMin) {
  const ConfigResult r =
      with_cell_edit("min_deg = [-160, -225, -45,", "min_deg = [-160, -225, 320,");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("joint 3 (joint 3): the limits are inverted or empty"), std::string::npos)
      << r.error;
}

}  // namespace
}  // namespace arcsym::firmware
