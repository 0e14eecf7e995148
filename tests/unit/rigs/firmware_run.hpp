// Runs a validated path through WeldController on simulated drives as weldctl's cycle does it:
// the drives brought up at the configuration's home, the controller enabled from what they
// report, the ring fed as it drains (as the intake streams), START posted with the validated
// start. Shared by the tests that compare the firmware's commands with the core's or with
// weldpath's prediction.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "arcsym/firmware/config_file.hpp"
#include "arcsym/firmware/path_ring.hpp"
#include "arcsym/firmware/weld_controller.hpp"
#include "arcsym/hal/clock.hpp"
#include "arcsym/hal/sim/sim_drive_bus.hpp"

namespace arcsym::firmware::testing {

/// The demo's weldctl configuration (tools/arcsym.d/demo.sh): the mean-joint strategy at the
/// placement `weldpath place` found, its theta_Lambda, k = 5; read as weldctl reads it.
inline WeldctlConfig demo_config() {
  const ConfigResult r = parse_config(
      "[controller]\n"
      "cycle_ms = 4.0\n"
      "strategy = \"mean\"\n"
      "theta_bar = [1.074223, -0.697492, 2.736508, -0.065876, 1.264820, -0.883912]\n"
      "k_null = 5\n"
      "[bus]\n"
      "interface = \"sim\"\n"
      "[placement]\n"
      "xyz = [0.356592, 0.0620453, 0.151352]\n"
      "yaw = 0.282006\n",
      "demo.toml");
  EXPECT_TRUE(r.ok) << r.error;
  return r.config;
}

/// What the intake hands the cycle: validated samples (base frame) and the start configuration.
struct ValidatedPath {
  std::vector<RingSample> samples;
  Vec7 start = Vec7::Zero();
};

/// The commanded joints as weldctl's enable() takes them from the drives at home (encoder
/// counts), the virtual joint 0: what the intake validates a path from.
inline Vec7 enabled_command(const WeldctlConfig& cfg) {
  hal::sim::SimConfig sc;
  for (std::size_t i = 0; i < 6; ++i) sc.initial_rad[i] = cfg.home(static_cast<int>(i));
  hal::sim::SimDriveBus bus(sc);
  EXPECT_EQ(bus.bring_up(), hal::BusStatus::Ok);
  hal::JointVector targets{};
  for (std::size_t i = 0; i < 6; ++i) targets[i] = cfg.home(static_cast<int>(i));
  hal::CycleFeedback fb;
  bus.cycle(targets, fb);
  Vec7 q = Vec7::Zero();
  for (int i = 0; i < 6; ++i) q(i) = fb.axes[static_cast<std::size_t>(i)].position_rad;
  return q;
}

/// WeldController on simulated drives: the ring fed as it drains (as the intake streams), START
/// posted with the validated start; the command of each path sample recorded (joints published,
/// virtual joint from the status).
inline std::vector<Vec7> firmware_run(const WeldctlConfig& cfg, const ValidatedPath& p) {
  hal::sim::SimConfig sc;
  for (std::size_t i = 0; i < 6; ++i) sc.initial_rad[i] = cfg.home(static_cast<int>(i));
  sc.cycle_ns = hal::ns_from_seconds(cfg.controller.dt);
  hal::sim::SimDriveBus bus(sc);
  EXPECT_EQ(bus.bring_up(), hal::BusStatus::Ok);
  auto ring = std::make_unique<WeldPathRing>();
  CommandMailbox mailbox;
  WeldLogRing log;
  WeldController ctl(cfg, *ring, mailbox, log);
  hal::JointVector targets{};
  for (std::size_t i = 0; i < 6; ++i) targets[i] = cfg.home(static_cast<int>(i));
  hal::CycleFeedback fb;
  bus.cycle(targets, fb);
  ctl.enable(fb);

  std::size_t fed = 0;
  auto feed = [&] {
    while (fed < p.samples.size() && ring->push(p.samples[fed])) ++fed;
  };
  feed();
  EXPECT_TRUE(
      mailbox.post({Command::start, static_cast<std::uint32_t>(p.samples.size()), 1, p.start}));
  std::vector<Vec7> out;
  const std::size_t limit = p.samples.size() + 200000;  // the approach and the stop included
  for (std::size_t k = 0; k < limit; ++k) {
    bus.cycle(targets, fb);
    hal::FaultEvent ev;
    const bool have = bus.next_fault(ev);
    const std::uint32_t before = ctl.status().path_index;
    const TickOutput o = ctl.tick(fb, have ? &ev : nullptr);
    EXPECT_FALSE(o.quick_stop);
    targets = o.targets;
    const ControllerStatus& st = ctl.status();
    if (st.path_index != before) {  // one path sample executed this cycle
      Vec7 c;
      for (int i = 0; i < 6; ++i) c(i) = targets[static_cast<std::size_t>(i)];
      c(6) = st.virtual_joint;
      out.push_back(c);
    }
    feed();
    if (st.state == ControllerState::idle || st.state == ControllerState::fault) break;
  }
  EXPECT_EQ(ctl.status().state, ControllerState::idle);
  EXPECT_EQ(ctl.status().last_stop, StopReason::path_complete);
  return out;
}

}  // namespace arcsym::firmware::testing
