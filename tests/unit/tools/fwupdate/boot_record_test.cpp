#include "arcsym/fwupdate/boot_record.hpp"

#include <gtest/gtest.h>

namespace fw = arcsym::fwupdate;

namespace {

fw::BootRecord sample() {
  fw::BootRecord r;
  r.sequence = 41;
  r.compatible = "arcsym-test";
  r.slot_size = 64 << 20;
  r.try_slot = 1;
  r.good_slot = 0;
  r.booted_slot = 0;
  r.boot_count = 7;
  r.slot[0] = {fw::SlotState::good, "1.0.0", 1 << 20, 123, std::string(64, 'a'), 0, "provisioned"};
  r.slot[1] = {fw::SlotState::installed, "2.0.0", 65 << 20, 456, std::string(64, 'b'), 3, ""};
  return r;
}

}  // namespace

TEST(BootRecord, RoundTripsEveryField) {
  fw::RecordBlock b{};
  ASSERT_TRUE(fw::encode_record(sample(), b));
  std::string why;
  const auto r = fw::decode_record(b, &why);
  ASSERT_TRUE(r) << why;
  const fw::BootRecord s = sample();
  EXPECT_EQ(r->sequence, s.sequence);
  EXPECT_EQ(r->compatible, s.compatible);
  EXPECT_EQ(r->slot_size, s.slot_size);
  EXPECT_EQ(r->try_slot, 1);
  EXPECT_EQ(r->good_slot, 0);
  EXPECT_EQ(r->booted_slot, 0);
  EXPECT_EQ(r->boot_count, 7u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(r->slot[i].state, s.slot[i].state);
    EXPECT_EQ(r->slot[i].version, s.slot[i].version);
    EXPECT_EQ(r->slot[i].offset, s.slot[i].offset);
    EXPECT_EQ(r->slot[i].bundle_size, s.slot[i].bundle_size);
    EXPECT_EQ(r->slot[i].bundle_sha256, s.slot[i].bundle_sha256);
    EXPECT_EQ(r->slot[i].tries_left, s.slot[i].tries_left);
    EXPECT_EQ(r->slot[i].reason, s.slot[i].reason);
  }
}

TEST(BootRecord, AnyChangedByteIsCaughtByTheCrc) {
  fw::RecordBlock good{};
  ASSERT_TRUE(fw::encode_record(sample(), good));
  const std::size_t len = std::string_view(good.data()).size();
  for (std::size_t i = 0; i < len; i += 7) {
    fw::RecordBlock b = good;
    b[i] = static_cast<char>(b[i] ^ 0x01);
    EXPECT_FALSE(fw::decode_record(b)) << "byte " << i;
  }
}

TEST(BootRecord, TornAndBlankBlocksAreRefusedWithAReason) {
  fw::RecordBlock b{};
  ASSERT_TRUE(fw::encode_record(sample(), b));
  std::string why;
  fw::RecordBlock blank{};
  EXPECT_FALSE(fw::decode_record(blank, &why));
  EXPECT_EQ(why, "blank");
  // A write that stopped halfway: the second half still holds the older bytes (zeros here).
  fw::RecordBlock torn{};
  std::copy(b.begin(), b.begin() + 200, torn.begin());
  EXPECT_FALSE(fw::decode_record(torn, &why));
  EXPECT_NE(why.find("torn"), std::string::npos) << why;
}

TEST(BootRecord, ReasonsAreKeptToOnePrintableLine) {
  fw::BootRecord r = sample();
  r.slot[1].reason = "first line\nsecond\tline " + std::string(500, 'x');
  fw::RecordBlock b{};
  ASSERT_TRUE(fw::encode_record(r, b));
  const auto d = fw::decode_record(b);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->slot[1].reason.substr(0, 23), "first line second line ");
  EXPECT_EQ(d->slot[1].reason.size(), 300u);
}

TEST(BootRecord, PickTakesTheNewerValidCopy) {
  fw::BootRecord older = sample(), newer = sample();
  newer.sequence = older.sequence + 1;
  newer.good_slot = 1;
  fw::RecordBlock a{}, b{};
  ASSERT_TRUE(fw::encode_record(older, a));
  ASSERT_TRUE(fw::encode_record(newer, b));
  int winner = -1;
  auto r = fw::pick_record(a, b, &winner);
  ASSERT_TRUE(r);
  EXPECT_EQ(winner, 1);
  EXPECT_EQ(r->good_slot, 1);
  r = fw::pick_record(b, a, &winner);
  ASSERT_TRUE(r);
  EXPECT_EQ(winner, 0);
  // The newer copy torn by a power cut: the older one stands.
  b[30] = '#';
  r = fw::pick_record(a, b, &winner);
  ASSERT_TRUE(r);
  EXPECT_EQ(winner, 0);
  EXPECT_EQ(r->good_slot, 0);
  fw::RecordBlock blank{};
  std::string why;
  EXPECT_FALSE(fw::pick_record(blank, b, nullptr, &why));
  EXPECT_NE(why.find("no valid boot record"), std::string::npos);
}
