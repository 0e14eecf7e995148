// 10,000 control cycles with every allocation function counted: the count must stay zero.
// A plain main(): gtest allocates, and here nothing but the cycle may.
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/initial_configuration.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"
#include "heap_counter.hpp"

int main() {
  using namespace arcsym;
  namespace heap = arcsym::testing;
  // Self-check first: the counter must see an allocation, or a zero below proves nothing.
  heap::count_heap(true);
  // Calls the compiler may not elide (a new-expression it may): operator new, then malloc.
  void* probe = ::operator new(64);
  void* (*volatile m)(std::size_t) = std::malloc;
  void* probe2 = m(32);
  heap::count_heap(false);
  ::operator delete(probe);
  std::free(probe2);
  const long want = heap::heap_counts_malloc() ? 2 : 1;
  if (heap::heap_allocations() != want) {
    std::printf("allocation counter is not working (%ld, want %ld)\n", heap::heap_allocations(),
                want);
    return 1;
  }
  heap::reset_heap_allocations();

  ControllerConfig cfg;
  cfg.strategy = Strategy::mid;
  const Controller c = make_controller(cfg);
  const PipeBride path;
  Vec7 seed;
  seed << std::numbers::pi / 2, -std::numbers::pi / 3, std::numbers::pi, 0, std::numbers::pi / 3, 0,
      0;
  Vec7 theta = solve_initial_configuration(c, pipe_bride_sample(path, 0).pose, seed).theta;
  double checksum = 0.0;
  heap::count_heap(true);
  for (int k = 0; k < 10000; ++k) {
    const CycleResult r = control_cycle(c, theta, pipe_bride_sample(path, k * cfg.dt));
    theta = r.theta_next;
    checksum += r.position_error;
  }
  heap::count_heap(false);
  std::printf("10000 cycles: %ld heap allocations (checksum %g)\n", heap::heap_allocations(),
              checksum);
  return heap::heap_allocations() == 0 ? 0 : 1;
}
