#include "arcsym/fwupdate/grub_env.hpp"

#include <gtest/gtest.h>

#include "arcsym/fwupdate/boot_policy.hpp"
#include "fw_test_records.hpp"

namespace fw = arcsym::fwupdate;
using fwtest::after_deploy;

TEST(GrubEnv, ATrialGoesFirstWithItsTriesAndAnUnwrittenSlotIsNeverBootable) {
  EXPECT_EQ(fw::grub_env_lines(after_deploy(2)), "ORDER=B A\nA_OK=1\nB_OK=1\nMAX_TRY=2\n");
  fw::BootRecord r = after_deploy(3);
  r.slot[1].state = fw::SlotState::writing;  // a deploy in progress
  r.try_slot = -1;
  EXPECT_EQ(fw::grub_env_lines(r), "ORDER=A B\nA_OK=1\nB_OK=0\nMAX_TRY=3\n");
  r.slot[1].state = fw::SlotState::bad;
  EXPECT_EQ(fw::grub_env_lines(r), "ORDER=A B\nA_OK=1\nB_OK=0\nMAX_TRY=3\n");
  EXPECT_EQ(fw::grub_env_lines(fw::BootRecord{}), "ORDER=A B\nA_OK=0\nB_OK=0\nMAX_TRY=3\n");
  EXPECT_EQ(fw::reset_try(1), "B_TRY=0");
}

TEST(GrubEnv, TheListingIsReadByNameAndACounterThatIsNoCountIsRefused) {
  std::string why;
  auto e = fw::parse_grub_env(
      "# GRUB Environment Block\nORDER=B A\nA_OK=1\nB_OK=0\nA_TRY=0\nB_TRY=3\nMAX_TRY=3\n"
      "saved_entry=whatever\n",
      &why);
  ASSERT_TRUE(e) << why;
  EXPECT_EQ(e->order, "B A");
  EXPECT_EQ(e->ok[0], 1);
  EXPECT_EQ(e->ok[1], 0);
  EXPECT_EQ(e->tries[1], 3);
  EXPECT_EQ(e->max_tries, 3);
  EXPECT_FALSE(fw::parse_grub_env("B_TRY=x\n", &why));
  EXPECT_NE(why.find("B_TRY='x'"), std::string::npos) << why;
  EXPECT_FALSE(fw::parse_grub_env("A_OK=123\n"));
  EXPECT_FALSE(fw::parse_grub_env("A_OK=\n"));
  EXPECT_FALSE(fw::parse_grub_env("A_OK=-1\n"));
}

TEST(GrubEnv, ASlotGrubGaveUpBecomesBadAndTheBootedOneCanBeMarked) {
  fw::BootRecord r = after_deploy(3);
  fw::GrubEnv e;
  e.ok = {1, 0};  // GRUB cleared B_OK after three boots without a verdict, then booted A
  e.tries = {1, 3};
  std::string why;
  ASSERT_TRUE(fw::take_grub_boot(r, 0, e, &why)) << why;
  EXPECT_EQ(r.slot[1].state, fw::SlotState::bad);
  EXPECT_EQ(r.slot[1].reason, "boot attempts exhausted: 3 boot(s) without a health verdict");
  EXPECT_EQ(r.try_slot, -1);
  EXPECT_EQ(r.booted_slot, 0);
  EXPECT_EQ(r.boot_count, 1u);
  EXPECT_EQ(fw::grub_env_lines(r), "ORDER=A B\nA_OK=1\nB_OK=0\nMAX_TRY=3\n");
  EXPECT_TRUE(fw::mark_good(r, 0, &why)) << why;
}

TEST(GrubEnv, ATrialBootKeepsItsTrialAndItsGrantedTries) {
  fw::BootRecord r = after_deploy(3);
  fw::GrubEnv e;
  e.ok = {1, 1};
  e.tries = {0, 1};
  ASSERT_TRUE(fw::take_grub_boot(r, 1, e));
  EXPECT_EQ(r.slot[1].state, fw::SlotState::installed);
  EXPECT_EQ(r.try_slot, 1);
  // MAX_TRY must not shrink as GRUB counts: the record keeps the tries granted.
  EXPECT_EQ(fw::grub_env_lines(r), "ORDER=B A\nA_OK=1\nB_OK=1\nMAX_TRY=3\n");
  std::string why;
  EXPECT_TRUE(fw::mark_bad(r, 1, "health check failed", &why)) << why;
  EXPECT_EQ(fw::grub_env_lines(r), "ORDER=A B\nA_OK=1\nB_OK=0\nMAX_TRY=3\n");
}

TEST(GrubEnv, ABootOfASlotTheRecordHoldsNothingInIsRefused) {
  fw::BootRecord r = after_deploy(3);
  r.slot[1].state = fw::SlotState::writing;
  std::string why;
  EXPECT_FALSE(fw::take_grub_boot(r, 1, fw::GrubEnv{}, &why));
  EXPECT_NE(why.find("as writing"), std::string::npos) << why;
  EXPECT_EQ(r.boot_count, 0u);
}
