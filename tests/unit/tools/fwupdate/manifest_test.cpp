#include "arcsym/fwupdate/manifest.hpp"

#include <gtest/gtest.h>

namespace fw = arcsym::fwupdate;

namespace {

fw::Manifest sample() {
  fw::Manifest m;
  m.compatible = "arcsym-test";
  m.version = "2.10.3";
  m.build_id = "abc123-dirty";
  m.created = 1765598400;
  m.parts = {{"kernel", 10, std::string(64, '1')}, {"rootfs", 20, std::string(64, 'f')}};
  return m;
}

}  // namespace

TEST(Manifest, FormatThenParseGivesTheSame) {
  const std::string text = fw::format_manifest(sample());
  std::string why;
  const auto m = fw::parse_manifest(text, &why);
  ASSERT_TRUE(m) << why;
  EXPECT_EQ(m->compatible, "arcsym-test");
  EXPECT_EQ(m->version, "2.10.3");
  EXPECT_EQ(m->build_id, "abc123-dirty");
  EXPECT_EQ(m->created, 1765598400u);
  ASSERT_EQ(m->parts.size(), 2u);
  EXPECT_EQ(m->part("rootfs")->size, 20u);
  EXPECT_EQ(fw::format_manifest(*m), text);
}

TEST(Manifest, RefusesWhatADeployCouldNotTrust) {
  auto refused = [](std::string text, const char* expect) {
    std::string why;
    EXPECT_FALSE(fw::parse_manifest(text, &why)) << text;
    EXPECT_NE(why.find(expect), std::string::npos) << why;
  };
  const std::string good = fw::format_manifest(sample());
  refused("arcsym-bundle 2\n" + good.substr(good.find('\n') + 1), "not an arcsym bundle");
  refused(good + "version 3.0.0\n", "twice");
  refused(good + "part kernel 1 " + std::string(64, '0') + "\n", "listed twice");
  refused(good + "signer me\n", "unknown manifest line");
  fw::Manifest m = sample();
  m.version = "2.1";
  refused(fw::format_manifest(m), "MAJOR.MINOR.PATCH");
  m = sample();
  m.parts.pop_back();
  refused(fw::format_manifest(m), "rootfs");
  m = sample();
  m.parts[0].sha256 = std::string(64, 'G');
  refused(fw::format_manifest(m), "bad part line");
  m = sample();
  m.compatible = "has space";
  refused(fw::format_manifest(m), "compatible");
  refused(good.substr(0, good.size() - 1), "not an arcsym bundle");  // no final newline
}

TEST(Manifest, VersionsCompareNumerically) {
  EXPECT_LT(fw::compare_versions("1.9.0", "1.10.0"), 0);
  EXPECT_GT(fw::compare_versions("2.0.0", "1.99.99"), 0);
  EXPECT_EQ(fw::compare_versions("1.2.3", "1.2.3"), 0);
  EXPECT_TRUE(fw::valid_version("0.1.0"));
  for (const char* bad : {"1.2", "1.2.3.4", "1.02.3", "v1.2.3", "1..3", "", "1.2.x"})
    EXPECT_FALSE(fw::valid_version(bad)) << bad;
}
