// Time source for the bus layer. The master asks it for "now" (heartbeat and SDO deadlines)
// and, only during bring-up, to wait. MonotonicClock is CLOCK_MONOTONIC; tests substitute a
// clock whose wait advances simulated time and lets emulated drives run.
#pragma once

#include <cstdint>

namespace arcsym::hal {

class Clock {
 public:
  virtual std::int64_t now_ns() = 0;
  virtual void sleep_until_ns(std::int64_t t_ns) = 0;

 protected:
  ~Clock() = default;
};

class MonotonicClock final : public Clock {
 public:
  std::int64_t now_ns() override;
  // clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), retried on EINTR a bounded number of times.
  void sleep_until_ns(std::int64_t t_ns) override;
};

}  // namespace arcsym::hal
