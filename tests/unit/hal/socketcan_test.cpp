// What of the SocketCAN backend can be checked without CAN in the kernel: the filter table and
// the error path for an interface that does not exist (the real socket runs on the target).
#include <gtest/gtest.h>

#include "arcsym/hal/socketcan/socketcan_transport.hpp"

namespace sc = arcsym::hal::socketcan;

TEST(SocketCan, MasterFiltersAreExactMatchesPerNode) {
  const std::uint8_t nodes[] = {1, 6};
  can_filter f[8];
  ASSERT_EQ(sc::master_filters(nodes, f, 8), 8u);
  const canid_t want[] = {0x181, 0x081, 0x581, 0x701, 0x186, 0x086, 0x586, 0x706};
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(f[i].can_id, want[i]);
    EXPECT_EQ(f[i].can_mask, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG);
  }
  EXPECT_EQ(sc::master_filters(nodes, f, 3), 3u);  // never writes past the table
}

TEST(SocketCan, MissingInterfaceIsAnErrorValue) {
  sc::SocketCanTransport t;
  EXPECT_EQ(t.open("nosuchcan9", {}, 0), sc::OpenStatus::NoSuchInterface);
  EXPECT_FALSE(t.is_open());
  arcsym::hal::canopen::Frame f{};
  EXPECT_EQ(t.send(f), arcsym::hal::TxResult::Error);
  EXPECT_EQ(t.receive(f), arcsym::hal::RxResult::Error);
}
