#include "arcsym/fwupdate/boot_policy.hpp"

#include <gtest/gtest.h>

#include "arcsym/fwupdate/grub_env.hpp"
#include "fw_test_records.hpp"

namespace fw = arcsym::fwupdate;
using fwtest::after_deploy;

namespace {

/// GRUB booted `slot` with both slots still on its list (its first try).
void grub_boots(fw::BootRecord& r, int slot) {
  fw::GrubEnv e;
  e.ok = {1, 1};
  e.tries[static_cast<std::size_t>(slot)] = 1;
  std::string why;
  ASSERT_TRUE(fw::take_grub_boot(r, slot, e, &why)) << why;
}

}  // namespace

TEST(BootPolicy, HealthyTrialBecomesTheGoodSlot) {
  fw::BootRecord r = after_deploy(3);
  grub_boots(r, 1);
  std::string why;
  ASSERT_TRUE(fw::mark_good(r, 1, &why)) << why;
  EXPECT_EQ(r.good_slot, 1);
  EXPECT_EQ(r.try_slot, -1);
  EXPECT_EQ(r.slot[1].state, fw::SlotState::good);
  EXPECT_EQ(fw::grub_env_lines(r), "ORDER=B A\nA_OK=1\nB_OK=1\nMAX_TRY=3\n");
  EXPECT_EQ(fw::inactive_slot(r), 0);  // the next deploy overwrites the old release
}

TEST(BootPolicy, FailedHealthCheckTakesTheTrialOffGrubsList) {
  fw::BootRecord r = after_deploy(3);
  grub_boots(r, 1);
  ASSERT_TRUE(fw::mark_bad(r, 1, "weldctl exit 4: cannot open CAN interface can7"));
  EXPECT_EQ(r.slot[1].state, fw::SlotState::bad);
  EXPECT_EQ(r.slot[1].reason,
            "health check failed: weldctl exit 4: cannot open CAN interface can7");
  EXPECT_EQ(r.try_slot, -1);
  EXPECT_EQ(r.good_slot, 0);
  EXPECT_EQ(fw::grub_env_lines(r), "ORDER=A B\nA_OK=1\nB_OK=0\nMAX_TRY=3\n");
}

TEST(BootPolicy, OnlyTheBootedSlotCanBeMarked) {
  fw::BootRecord r = after_deploy(3);
  grub_boots(r, 1);
  std::string why;
  EXPECT_FALSE(fw::mark_good(r, 0, &why));
  EXPECT_NE(why.find("not the booted slot"), std::string::npos);
  EXPECT_FALSE(fw::mark_bad(r, 0, "x", &why));
}

TEST(BootPolicy, AFailingGoodSlotIsAnnotatedNotAbandoned) {
  fw::BootRecord r = after_deploy(0);
  r.try_slot = -1;
  grub_boots(r, 0);
  ASSERT_TRUE(fw::mark_bad(r, 0, "drive 3 silent"));
  EXPECT_EQ(r.slot[0].state, fw::SlotState::good);
  EXPECT_EQ(r.good_slot, 0);
  EXPECT_NE(r.slot[0].reason.find("drive 3 silent"), std::string::npos);
  EXPECT_EQ(fw::grub_env_lines(r).find("A_OK=1"), 10u) << "A stays on GRUB's list";
}

TEST(BootPolicy, NoGoodSlotMeansDeployWritesA) {
  fw::BootRecord r;
  EXPECT_EQ(fw::inactive_slot(r), 0);
  std::string why;
  EXPECT_FALSE(fw::take_grub_boot(r, 0, fw::GrubEnv{}, &why));
}
