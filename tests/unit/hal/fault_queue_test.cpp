// The fault queue behind both buses' next_fault(): oldest first through wrap-around, a full
// queue refuses the newest and the bus counts the drop.
#include <gtest/gtest.h>

#include "arcsym/hal/fault_queue.hpp"
#include "arcsym/hal/sim/sim_drive_bus.hpp"

namespace arcsym::hal {
namespace {

FaultEvent event(std::uint16_t code) {
  FaultEvent e;
  e.emcy_code = code;
  return e;
}

TEST(FaultQueue, OldestFirstThroughWrapAround) {
  FaultQueue q;
  FaultEvent out;
  EXPECT_FALSE(q.pop(out));
  std::uint16_t next_in = 0, next_out = 0;
  // Three rounds of 20 in, 20 out: the indices wrap past the capacity twice.
  for (int round = 0; round < 3; ++round) {
    for (int k = 0; k < 20; ++k) ASSERT_TRUE(q.push(event(next_in++)));
    EXPECT_EQ(q.size(), 20u);
    for (int k = 0; k < 20; ++k) {
      ASSERT_TRUE(q.pop(out));
      EXPECT_EQ(out.emcy_code, next_out++);
    }
  }
  EXPECT_FALSE(q.pop(out));
}

TEST(FaultQueue, AFullQueueRefusesTheNewest) {
  FaultQueue q;
  for (std::uint16_t k = 0; k < FaultQueue::kCapacity; ++k) ASSERT_TRUE(q.push(event(k)));
  EXPECT_FALSE(q.push(event(999)));
  EXPECT_EQ(q.size(), FaultQueue::kCapacity);
  FaultEvent out;
  for (std::uint16_t k = 0; k < FaultQueue::kCapacity; ++k) {
    ASSERT_TRUE(q.pop(out));
    EXPECT_EQ(out.emcy_code, k);  // the 999 never got in
  }
}

TEST(FaultQueue, TheSimulatedBusCountsWhatItDrops) {
  sim::SimDriveBus bus({});
  ASSERT_EQ(bus.bring_up(), BusStatus::Ok);
  const std::size_t extra = 5;
  for (std::size_t k = 0; k < FaultQueue::kCapacity + extra; ++k)
    bus.inject_fault(k % kAxes, static_cast<std::uint16_t>(0x1000 + k), 0);
  EXPECT_EQ(bus.counters().faults_dropped, extra);
  FaultEvent out;
  std::size_t n = 0;
  while (bus.next_fault(out)) EXPECT_EQ(out.emcy_code, 0x1000 + n++);
  EXPECT_EQ(n, FaultQueue::kCapacity);
}

}  // namespace
}  // namespace arcsym::hal
