#include "arcsym/fwupdate/rauc_install.hpp"

#include <filesystem>
#include <map>

#include "arcsym/fwupdate/deploy.hpp"
#include "arcsym/fwupdate/disk.hpp"
#include "fw_test_files.hpp"

namespace fw = arcsym::fwupdate;

namespace {

/// A disk with v1 good in A, and RAUC's handler environment for an install into B of a bundle
/// mounted at `mnt/` holding `slot.img`.
class RaucHandler : public fwtest::ScratchDir {
 protected:
  void SetUp() override {
    ScratchDir::SetUp();
    make_disk();
    std::filesystem::create_directory(path("mnt"));
    env = {{"RAUC_BUNDLE_MOUNT_POINT", path("mnt")},
           {"RAUC_TARGET_SLOTS", "2"},
           {"RAUC_SLOT_BOOTNAME_1", "A"},
           {"RAUC_SLOT_BOOTNAME_2", "B"}};
    manifest("arcsym-test", "2.0.0");
  }
  /// RAUC's manifest in the mounted bundle.
  void manifest(const std::string& compatible, const std::string& version) {
    write_file(path("mnt/manifest.raucm"), "[update]\ncompatible=" + compatible + "\nversion=" +
                                               version + "\n\n[image.rootfs]\nfilename=slot.img\n");
  }
  /// RAUC's bundle holds `bundle` as its slot image.
  void mount(const std::string& bundle) {
    std::filesystem::copy_file(bundle, path("mnt/slot.img"),
                               std::filesystem::copy_options::overwrite_existing);
  }
  int run(const char* stage) {
    return fw::rauc_handler(path("disk.img"), stage, [this](const char* name) -> const char* {
      const auto it = env.find(name);
      return it == env.end() ? nullptr : it->second.c_str();
    });
  }
  /// What RAUC does between the handlers: the image, byte for byte, into slot B.
  void rauc_writes_slot_b(const std::string& bytes) {
    const std::uint64_t offset = record().slot[1].offset;
    fw::Disk d;
    ASSERT_TRUE(d.open(path("disk.img"), true));
    ASSERT_TRUE(d.write_at(offset, {bytes.data(), bytes.size()}));
  }
  void expect_refused_untouched(const char* reason) {
    const std::string before = read_file(path("disk.img"));
    testing::internal::CaptureStdout();
    EXPECT_EQ(run("pre-install"), 3);
    const std::string said = testing::internal::GetCapturedStdout();
    EXPECT_NE(said.find(reason), std::string::npos) << said;
    EXPECT_TRUE(read_file(path("disk.img")) == before) << "the disk changed";
  }

  std::map<std::string, std::string> env;
};

}  // namespace

TEST_F(RaucHandler, ASealedImageIsMarkedWritingThenOnTrialAfterRaucWroteIt) {
  mount(make_bundle("v2.bundle", "2.0.0"));
  ASSERT_EQ(run("pre-install"), 0);
  fw::BootRecord r = record();
  EXPECT_EQ(r.slot[1].state, fw::SlotState::writing);
  EXPECT_EQ(r.slot[1].version, "2.0.0");
  EXPECT_EQ(r.try_slot, -1);
  rauc_writes_slot_b(read_file(path("v2.bundle")));
  ASSERT_EQ(run("post-install"), 0);
  r = record();
  EXPECT_EQ(r.slot[1].state, fw::SlotState::installed);
  EXPECT_EQ(r.try_slot, 1);
  EXPECT_EQ(r.good_slot, 0);
}

TEST_F(RaucHandler, ASlotThatReadsBackWrongIsGivenUp) {
  mount(make_bundle("v2.bundle", "2.0.0"));
  ASSERT_EQ(run("pre-install"), 0);
  std::string bytes = read_file(path("v2.bundle"));
  bytes[bytes.size() / 2] ^= 1;
  rauc_writes_slot_b(bytes);
  EXPECT_EQ(run("post-install"), 4);
  const fw::BootRecord r = record();
  EXPECT_EQ(r.slot[1].state, fw::SlotState::bad);
  EXPECT_EQ(r.try_slot, -1);
}

TEST_F(RaucHandler, RefusesWithNothingWritten) {
  mount(make_bundle("other-key.bundle", "2.0.0", "arcsym-test", "other.key"));
  expect_refused_untouched("not sealed for this disk: signature check failed");
  mount(make_bundle("other-target.bundle", "2.0.0", "some-board"));
  manifest("some-board", "2.0.0");
  expect_refused_untouched("is for target 'some-board'");
  mount(make_bundle("v0.bundle", "0.9.0"));
  manifest("arcsym-test", "0.9.0");
  expect_refused_untouched("older than the good slot's 1.0.0");
  // RAUC's manifest and the image inside must tell the same version.
  mount(make_bundle("v3.bundle", "3.0.0"));
  manifest("arcsym-test", "2.0.0");
  expect_refused_untouched(
      "RAUC's manifest says 'arcsym-test' 2.0.0, the slot image inside says 'arcsym-test' 3.0.0");
  manifest("arcsym-test", "2.0.0");
  mount(make_bundle("big.bundle", "2.0.0", "arcsym-test", "key.key", 400000));
  expect_refused_untouched("does not fit a slot");
  std::filesystem::remove(path("mnt/slot.img"));
  expect_refused_untouched("the bundle holds no slot image");
  // RAUC writing the good slot (the running one was never made good) is not allowed.
  mount(make_bundle("v2.bundle", "2.0.0"));
  env["RAUC_TARGET_SLOTS"] = "1";
  expect_refused_untouched("RAUC would write slot A, but the record's inactive slot is B");
}

TEST_F(RaucHandler, TheTargetSlotComesFromRaucsEnvironment) {
  std::string why;
  const auto lookup = [this](const char* name) -> const char* {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  EXPECT_EQ(fw::rauc_target_slot(lookup, &why), 1);
  env["RAUC_TARGET_SLOTS"] = "1 2";
  EXPECT_EQ(fw::rauc_target_slot(lookup, &why), 0);
  env["RAUC_TARGET_SLOTS"] = "";
  EXPECT_FALSE(fw::rauc_target_slot(lookup, &why));
  env["RAUC_TARGET_SLOTS"] = "2";
  env["RAUC_SLOT_BOOTNAME_2"] = "C";
  EXPECT_FALSE(fw::rauc_target_slot(lookup, &why));
  EXPECT_EQ(why, "RAUC_SLOT_BOOTNAME_2 is not A or B");
}

TEST(RaucManifest, TheUpdateSectionIsRead) {
  const fw::RaucUpdate u = fw::parse_rauc_manifest(
      "[bundle]\nversion=9.9.9\n[update]\r\ncompatible=board\r\nversion=1.2.3\nbuild=x\n"
      "[image.rootfs]\ncompatible=other\n");
  EXPECT_EQ(u.compatible, "board");
  EXPECT_EQ(u.version, "1.2.3");
  EXPECT_EQ(fw::parse_rauc_manifest("compatible=x\n").compatible, "");
}

TEST(InstallOptions, RoundTripAndDefaults) {
  const fw::InstallOptions o = fw::parse_install_options(fw::format_install_options({2, true}));
  EXPECT_EQ(o.tries, 2);
  EXPECT_TRUE(o.force);
  const fw::InstallOptions d = fw::parse_install_options("tries 12\nforce yes\ngarbage");
  EXPECT_EQ(d.tries, 3);
  EXPECT_FALSE(d.force);
}
