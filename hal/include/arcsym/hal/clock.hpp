/// \file
/// Time source for the bus layer. The master asks it for "now" (heartbeat and SDO deadlines)
/// and, only during bring-up, to wait. MonotonicClock is CLOCK_MONOTONIC; tests substitute a
/// clock whose wait advances simulated time and lets emulated drives run.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <cstdint>

namespace arcsym::hal {

/// clock_gettime(CLOCK_MONOTONIC) [ns]: the one reading of the monotonic clock for the HAL, the
/// cycle, the intake and the tools.
std::int64_t monotonic_now_ns();

/// Sleeps until the absolute time t_ns of CLOCK_MONOTONIC [ns] (clock_nanosleep TIMER_ABSTIME),
/// retried on EINTR a bounded number of times; returns at once when it has passed.
void sleep_until_monotonic_ns(std::int64_t t_ns);

/// A duration of s seconds (>= 0) in nanoseconds, rounded to the nearest: a configuration's cycle
/// period dt, so that every part of weldctl sleeps, reports and simulates the same period.
constexpr std::int64_t ns_from_seconds(double s) {
  return static_cast<std::int64_t>(s * 1e9 + 0.5);
}

/// A duration of ms milliseconds (>= 0) in nanoseconds, rounded to the nearest: the tools'
/// --cycle-ms and other millisecond options.
constexpr std::int64_t ns_from_ms(double ms) {
  return static_cast<std::int64_t>(ms * 1e6 + 0.5);
}

/// Time for the HAL: a monotonic clock in nanoseconds and an absolute sleep. An interface so that
/// tests can give simulated time; implementations never allocate or throw.
class Clock {
 public:
  /// Now [ns] on a monotonic time base (CLOCK_MONOTONIC for MonotonicClock).
  virtual std::int64_t now_ns() = 0;
  /// Sleeps until the absolute time t_ns [ns] of now_ns()'s time base; returns at once when it has
  /// passed.
  virtual void sleep_until_ns(std::int64_t t_ns) = 0;

 protected:
  ~Clock() = default;
};

/// The real clock: CLOCK_MONOTONIC.
class MonotonicClock final : public Clock {
 public:
  /// clock_gettime(CLOCK_MONOTONIC) [ns].
  std::int64_t now_ns() override;
  /// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), retried on EINTR a bounded number of times.
  void sleep_until_ns(std::int64_t t_ns) override;
};

}  // namespace arcsym::hal
