#include "arcsym/firmware/realtime_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace arcsym::firmware {

namespace {
void append(RealtimeReport& r, const char* what, int err) {
  const std::size_t used = std::strlen(r.message);
  std::snprintf(r.message + used, sizeof r.message - used, "%s%s refused (%s)", used ? "; " : "",
                what, std::strerror(err));
}

[[gnu::noinline]] void prefault_stack(std::size_t bytes) {
  // Touch the stack once now so the cycle never takes a page fault on it.
  volatile unsigned char buf[256 * 1024];
  const std::size_t n = bytes < sizeof buf ? bytes : sizeof buf;
  for (std::size_t i = 0; i < n; i += 4096) buf[i] = 0;
}
}  // namespace

void lock_memory(RealtimeReport& r, std::size_t stack_bytes) {
  r.memory_locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  if (!r.memory_locked) append(r, "mlockall", errno);
  prefault_stack(stack_bytes);
}

void keep_off_cpu(int cpu) {
  if (cpu < 0) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0 || !CPU_ISSET(cpu, &set) || CPU_COUNT(&set) < 2)
    return;
  CPU_CLR(cpu, &set);
  pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

void make_thread_realtime(RealtimeReport& r, int cpu, int priority) {
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    r.pinned = err == 0;
    if (err != 0) append(r, "CPU affinity", err);
  }
  sched_param p{};
  p.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  r.fifo = err == 0;
  r.priority = r.fifo ? priority : 0;
  if (err != 0) append(r, "SCHED_FIFO", err);
}

}  // namespace arcsym::firmware
