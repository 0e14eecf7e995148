// Runs a validated path through WeldController on simulated drives as weldctl's cycle does it:
// the drives brought up at the configuration's home, the controller enabled from what they
// report, the ring fed as it drains (as the intake streams), START posted with the validated
// start, the arc handed to the simulated power source. Shared by the tests that compare the
// firmware's commands with the core's or with weldpath's prediction, and by the arc's tests.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <utility>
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
  for (std::size_t i = 0; i < 6; ++i) sc.initial_rad[i] = cfg.cell.home(static_cast<int>(i));
  hal::sim::SimDriveBus bus(sc);
  EXPECT_EQ(bus.bring_up(), hal::BusStatus::Ok);
  hal::JointVector targets{};
  for (std::size_t i = 0; i < 6; ++i) targets[i] = cfg.cell.home(static_cast<int>(i));
  hal::CycleFeedback fb;
  bus.cycle(targets, fb);
  Vec7 q = Vec7::Zero();
  for (int i = 0; i < 6; ++i) q(i) = fb.axes[static_cast<std::size_t>(i)].position_rad;
  return q;
}

/// What a run on simulated drives gives back.
struct SimRun {
  std::vector<Vec7> commands;                ///< per path sample executed: joints, virtual joint
  std::vector<LogRecord> log;                ///< weldctl's log records of the run
  ControllerStatus end;                      ///< the status once at rest
  hal::canopen::PowerSourceOutputs outputs;  ///< what the power source was told last
  bool quick_stop = false;                   ///< a cycle asked for a quick stop
  std::size_t cycles = 0;                    ///< cycles run
};

/// Called after each cycle's tick with the bus (to inject what a test needs) and the status.
using CycleHook = std::function<void(hal::sim::SimDriveBus&, const ControllerStatus&)>;

/// WeldController on simulated drives (and the simulated power source when the configuration
/// names one), as weldctl's cycle runs it: the ring fed as it drains (as the intake streams),
/// START posted with the validated start, the arc command handed to the bus; until the
/// controller is idle or in fault with the arc off.
inline SimRun run_on_sim_drives(const WeldctlConfig& cfg, const ValidatedPath& p,
                                const CycleHook& after_tick = {}) {
  hal::sim::SimConfig sc;
  for (std::size_t i = 0; i < 6; ++i) sc.initial_rad[i] = cfg.cell.home(static_cast<int>(i));
  sc.cycle_ns = hal::ns_from_seconds(cfg.controller.dt);
  sc.power_source = cfg.power_source.node != 0;
  hal::sim::SimDriveBus bus(sc);
  EXPECT_EQ(bus.bring_up(), hal::BusStatus::Ok);
  auto ring = std::make_unique<WeldPathRing>();
  CommandMailbox mailbox;
  auto log = std::make_unique<WeldLogRing>();
  WeldController ctl(cfg, *ring, mailbox, *log);
  hal::JointVector targets{};
  for (std::size_t i = 0; i < 6; ++i) targets[i] = cfg.cell.home(static_cast<int>(i));
  hal::CycleFeedback fb;
  bus.cycle(targets, fb);
  ctl.enable(fb);

  SimRun out;
  std::size_t fed = 0;
  auto feed = [&] {
    while (fed < p.samples.size() && ring->push(p.samples[fed])) ++fed;
  };
  feed();
  EXPECT_TRUE(
      mailbox.post({Command::start, static_cast<std::uint32_t>(p.samples.size()), 1, p.start}));
  const std::size_t limit = p.samples.size() + 200000;  // the approach and the stop included
  for (std::size_t k = 0; k < limit; ++k) {
    bus.cycle(targets, fb);
    hal::FaultEvent ev;
    const bool have = bus.next_fault(ev);
    const std::uint32_t before = ctl.status().path_index;
    const TickOutput o = ctl.tick(fb, have ? &ev : nullptr);
    out.quick_stop = out.quick_stop || o.quick_stop;
    bus.set_arc(o.arc);
    targets = o.targets;
    const ControllerStatus& st = ctl.status();
    if (st.path_index != before) {  // one path sample executed this cycle
      Vec7 c;
      for (int i = 0; i < 6; ++i) c(i) = targets[static_cast<std::size_t>(i)];
      c(6) = st.virtual_joint;
      out.commands.push_back(c);
    }
    if (after_tick) after_tick(bus, st);
    feed();
    ++out.cycles;
    LogRecord r;
    while (log->pop(r)) out.log.push_back(r);
    if ((st.state == ControllerState::idle || st.state == ControllerState::fault) &&
        static_cast<ArcState>(st.arc_state) == ArcState::off)
      break;
  }
  out.end = ctl.status();
  out.outputs = bus.arc_outputs();
  return out;
}

/// The commands of a run that must end complete, without a quick stop (run_on_sim_drives).
inline std::vector<Vec7> firmware_run(const WeldctlConfig& cfg, const ValidatedPath& p) {
  SimRun r = run_on_sim_drives(cfg, p);
  EXPECT_FALSE(r.quick_stop);
  EXPECT_EQ(r.end.state, ControllerState::idle);
  EXPECT_EQ(r.end.last_stop, StopReason::path_complete);
  return std::move(r.commands);
}

}  // namespace arcsym::firmware::testing
