// Test harness: the CANopen master and the puma-drives node logic on one in-process bus, with
// a simulated clock. Waiting (the master's bring-up sleeps, or the test's own cycle) advances
// time in small steps and lets the drives consume and produce frames at each step, so the
// whole exchange is deterministic and runs in milliseconds of real time.
#pragma once

#include <memory>
#include <string>

#include "arcsym/hal/bus/inproc_bus.hpp"
#include "arcsym/hal/canopen/master.hpp"
#include "arcsym/hal/clock.hpp"
#include "puma_drives/drive_set.hpp"

namespace arcsym::hal::test {

class EmulatedBus final : public Clock {
 public:
  explicit EmulatedBus(const puma_drives::EmulatorConfig& cfg = {})
      : bus_(std::make_unique<InprocBus>()), drives_(cfg) {
    drives_.power_on(t_);
    pump();
  }

  std::int64_t now_ns() override { return t_; }
  void sleep_until_ns(std::int64_t t) override { advance_to(t); }

  void advance_to(std::int64_t t) {
    while (t_ < t) {
      t_ = std::min(t, t_ + kStep);
      pump();
    }
  }
  void advance(std::int64_t dt) { advance_to(t_ + dt); }

  // Deliver what the master sent to the drives, run their timers, put their answers on the bus.
  void pump() {
    canopen::Frame f{};
    while (drive_port().receive(f) == RxResult::Frame) drives_.on_frame(f, t_);
    drives_.tick(t_);
    while (drives_.pop_due(t_, f)) drive_port().send(f);
  }

  std::string command(const std::string& c) { return drives_.command(c, t_); }

  InprocEndpoint& master_port() { return bus_->endpoint(0); }
  InprocEndpoint& drive_port() { return bus_->endpoint(1); }
  InprocBus& bus() { return *bus_; }
  puma_drives::DriveSet& drives() { return drives_; }

  static constexpr std::int64_t kStep = 250'000;  // 0.25 ms

 private:
  std::unique_ptr<InprocBus> bus_;  // large rings: keep them off the stack
  puma_drives::DriveSet drives_;
  std::int64_t t_ = 1'000'000'000;
};

}  // namespace arcsym::hal::test
