// The arcsym HAL as an integrator drives it: six simulated drives behind arcsym::hal::DriveBus
// (the interface the SocketCAN CANopen master implements too), brought up, then moved by a
// ramp of position targets, 4 ms per cycle, and read back. Exit 0 when every axis ends on its
// target to within one encoder count and no fault was raised.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "arcsym/hal/drive_bus.hpp"
#include "arcsym/hal/sim/sim_drive_bus.hpp"

int main() {
  arcsym::hal::sim::SimConfig config;  // Puma encoders, nodes 1-6, ideal following, 4 ms
  arcsym::hal::sim::SimDriveBus sim(config);
  arcsym::hal::DriveBus& bus = sim;  // from here on only the bus-neutral interface

  if (bus.bring_up() != arcsym::hal::BusStatus::Ok) {
    std::printf("sim_bus: bring-up failed\n");
    return 1;
  }
  arcsym::hal::JointVector target{};
  arcsym::hal::CycleFeedback feedback;
  const int cycles = 500;  // 2 s: each axis moves 0.1 rad per second for 1 s, then holds
  for (int k = 0; k < cycles; ++k) {
    const double s = k < 250 ? k * 0.004 : 1.0;
    for (std::size_t i = 0; i < arcsym::hal::kAxes; ++i) target[i] = 0.1 * s * (i % 2 ? -1.0 : 1.0);
    if (bus.cycle(target, feedback) != arcsym::hal::BusStatus::Ok) {
      arcsym::hal::FaultEvent fault;
      while (bus.next_fault(fault))
        std::printf("sim_bus: fault on axis %u\n", static_cast<unsigned>(fault.axis));
      return 1;
    }
  }
  bool ok = !feedback.any_fault;
  for (const arcsym::hal::AxisFeedback& axis : feedback.axes)
    ok = ok && std::abs(axis.position_counts - axis.target_counts) <= 1;
  bus.disable();
  std::printf(
      "sim_bus: %d cycles on six simulated drives, axis 1 at %.6f rad (target %.6f), "
      "%llu cycles counted: %s\n",
      cycles, feedback.axes[0].position_rad, target[0],
      static_cast<unsigned long long>(bus.counters().cycles), ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
