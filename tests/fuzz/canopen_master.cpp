// Fuzz harness: the CANopen master (hal/src/canopen) on a bus it cannot trust. The master runs
// against the real drive logic of puma-drives on the in-process bus with a simulated clock, as
// tests/unit/rigs/emulated_bus.hpp does, but every frame it receives passes through a transport
// that the input scripts: deliver the drives' next frame, drop it, or put a frame of the
// input's making in front of it (any COB-ID and flags, DLC 0..15, SDO answers, aborts and
// toggles out of order, EMCY, heartbeats, TPDOs with any position and statusword), during
// bring-up and during the cycle. Checks, besides no crash and no sanitizer report:
//   - never beyond limits: every RPDO's target is the target the cycle was given, or a hold
//     inside the drive's software position limits (the cell's joint limits in counts);
//   - a defined end: a bring-up that fails says why and leaves the master refusing to cycle;
//     after quick_stop() every RPDO carries the quick-stop controlword; the fault queue is
//     bounded;
//   - the welding power source (node 10, emulated too) is never switched on as a side effect:
//     until the cycle asks for the arc its RPDO carries every output off.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <memory>

#include "arcsym/cell/cell.hpp"
#include "arcsym/hal/bus/inproc_bus.hpp"
#include "arcsym/hal/canopen/master.hpp"
#include "arcsym/hal/canopen/power_source.hpp"
#include "puma_drives/drive_set.hpp"

namespace hal = arcsym::hal;
namespace co = arcsym::hal::canopen;

