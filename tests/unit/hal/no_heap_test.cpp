// The cycle path allocates nothing: every operator new in this test binary is counted while
// the master's (or the simulated bus's) cycle() runs. The emulated drives and the test's own
// bookkeeping run outside the counted windows.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>
#include <vector>

#include "arcsym/hal/sim/sim_drive_bus.hpp"
#include "emulated_bus.hpp"

// The replacements below pair operator new with malloc and operator delete with free, which
// GCC cannot see across inlining into gtest's code and would flag.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
bool g_counting = false;
long g_allocations = 0;
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return ::operator new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace hal = arcsym::hal;

TEST(NoHeap, CanopenMasterCycles) {
  hal::test::EmulatedBus emu;
  hal::canopen::CanopenMaster m(emu.master_port(), emu, {});
  ASSERT_EQ(m.bring_up(), hal::BusStatus::Ok) << m.failure();
  hal::CycleFeedback fb{};
  hal::JointVector q{};
  hal::FaultEvent e{};
  g_allocations = 0;
  for (int k = 0; k < 500; ++k) {
    emu.advance(4'000'000);
    q[0] = 1e-4 * k;
    g_counting = true;
    const hal::BusStatus s = m.cycle(q, fb);
    m.next_fault(e);
    (void)m.counters();
    g_counting = false;
    ASSERT_EQ(s, hal::BusStatus::Ok);
  }
  g_counting = true;
  m.quick_stop();
  m.disable();
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
}

TEST(NoHeap, CountsWhatItShould) {
  // The counter itself works (so that the zero above means something).
  // (A vector's storage, since a bare new/delete pair may be elided by the compiler.)
  g_allocations = 0;
  g_counting = true;
  std::vector<int> v(100, 1);
  g_counting = false;
  EXPECT_EQ(v.size(), 100u);
  EXPECT_EQ(g_allocations, 1);
}

TEST(NoHeap, SimDriveBusCycles) {
  hal::sim::SimDriveBus bus({});
  ASSERT_EQ(bus.bring_up(), hal::BusStatus::Ok);
  hal::CycleFeedback fb{};
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 500; ++k) bus.cycle({}, fb);
  bus.inject_fault(2, 0x8611, 0x21);
  for (int k = 0; k < 50; ++k) bus.cycle({}, fb);
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
}
