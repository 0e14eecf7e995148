// The cycle path allocates nothing: every allocation in this test binary is counted while
// the master's (or the simulated bus's) cycle() runs. The emulated drives and the test's own
// bookkeeping run outside the counted windows.
#include <gtest/gtest.h>

#include <vector>

#include "arcsym/hal/sim/sim_drive_bus.hpp"
#include "emulated_bus.hpp"
#include "heap_counter.hpp"

namespace hal = arcsym::hal;
using arcsym::testing::count_heap;
using arcsym::testing::heap_allocations;
using arcsym::testing::reset_heap_allocations;

TEST(NoHeap, CanopenMasterCycles) {
  hal::test::EmulatedBus emu;
  hal::canopen::CanopenMaster m(emu.master_port(), emu, {});
  ASSERT_EQ(m.bring_up(), hal::BusStatus::Ok) << m.failure();
  hal::CycleFeedback fb{};
  hal::JointVector q{};
  hal::FaultEvent e{};
  reset_heap_allocations();
  for (int k = 0; k < 500; ++k) {
    emu.advance(4'000'000);
    q[0] = 1e-4 * k;
    count_heap(true);
    const hal::BusStatus s = m.cycle(q, fb);
    m.next_fault(e);
    (void)m.counters();
    count_heap(false);
    ASSERT_EQ(s, hal::BusStatus::Ok);
  }
  count_heap(true);
  m.quick_stop();
  m.disable();
  count_heap(false);
  EXPECT_EQ(heap_allocations(), 0);
}

TEST(NoHeap, CountsWhatItShould) {
  // The counter itself works (so that the zero above means something).
  // (A vector's storage, since a bare new/delete pair may be elided by the compiler.)
  reset_heap_allocations();
  count_heap(true);
  std::vector<int> v(100, 1);
  count_heap(false);
  EXPECT_EQ(v.size(), 100u);
  EXPECT_EQ(heap_allocations(), 1);
}

TEST(NoHeap, SimDriveBusCycles) {
  hal::sim::SimDriveBus bus({});
  ASSERT_EQ(bus.bring_up(), hal::BusStatus::Ok);
  hal::CycleFeedback fb{};
  reset_heap_allocations();
  count_heap(true);
  for (int k = 0; k < 500; ++k) bus.cycle({}, fb);
  bus.inject_fault(2, 0x8611, 0x21);
  for (int k = 0; k < 50; ++k) bus.cycle({}, fb);
  count_heap(false);
  EXPECT_EQ(heap_allocations(), 0);
}