namespace {

struct Script {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t u8() { return n > 0 ? (--n, *p++) : 0; }
};

// The drives, the bus and the clock (emulated_bus.hpp's arrangement).
class Rig final : public hal::Clock, public hal::FrameTransport {
 public:
  Rig(Script& s, const co::MasterConfig& mc, const puma_drives::EmulatorConfig& ec)
      : script_(s), cfg_(mc), bus_(std::make_unique<hal::InprocBus>()), drives_(ec) {
    drives_.power_on(t_);
    pump();
  }
  std::int64_t now_ns() override { return t_; }
  void sleep_until_ns(std::int64_t t) override { advance_to(t); }
  void advance_to(std::int64_t t) {
    while (t_ < t) {
      t_ = std::min(t, t_ + 250'000);
      pump();
    }
  }

  // What the master receives: scripted while the input lasts, then the drives' frames.
  hal::RxResult receive(co::Frame& f) override {
    if (script_.n == 0) return bus().endpoint(0).receive(f);
    const std::uint8_t op = script_.u8();
    switch (op % 4) {
      case 0:
        return bus().endpoint(0).receive(f);
      case 1: {  // the drives' frame is lost
        co::Frame lost{};
        bus().endpoint(0).receive(lost);
        return bus().endpoint(0).receive(f);
      }
      case 2:
        return hal::RxResult::Empty;
      default:
        forge(op >> 2, f);
        return hal::RxResult::Frame;
    }
  }
  hal::TxResult send(const co::Frame& f) override {
    check_rpdo(f);
    return bus().endpoint(0).send(f);
  }
  hal::TransportCounters counters() const override { return bus_->endpoint(0).counters(); }

  hal::InprocBus& bus() { return *bus_; }
  std::array<std::int32_t, hal::kAxes> commanded{};  ///< the cycle's targets in counts
  bool quick_stopped = false;
  bool arc_asked = false;  ///< the cycle has asked the power source for gas and arc
  static constexpr std::uint8_t kSource = 10;  ///< the power source's node id

 private:
  void pump() {
    co::Frame f{};
    while (bus().endpoint(1).receive(f) == hal::RxResult::Frame) drives_.on_frame(f, t_);
    drives_.tick(t_);
    while (drives_.pop_due(t_, f)) bus().endpoint(1).send(f);
  }

  // A frame of the input's making: kind picks what it imitates, the input gives the rest.
  void forge(std::uint8_t kind, co::Frame& f) {
    static constexpr std::uint32_t kBase[] = {0x580, 0x180, 0x080, 0x700, 0x000, 0x280};
    f = co::Frame{};
    const std::uint8_t node = script_.u8();
    if (kind < 6 * 8) {
      f.can_id = kBase[kind % 6] + (node & 0x7F);
    } else {  // any identifier, flags (extended, remote, error) included
      f.can_id = static_cast<std::uint32_t>(node) | (std::uint32_t{script_.u8()} << 8) |
                 (std::uint32_t{script_.u8()} << 24);
    }
    f.len = script_.u8() % 16;  // a long DLC too: what a careless driver might hand up
    for (std::uint8_t& b : f.data) b = script_.u8();
  }

  // Never beyond limits: a target is the cycle's own or a hold inside the software limits.
  void check_rpdo(const co::Frame& f) {
    if (f.can_id == co::rpdo1_cob_id(kSource)) {
      if (f.len != co::kPowerSourcePdoBytes) std::abort();
      if (!arc_asked && (f.data[0] != 0 || f.data[1] != 0 || f.data[2] != 0)) std::abort();
      return;
    }
    if (f.can_id < 0x201 || f.can_id > 0x27F || f.len < 6) return;
    const int axis = static_cast<int>(f.can_id - 0x201);
    if (axis >= static_cast<int>(hal::kAxes)) return;
    const auto a = static_cast<std::size_t>(axis);
    const std::uint16_t cw = co::get_u16(f.data);
    const auto target = static_cast<std::int32_t>(co::get_u32(f.data + 2));
    if (quick_stopped && cw != co::controlword::kQuickStop) std::abort();
    const co::DriveSetup& d = cfg_.drives[a];
    const bool inside = target >= d.min_position_counts && target <= d.max_position_counts;
    if (!inside && target != commanded[a]) std::abort();
  }

  Script& script_;
  const co::MasterConfig& cfg_;
  std::unique_ptr<hal::InprocBus> bus_;
  puma_drives::DriveSet drives_;
  std::int64_t t_ = 1'000'000'000;
};

co::MasterConfig master_config(const arcsym::cell::Cell& cell) {
  co::MasterConfig mc;
  for (std::size_t i = 0; i < hal::kAxes; ++i) {
    mc.joints[i] = cell.drives[i].encoder;
    mc.node_ids[i] = cell.drives[i].node_id;
    mc.drives[i] = cell.drives[i].setup;
  }
  mc.bring_up_timeout_ns = 2'000'000'000;  // simulated time; keeps a hopeless input short
  mc.power_source_node = Rig::kSource;
  return mc;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const arcsym::cell::Cell cell = arcsym::cell::puma560_cell();
  static const co::MasterConfig mc = master_config(cell);
  puma_drives::EmulatorConfig ec;
  for (std::size_t i = 0; i < hal::kAxes; ++i) ec.initial_rad[i] = cell.home(static_cast<int>(i));
  ec.power_source.node_id = Rig::kSource;
  Script script{data, size};
  auto rig = std::make_unique<Rig>(script, mc, ec);
  auto master = std::make_unique<co::CanopenMaster>(*rig, *rig, mc);

  const hal::BusStatus up = master->bring_up();
  hal::CycleFeedback fb{};
  if (up != hal::BusStatus::Ok) {
    if (master->failure()[0] == '\0' && up != hal::BusStatus::Fault) std::abort();
    if (master->cycle({}, fb) != hal::BusStatus::NotReady) std::abort();
    return 0;
  }
  // The cycle: hold the home pose, then a small sweep, all inside the limits.
  hal::JointVector q{};
  for (int k = 0; k < 100; ++k) {
    if (k == 20) {  // the arc from here on, as a weld's start asks for it
      rig->arc_asked = true;
      master->set_arc({true, true, false, 8.0});
    }
    for (std::size_t i = 0; i < hal::kAxes; ++i) {
      q[i] = cell.home(static_cast<int>(i)) + 1e-3 * std::min(k, 50);
      rig->commanded[i] = hal::joint_to_counts(mc.joints[i], q[i]).counts;
    }
    rig->advance_to(rig->now_ns() + mc.cycle_ns);
    master->cycle(q, fb);
  }
  master->quick_stop();
  rig->quick_stopped = true;
  for (int k = 0; k < 10; ++k) {
    rig->advance_to(rig->now_ns() + mc.cycle_ns);
    master->cycle(q, fb);
  }
  hal::FaultEvent e{};
  int faults = 0;
  while (master->next_fault(e))
    if (++faults > 32) std::abort();
  return 0;
}
