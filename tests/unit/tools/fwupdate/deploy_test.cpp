#include "arcsym/fwupdate/deploy.hpp"

#include "arcsym/fwupdate/disk.hpp"
#include "arcsym/fwupdate/slot_check.hpp"
#include "fw_test_files.hpp"

namespace fw = arcsym::fwupdate;

namespace {

class Deploy : public fwtest::ScratchDir {
 protected:
  void SetUp() override {
    ScratchDir::SetUp();
    make_disk();
  }
  /// What the booted system's check of slot `i` says (its version, or "refused: why").
  std::string check_slot(int i) {
    fw::Disk d;
    EXPECT_TRUE(d.open(path("disk.img"), false));
    const fw::BootRecord r = record();
    const auto key = d.read_keyring();
    const fw::SlotInfo& s = r.slot[static_cast<std::size_t>(i)];
    std::string why;
    const auto m = fw::check_slot_bundle({d.fd(), s.offset, s.bundle_size}, key.value_or(""), &why);
    return m ? m->version : "refused: " + why;
  }
  void flip_byte_of_slot(int i, std::uint64_t at) {
    const std::uint64_t where = record().slot[static_cast<std::size_t>(i)].offset + at;
    fw::Disk d;
    ASSERT_TRUE(d.open(path("disk.img"), true));
    char c = 0;
    ASSERT_TRUE(d.read_at(where, {&c, 1}));
    c = static_cast<char>(c ^ 1);
    ASSERT_TRUE(d.write_at(where, {&c, 1}));
  }
  fw::Result deploy(const std::string& bundle, bool force = false) {
    fw::DeployOptions o;
    o.force = force;
    o.progress = fw::ProgressStyle::none;
    return fw::deploy(bundle, path("disk.img"), o);
  }
  void expect_refused_untouched(const std::string& bundle, const char* reason) {
    const std::string before = read_file(path("disk.img"));
    const fw::Result r = deploy(bundle);
    EXPECT_EQ(r.outcome, fw::Outcome::refused) << r.message;
    EXPECT_NE(r.message.find(reason), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("nothing written"), std::string::npos) << r.message;
    EXPECT_TRUE(read_file(path("disk.img")) == before) << "the disk changed";
  }
};

}  // namespace

TEST_F(Deploy, AProvisionedDiskHoldsAGoodSlotAThatChecks) {
  const fw::BootRecord r = record();
  EXPECT_EQ(r.good_slot, 0);
  EXPECT_EQ(r.slot[0].state, fw::SlotState::good);
  EXPECT_EQ(r.slot[0].version, "1.0.0");
  EXPECT_EQ(check_slot(0), "1.0.0");
  EXPECT_EQ(check_slot(1), "refused: the slot holds no bundle");
}

TEST_F(Deploy, WritesTheInactiveSlotAndPutsItOnTrial) {
  const fw::Result r = deploy(make_bundle("v2.bundle", "2.0.0"));
  ASSERT_EQ(r.outcome, fw::Outcome::ok) << r.message;
  const fw::BootRecord rec = record();
  EXPECT_EQ(rec.try_slot, 1);
  EXPECT_EQ(rec.good_slot, 0);
  EXPECT_EQ(rec.slot[1].state, fw::SlotState::installed);
  EXPECT_EQ(rec.slot[1].tries_left, 3);
  EXPECT_EQ(check_slot(1), "2.0.0");
}

TEST_F(Deploy, RefusesBeforeWritingAnything) {
  expect_refused_untouched(make_bundle("other.bundle", "2.0.0", "arcsym-test", "other.key"),
                           "signature check failed");
  expect_refused_untouched(make_bundle("board.bundle", "2.0.0", "another-board"),
                           "is for target 'another-board'");
  expect_refused_untouched(make_bundle("old.bundle", "0.9.0"), "older than the good slot's 1.0.0");
  expect_refused_untouched(make_bundle("big.bundle", "2.0.0", "arcsym-test", "key.key", 600000),
                           "does not fit a slot");
  // A downgrade is allowed when asked for.
  EXPECT_EQ(deploy(path("old.bundle"), true).outcome, fw::Outcome::ok);
}

TEST_F(Deploy, ASlotAlteredOnTheDiskFailsTheBootedSystemsCheck) {
  ASSERT_EQ(deploy(make_bundle("v2.bundle", "2.0.0")).outcome, fw::Outcome::ok);
  const std::uint64_t size = record().slot[1].bundle_size;
  // The last part's data, near the end (a failing flash cell after the deploy verified it).
  flip_byte_of_slot(1, size - 2000);
  EXPECT_EQ(check_slot(1).rfind("refused: part 'rootfs' does not match its SHA-256", 0), 0u)
      << check_slot(1);
  flip_byte_of_slot(1, size - 2000);
  EXPECT_EQ(check_slot(1), "2.0.0");
  // The manifest's first data byte: its signature no longer holds.
  flip_byte_of_slot(1, 512);
  EXPECT_EQ(check_slot(1).rfind("refused: signature check failed", 0), 0u) << check_slot(1);
  flip_byte_of_slot(1, 512);
  // The first header's magic: not a bundle at all.
  flip_byte_of_slot(1, 257);
  EXPECT_EQ(check_slot(1), "refused: no tar member header at byte 0");
}

TEST_F(Deploy, ASlotSignedByAnotherKeyFailsTheCheck) {
  // A deploy refuses such a bundle; it can only get there by being written past the deploy.
  const std::string other =
      read_file(make_bundle("other.bundle", "2.0.0", "arcsym-test", "other.key"));
  fw::BootRecord r = record();
  r.slot[1].bundle_size = other.size();
  r.slot[1].version = "2.0.0";
  {
    fw::Disk d;
    ASSERT_TRUE(d.open(path("disk.img"), true));
    ASSERT_TRUE(d.write_at(r.slot[1].offset, {other.data(), other.size()}));
    ASSERT_TRUE(d.write_record(r));
  }
  EXPECT_EQ(check_slot(1).rfind("refused: signature check failed", 0), 0u) << check_slot(1);
}

TEST_F(Deploy, RecordWritesAlternateCopiesSoATornWriteLosesOnlyItself) {
  fw::Disk d;
  ASSERT_TRUE(d.open(path("disk.img"), true));
  auto r = d.read_record();
  ASSERT_TRUE(r);
  const std::uint64_t seq = r->sequence;
  r->boot_count = 99;
  ASSERT_TRUE(d.write_record(*r));
  EXPECT_EQ(r->sequence, seq + 1);
  // Tear the copy just written: find it (the one holding sequence seq+1) and damage it.
  fw::RecordBlock c0{}, c1{};
  ASSERT_TRUE(d.read_at(fw::kRecordOffset[0], c0));
  ASSERT_TRUE(d.read_at(fw::kRecordOffset[1], c1));
  int winner = -1;
  ASSERT_TRUE(fw::pick_record(c0, c1, &winner));
  char junk[100] = {};
  ASSERT_TRUE(d.write_at(fw::kRecordOffset[winner] + 50, junk));
  const auto back = d.read_record();
  ASSERT_TRUE(back);
  EXPECT_EQ(back->sequence, seq);  // the previous state, intact
  EXPECT_NE(back->boot_count, 99u);
}
