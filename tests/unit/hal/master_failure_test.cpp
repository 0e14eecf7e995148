// The CANopen master's failure paths against the emulated drives, each from what the wire (or
// the transport) really shows: a drive whose device type is not CiA 402, a bus-off error frame,
// an error frame that is not bus-off, and a transport that fails during bring-up and while
// cycling. A tap between the master and the bus rewrites or fails what passes through it.
#include <gtest/gtest.h>

#include "emulated_bus.hpp"

namespace hal = arcsym::hal;
namespace co = arcsym::hal::canopen;
using hal::test::EmulatedBus;

namespace {

constexpr std::int64_t kCycle = 4'000'000;

/// Passes frames through; can rewrite one node's answer to the device-type upload (0x1000:00),
/// and can fail every call as an interface that is gone would.
class Tap final : public hal::FrameTransport {
 public:
  explicit Tap(hal::FrameTransport& inner) : inner_(inner) {}
  hal::TxResult send(const co::Frame& f) override {
    return failed ? hal::TxResult::Error : inner_.send(f);
  }
  hal::RxResult receive(co::Frame& f) override {
    if (failed) return hal::RxResult::Error;
    const hal::RxResult r = inner_.receive(f);
    const bool device_type_answer = r == hal::RxResult::Frame && rewrite_node != 0 &&
                                    f.can_id == 0x580u + rewrite_node && f.data[0] == 0x43 &&
                                    co::get_u16(&f.data[1]) == 0x1000 && f.data[3] == 0;
    if (device_type_answer) {
      co::put_u32(&f.data[4], device_type);
      ++rewritten;
    }
    return r;
  }
  hal::TransportCounters counters() const override { return inner_.counters(); }

  bool failed = false;
  std::uint8_t rewrite_node = 0;
  std::uint32_t device_type = 0;
  int rewritten = 0;

 private:
  hal::FrameTransport& inner_;
};

struct Rig {
  Rig() : tap(emu.master_port()), master(tap, emu, co::MasterConfig{}) {}
  hal::BusStatus cycle() {
    emu.advance(kCycle);
    return master.cycle(hold, fb);
  }
  hal::BusStatus bring_up_and_hold() {
    const hal::BusStatus s = master.bring_up();
    if (s != hal::BusStatus::Ok) return s;
    master.cycle(hold, fb);
    for (std::size_t i = 0; i < hal::kAxes; ++i) hold[i] = fb.axes[i].position_rad;
    return s;
  }
  EmulatedBus emu;
  Tap tap;
  co::CanopenMaster master;
  hal::JointVector hold{};
  hal::CycleFeedback fb{};
};

TEST(MasterFailure, ADriveThatIsNotCia402IsRefusedNamingNodeAndProfile) {
  Rig r;
  r.tap.rewrite_node = 4;
  r.tap.device_type = 0x00020191;  // profile 401 (generic I/O)
  EXPECT_EQ(r.master.bring_up(), hal::BusStatus::ConfigError);
  EXPECT_EQ(r.tap.rewritten, 1);
  EXPECT_STREQ(r.master.failure(),
               "node 4: device type 0x1000:00 is 0x00020191: profile 401, not a CiA 402 drive");
  // Nothing was enabled: cycling is refused.
  EXPECT_EQ(r.master.cycle(r.hold, r.fb), hal::BusStatus::NotReady);
}

TEST(MasterFailure, ACia402DeviceTypeWithOtherHighBitsIsAccepted) {
  Rig r;
  r.tap.rewrite_node = 2;
  r.tap.device_type = 0x00FF0192;  // profile 402, vendor-specific type bits
  EXPECT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  EXPECT_EQ(r.tap.rewritten, 1);
  EXPECT_EQ(r.master.identity(1).device_type, 0x00FF0192u);
}

TEST(MasterFailure, BusOffIsABusFaultNamingNoDrive) {
  Rig r;
  ASSERT_EQ(r.bring_up_and_hold(), hal::BusStatus::Ok) << r.master.failure();
  ASSERT_EQ(r.cycle(), hal::BusStatus::Ok);
  hal::FaultEvent e{};
  ASSERT_FALSE(r.master.next_fault(e));
  co::Frame err{};
  err.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  err.len = CAN_ERR_DLC;
  ASSERT_EQ(r.emu.drive_port().send(err), hal::TxResult::Sent);
  r.cycle();
  ASSERT_TRUE(r.master.next_fault(e));
  EXPECT_EQ(e.kind, hal::FaultKind::BusError);
  EXPECT_EQ(e.node, 0);
  EXPECT_EQ(e.axis, 0xFF);
  EXPECT_EQ(e.detail, static_cast<std::uint32_t>(CAN_ERR_BUSOFF));
  EXPECT_EQ(r.master.counters().error_frames, 1u);
  EXPECT_FALSE(r.master.next_fault(e));  // one event for one frame
}

TEST(MasterFailure, AnErrorFrameThatIsNotBusOffIsCountedOnly) {
  Rig r;
  ASSERT_EQ(r.bring_up_and_hold(), hal::BusStatus::Ok) << r.master.failure();
  co::Frame err{};
  err.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;  // controller problem: error warning level
  err.len = CAN_ERR_DLC;
  err.data[1] = CAN_ERR_CRTL_RX_WARNING;
  ASSERT_EQ(r.emu.drive_port().send(err), hal::TxResult::Sent);
  EXPECT_EQ(r.cycle(), hal::BusStatus::Ok);
  hal::FaultEvent e{};
  EXPECT_FALSE(r.master.next_fault(e));
  EXPECT_EQ(r.master.counters().error_frames, 1u);
  EXPECT_FALSE(r.fb.any_fault);
}

TEST(MasterFailure, ATransportFailingDuringBringUpIsATransportError) {
  Rig r;
  r.tap.failed = true;
  EXPECT_EQ(r.master.bring_up(), hal::BusStatus::TransportError);
}

TEST(MasterFailure, ATransportFailingWhileCyclingIsATransportError) {
  Rig r;
  ASSERT_EQ(r.bring_up_and_hold(), hal::BusStatus::Ok) << r.master.failure();
  ASSERT_EQ(r.cycle(), hal::BusStatus::Ok);
  r.tap.failed = true;
  EXPECT_EQ(r.cycle(), hal::BusStatus::TransportError);
  EXPECT_EQ(r.cycle(), hal::BusStatus::TransportError);  // and stays failed
}

}  // namespace
