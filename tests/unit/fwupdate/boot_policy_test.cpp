#include "arcsym/fwupdate/boot_policy.hpp"

#include <gtest/gtest.h>

namespace fw = arcsym::fwupdate;

namespace {

/// A good v1 in A and a freshly deployed v2 in B with `tries` trial boots.
fw::BootRecord after_deploy(int tries) {
  fw::BootRecord r;
  r.good_slot = 0;
  r.try_slot = 1;
  // (Whole-struct assignments: member-wise string assignments here trip GCC 12's bogus
  // -Wrestrict at -O3, GCC bug 105329.)
  r.slot[0] = fw::SlotInfo{fw::SlotState::good, std::string("1.0.0"), 0, 0, {}, 0, {}};
  r.slot[1] = fw::SlotInfo{fw::SlotState::installed, std::string("2.0.0"), 0, 0, {}, tries, {}};
  return r;
}

}  // namespace

TEST(BootPolicy, TrialBootsCountDownThenFallBack) {
  fw::BootRecord r = after_deploy(2);
  auto c = fw::choose_boot(r);
  EXPECT_EQ(c.slot, 1);
  EXPECT_TRUE(c.trial);
  EXPECT_EQ(c.tries_left, 1);
  EXPECT_EQ(r.booted_slot, 1);
  c = fw::choose_boot(r);
  EXPECT_EQ(c.slot, 1);
  EXPECT_EQ(c.tries_left, 0);
  // Never marked good: the third boot gives B up and takes the good slot.
  c = fw::choose_boot(r);
  EXPECT_EQ(c.slot, 0);
  EXPECT_FALSE(c.trial);
  EXPECT_EQ(r.slot[1].state, fw::SlotState::bad);
  EXPECT_EQ(r.slot[1].reason, "boot attempts exhausted: never marked good");
  EXPECT_EQ(r.try_slot, -1);
  EXPECT_EQ(r.boot_count, 3u);
  // And it stays there.
  EXPECT_EQ(fw::choose_boot(r).slot, 0);
}

TEST(BootPolicy, HealthyTrialBecomesTheGoodSlot) {
  fw::BootRecord r = after_deploy(3);
  ASSERT_EQ(fw::choose_boot(r).slot, 1);
  std::string why;
  ASSERT_TRUE(fw::mark_good(r, 1, &why)) << why;
  EXPECT_EQ(r.good_slot, 1);
  EXPECT_EQ(r.try_slot, -1);
  EXPECT_EQ(r.slot[1].state, fw::SlotState::good);
  EXPECT_EQ(fw::choose_boot(r).slot, 1);
  EXPECT_EQ(fw::inactive_slot(r), 0);  // the next deploy overwrites the old release
}

TEST(BootPolicy, FailedHealthCheckRollsBackAtTheNextBoot) {
  fw::BootRecord r = after_deploy(3);
  ASSERT_EQ(fw::choose_boot(r).slot, 1);
  ASSERT_TRUE(fw::mark_bad(r, 1, "weldctl exit 4: cannot open CAN interface can7"));
  EXPECT_EQ(r.slot[1].state, fw::SlotState::bad);
  EXPECT_EQ(r.slot[1].reason,
            "health check failed: weldctl exit 4: cannot open CAN interface can7");
  const auto c = fw::choose_boot(r);
  EXPECT_EQ(c.slot, 0);
  EXPECT_EQ(r.good_slot, 0);
}

TEST(BootPolicy, OnlyTheBootedSlotCanBeMarked) {
  fw::BootRecord r = after_deploy(3);
  ASSERT_EQ(fw::choose_boot(r).slot, 1);
  std::string why;
  EXPECT_FALSE(fw::mark_good(r, 0, &why));
  EXPECT_NE(why.find("not the booted slot"), std::string::npos);
  EXPECT_FALSE(fw::mark_bad(r, 0, "x", &why));
}

TEST(BootPolicy, AFailingGoodSlotIsAnnotatedNotAbandoned) {
  fw::BootRecord r = after_deploy(0);
  r.try_slot = -1;
  ASSERT_EQ(fw::choose_boot(r).slot, 0);
  ASSERT_TRUE(fw::mark_bad(r, 0, "drive 3 silent"));
  EXPECT_EQ(r.slot[0].state, fw::SlotState::good);
  EXPECT_EQ(r.good_slot, 0);
  EXPECT_NE(r.slot[0].reason.find("drive 3 silent"), std::string::npos);
}

TEST(BootPolicy, AWrittenOverTrialIsNotBooted) {
  fw::BootRecord r = after_deploy(3);
  r.slot[1].state = fw::SlotState::writing;  // a deploy was cut short
  const auto c = fw::choose_boot(r);
  EXPECT_EQ(c.slot, 0);
  EXPECT_EQ(r.try_slot, -1);
}

TEST(BootPolicy, GivingUpTheGoodSlotFallsBackToAnOlderGoodOne) {
  fw::BootRecord r = after_deploy(0);
  r.try_slot = -1;
  r.slot[1].state = fw::SlotState::good;  // B was good before A
  fw::give_up_slot(r, 0, "failed verification at boot");
  EXPECT_EQ(r.good_slot, -1);
  EXPECT_EQ(fw::choose_boot(r).slot, 1);
  EXPECT_EQ(r.good_slot, 1);
  fw::give_up_slot(r, 1, "failed too");
  EXPECT_EQ(fw::choose_boot(r).slot, -1);
}

TEST(BootPolicy, NoGoodSlotMeansDeployWritesA) {
  fw::BootRecord r;
  EXPECT_EQ(fw::inactive_slot(r), 0);
  EXPECT_EQ(fw::choose_boot(r).slot, -1);
}
