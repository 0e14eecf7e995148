#include "arcsym/fwupdate/install_protocol.hpp"

#include <gtest/gtest.h>

namespace fw = arcsym::fwupdate;

TEST(InstallProtocol, RequestLineRoundTrips) {
  const fw::InstallRequest r{123456, std::string(64, 'c'), 2, true};
  std::string line = fw::format_install_request(r);
  ASSERT_EQ(line.back(), '\n');
  line.pop_back();
  std::string why;
  const auto p = fw::parse_install_request(line, &why);
  ASSERT_TRUE(p) << why;
  EXPECT_EQ(p->size, 123456u);
  EXPECT_EQ(p->sha256, r.sha256);
  EXPECT_EQ(p->tries, 2);
  EXPECT_TRUE(p->force);
}

TEST(InstallProtocol, MalformedRequestsAreRefused) {
  const std::string sha(64, 'a');
  for (const std::string& bad :
       {std::string("arcsym-install 2 INSTALL"), "arcsym-install 2 INSTALL 10 " + sha + " 3",
        "arcsym-install 2 INSTALL 0 " + sha + " 3 0",
        "arcsym-install 2 INSTALL 10 " + sha.substr(1) + " 3 0",
        "arcsym-install 2 INSTALL 10 " + sha + " 10 0",
        "arcsym-install 2 INSTALL 10 " + sha + " 0 0",
        "arcsym-install 2 INSTALL 10 " + sha + " 3 2",
        "arcsym-install 2 INSTALL 10 " + sha + " 3 0 extra",
        "arcsym-install 1 INSTALL 10 " + sha + " 1.0.0 t 3 0"})
    EXPECT_FALSE(fw::parse_install_request(bad, nullptr)) << bad;
}

TEST(InstallProtocol, TheTargetAppliesTheDeployPolicyItself) {
  fw::BootRecord r;
  r.compatible = "arcsym-test";
  r.slot_size = 1000;
  r.good_slot = 0;
  r.slot[0] = fw::SlotInfo{fw::SlotState::good, std::string("1.2.0"), 0, 0, {}, 0, {}};
  EXPECT_EQ(fw::install_refusal(r, "arcsym-test", "1.3.0", 1000, false), "");
  EXPECT_EQ(fw::install_refusal(r, "arcsym-test", "1.2.0", 10, false), "");  // a re-install
  EXPECT_NE(fw::install_refusal(r, "other", "1.3.0", 10, false).find("is for target 'other'"),
            std::string::npos);
  EXPECT_NE(fw::install_refusal(r, "arcsym-test", "1.3.0", 1001, false).find("does not fit"),
            std::string::npos);
  EXPECT_NE(fw::install_refusal(r, "arcsym-test", "1.1.9", 10, false).find("older than"),
            std::string::npos);
  EXPECT_EQ(fw::install_refusal(r, "arcsym-test", "1.1.9", 10, true), "");
}
