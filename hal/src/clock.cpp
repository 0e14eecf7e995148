#include "arcsym/hal/clock.hpp"

#include <cerrno>
#include <ctime>

namespace arcsym::hal {

std::int64_t monotonic_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleep_until_monotonic_ns(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  for (int i = 0; i < 16; ++i) {
    if (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != EINTR) return;
  }
}

std::int64_t MonotonicClock::now_ns() {
  return monotonic_now_ns();
}

void MonotonicClock::sleep_until_ns(std::int64_t t_ns) {
  sleep_until_monotonic_ns(t_ns);
}

}  // namespace arcsym::hal
