// 10,000 control cycles with every allocation function counted: the count must stay zero.
// A plain main(): gtest allocates, and here nothing but the cycle may.
#include <cstdio>
#include <cstdlib>
#include <new>
#include <numbers>

#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/initial_configuration.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"

namespace {
bool g_counting = false;
long g_allocations = 0;
}  // namespace

// operator new/delete: counted here under every build (sanitizers included).
void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  std::abort();
}
void* operator new[](std::size_t n) {
  return operator new(n);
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

#if !defined(__SANITIZE_ADDRESS__)
// malloc itself, through glibc's internal entry points (ASan owns malloc in sanitizer builds).
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t m) {
  if (g_counting) ++g_allocations;
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_realloc(p, n);
}
#endif

int main() {
  using namespace arcsym;
  // Self-check first: the counter must see an allocation, or a zero below proves nothing.
  g_counting = true;
  volatile int* probe = new int(1);
  void* probe2 = std::malloc(32);
  g_counting = false;
  delete probe;
  std::free(probe2);
  // new counts itself and, outside sanitizer builds, the malloc beneath it: 1 or 3.
  if (g_allocations < 1) {
    std::printf("allocation counter is not working (%ld)\n", g_allocations);
    return 1;
  }
  g_allocations = 0;

  ControllerConfig cfg;
  cfg.strategy = Strategy::mid;
  const Controller c = make_controller(cfg);
  const PipeBride path;
  Vec7 seed;
  seed << std::numbers::pi / 2, -std::numbers::pi / 3, std::numbers::pi, 0, std::numbers::pi / 3, 0,
      0;
  Vec7 theta = solve_initial_configuration(c, pipe_bride_sample(path, 0).pose, seed).theta;
  double checksum = 0.0;
  g_counting = true;
  for (int k = 0; k < 10000; ++k) {
    const CycleResult r = control_cycle(c, theta, pipe_bride_sample(path, k * cfg.dt));
    theta = r.theta_next;
    checksum += r.position_error;
  }
  g_counting = false;
  std::printf("10000 cycles: %ld heap allocations (checksum %g)\n", g_allocations, checksum);
  return g_allocations == 0 ? 0 : 1;
}
