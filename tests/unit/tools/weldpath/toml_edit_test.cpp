// The line editor weldpath config writes weldctl.toml with: a key's value replaced with its
// comment in place, a commented-out example taken up, a key added at its section's end or with a
// new section, a key removed; every other line as it was; numbers that read back as the same
// double.
#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "toml_edit.hpp"

namespace weldpath {
namespace {

const char* kText =
    "# header comment\n"
    "\n"
    "[controller]\n"
    "cycle_ms = 4.0          # control period\n"
    "strategy = \"mid\"        # none | mid | mean\n"
    "# theta_bar = [0.0, 1.0]  # an example\n"
    "name = \"a # not a comment\"  # a comment\n"
    "\n"
    "[bus]\n"
    "interface = \"vcan0\"\n"
    "\n";

TEST(TomlEdit, AValueIsReplacedWithItsCommentInItsColumn) {
  const std::string t = toml_set(kText, "controller", "strategy", "\"mean\"");
  EXPECT_NE(t.find("strategy = \"mean\"       # none | mid | mean\n"), std::string::npos) << t;
  // Nothing else moved.
  EXPECT_EQ(toml_set(t, "controller", "strategy", "\"mid\""), kText);
}

TEST(TomlEdit, AQuotedHashIsNotAComment) {
  const std::string t = toml_set(kText, "controller", "name", "\"b\"");
  // The old value's '#' was inside its string: the comment is the one after it, in its column.
  EXPECT_NE(t.find("name = \"b\"                  # a comment\n"), std::string::npos) << t;
}

TEST(TomlEdit, ACommentedExampleIsTakenUpInPlace) {
  const std::string t = toml_set(kText, "controller", "theta_bar", "[1, 2]");
  EXPECT_NE(t.find("# none | mid | mean\ntheta_bar = [1, 2]\nname"), std::string::npos) << t;
}

TEST(TomlEdit, AKeyOnlyInAnotherSectionIsAddedToThisOne) {
  // "interface" exists in [bus]; set in [controller] it goes after that section's last line.
  const std::string t = toml_set(kText, "controller", "interface", "\"x\"");
  EXPECT_NE(t.find("a comment\ninterface = \"x\"\n\n[bus]\ninterface = \"vcan0\"\n"),
            std::string::npos)
      << t;
}

TEST(TomlEdit, ANewSectionGoesAtTheEnd) {
  const std::string t = toml_set(kText, "placement", "yaw", "0.5");
  const std::string tail = "\n\n[placement]\nyaw = 0.5\n";
  ASSERT_GE(t.size(), tail.size());
  EXPECT_EQ(t.substr(t.size() - tail.size()), tail) << t;
}

TEST(TomlEdit, UnsetRemovesOnlyThatSectionsLine) {
  const std::string t = toml_unset(kText, "bus", "interface");
  EXPECT_EQ(t.find("interface"), std::string::npos);
  EXPECT_EQ(toml_unset(kText, "controller", "interface"), kText);  // not in that section
  EXPECT_EQ(toml_unset(kText, "nowhere", "x"), kText);
}

TEST(TomlEdit, NumbersReadBackAsTheSameDouble) {
  for (const double v : {0.282006, 0.1 + 0.2, -1.5707963267948966, 1e-300, 5.0}) {
    const std::string s = toml_number(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
  }
  EXPECT_EQ(toml_number(0.282006), "0.282006");
  EXPECT_THROW(toml_number(1.0 / 0.0), std::runtime_error);
}

}  // namespace
}  // namespace weldpath
