// The CANopen master against the puma-drives node logic over the in-process bus.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "emulated_bus.hpp"

namespace hal = arcsym::hal;
namespace co = arcsym::hal::canopen;
using hal::test::EmulatedBus;

namespace {

constexpr std::int64_t kCycle = 4'000'000;

puma_drives::EmulatorConfig puma_at(const hal::JointVector& q) {
  puma_drives::EmulatorConfig c;
  c.initial_rad = q;
  return c;
}

struct Rig {
  explicit Rig(const puma_drives::EmulatorConfig& ec = {}, co::MasterConfig mc = {})
      : emu(ec), master(emu.master_port(), emu, mc) {}
  // One control period: time passes (drives run), then the master's cycle.
  hal::BusStatus cycle(const hal::JointVector& q) {
    emu.advance(kCycle);
    return master.cycle(q, fb);
  }
  EmulatedBus emu;
  co::CanopenMaster master;
  hal::CycleFeedback fb{};
};

hal::JointVector positions(const hal::CycleFeedback& fb) {
  hal::JointVector q{};
  for (std::size_t i = 0; i < hal::kAxes; ++i) q[i] = fb.axes[i].position_rad;
  return q;
}

}  // namespace

TEST(MasterEmulator, BringUpReachesOperationEnabledInCsp) {
  const hal::JointVector q0 = {0.1, -0.8, 3.5, 0.5, 0.6, 1.8};
  Rig r(puma_at(q0));
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  const auto enc = hal::puma560_encoders();
  for (std::size_t i = 0; i < hal::kAxes; ++i) {
    const auto& a = r.master.feedback().axes[i];
    EXPECT_EQ(a.state, co::Cia402State::OperationEnabled) << "axis " << i;
    EXPECT_EQ(a.position_counts, hal::joint_to_counts(enc[i], q0[i]).counts) << "axis " << i;
    const puma_drives::DriveNode* d = r.emu.drives().node(static_cast<std::uint8_t>(i + 1));
    EXPECT_EQ(d->state(), co::Cia402State::OperationEnabled);
    EXPECT_EQ(d->mode(), 8);
    EXPECT_EQ(d->heartbeat_ms(), 20);
    EXPECT_DOUBLE_EQ(d->period_s(), 0.004);
    EXPECT_EQ(d->nmt(), co::NmtState::Operational);
  }
  hal::FaultEvent e{};
  EXPECT_FALSE(r.master.next_fault(e));
  // Enabling did not move anything.
  for (int k = 0; k < 10; ++k)
    ASSERT_EQ(r.cycle(positions(r.master.feedback())), hal::BusStatus::Ok);
  for (std::size_t i = 0; i < hal::kAxes; ++i)
    EXPECT_EQ(r.fb.axes[i].position_counts, hal::joint_to_counts(enc[i], q0[i]).counts);
}

TEST(MasterEmulator, FollowsTrajectoryToWithinOneCount) {
  Rig r;
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  // Smooth joint-space move: each joint travels d_i with a cosine profile over 2 s.
  const hal::JointVector d = {0.8, -0.5, 1.2, -1.5, 1.0, 2.0};
  const int n = 500;
  hal::JointVector q{};
  std::int32_t worst_lag = 0;
  for (int k = 1; k <= n + 50; ++k) {
    const double s = k >= n ? 1.0 : 0.5 * (1.0 - std::cos(std::numbers::pi * k / n));
    for (std::size_t i = 0; i < hal::kAxes; ++i) q[i] = d[i] * s;
    ASSERT_EQ(r.cycle(q), hal::BusStatus::Ok) << "cycle " << k;
    for (std::size_t i = 0; i < hal::kAxes; ++i) {
      // The TPDOs answering bring-up's last SYNC were consumed by bring-up itself.
      if (k > 1) {
        ASSERT_TRUE(r.fb.axes[i].fresh) << "cycle " << k;
      }
      // Feedback is one cycle behind: what the drive reached on the previous SYNC.
      worst_lag =
          std::max(worst_lag, std::abs(r.fb.axes[i].target_counts - r.fb.axes[i].position_counts));
    }
  }
  ASSERT_EQ(r.cycle(q), hal::BusStatus::Ok);
  const auto enc = hal::puma560_encoders();
  for (std::size_t i = 0; i < hal::kAxes; ++i) {
    const std::int32_t commanded = hal::joint_to_counts(enc[i], d[i]).counts;
    EXPECT_LE(std::abs(r.fb.axes[i].position_counts - commanded), 1) << "axis " << i;
    EXPECT_NEAR(r.fb.axes[i].position_rad, d[i], 1.0 / hal::counts_per_radian(enc[i]));
  }
  EXPECT_GT(worst_lag, 100);  // the motion really moved the drives each cycle
  const hal::BusCounters c = r.master.counters();
  EXPECT_EQ(c.frames_unsent, 0u);
  EXPECT_EQ(c.tpdo_missing, 0u);
  EXPECT_EQ(c.heartbeat_losses, 0u);
}

TEST(MasterEmulator, SilentNodeReportedWithinHeartbeatTimeAndOthersQuickStopped) {
  co::MasterConfig mc;  // producer 20 ms, consumer 60 ms
  Rig r({}, mc);
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  hal::JointVector q{};
  for (int k = 0; k < 100; ++k) ASSERT_EQ(r.cycle(q), hal::BusStatus::Ok);
  ASSERT_EQ(r.emu.command("silence 3").rfind("ok", 0), 0u);
  const std::int64_t t0 = r.emu.now_ns();
  hal::FaultEvent e{};
  std::int64_t detected = -1;
  for (int k = 0; k < 100 && detected < 0; ++k) {
    q[0] += 1e-4;  // keep the others moving so that the quick stop is visible
    r.cycle(q);
    while (r.master.next_fault(e))
      if (e.kind == hal::FaultKind::HeartbeatLost) detected = e.time_ns;
  }
  ASSERT_GE(detected, 0) << "loss never reported";
  EXPECT_EQ(e.node, 3);
  EXPECT_EQ(e.axis, 2);
  // Within the consumer time (plus the one cycle at which the master looks).
  EXPECT_LE(detected - t0, std::int64_t{mc.consumer_heartbeat_ms} * 1'000'000 + kCycle);
  // Not a false alarm right away either: the last heartbeat was at most 20 ms before t0.
  EXPECT_GE(detected - t0,
            std::int64_t{mc.consumer_heartbeat_ms - mc.producer_heartbeat_ms} * 1'000'000);
  EXPECT_TRUE(r.fb.axes[2].lost);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r.cycle(q), hal::BusStatus::Fault);
  for (std::uint8_t id : {1, 2, 4, 5, 6}) {
    EXPECT_EQ(r.emu.drives().node(id)->state(), co::Cia402State::QuickStopActive) << int(id);
    EXPECT_EQ(r.fb.axes[id - 1u].state, co::Cia402State::QuickStopActive) << int(id);
  }
  EXPECT_EQ(r.master.counters().heartbeat_losses, 1u);
}

TEST(MasterEmulator, EmcyDecodedToNodeAndCode) {
  Rig r;
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  hal::JointVector q{};
  for (int k = 0; k < 10; ++k) ASSERT_EQ(r.cycle(q), hal::BusStatus::Ok);
  ASSERT_EQ(r.emu.command("fault 4 0x2310").rfind("ok", 0), 0u);
  EXPECT_EQ(r.cycle(q), hal::BusStatus::Fault);
  hal::FaultEvent e{};
  ASSERT_TRUE(r.master.next_fault(e));
  EXPECT_EQ(e.kind, hal::FaultKind::Emcy);
  EXPECT_EQ(e.node, 4);
  EXPECT_EQ(e.axis, 3);
  EXPECT_EQ(e.emcy_code, 0x2310);
  EXPECT_EQ(e.error_register, co::error_register::kGeneric | co::error_register::kCurrent);
  EXPECT_FALSE(r.master.next_fault(e));  // one fault, reported once
  r.cycle(q);
  r.cycle(q);
  EXPECT_EQ(r.fb.axes[3].state, co::Cia402State::Fault);
  EXPECT_EQ(r.emu.drives().node(1)->state(), co::Cia402State::QuickStopActive);
}

TEST(MasterEmulator, TargetJumpMakesTheDriveFault) {
  Rig r;
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  hal::JointVector q{};
  ASSERT_EQ(r.cycle(q), hal::BusStatus::Ok);
  q[5] = 0.5;  // 0.5 rad in one 4 ms step: 125 rad/s, far beyond the drive's 5 rad/s
  r.cycle(q);
  r.cycle(q);
  hal::FaultEvent e{};
  ASSERT_TRUE(r.master.next_fault(e));
  EXPECT_EQ(e.node, 6);
  EXPECT_EQ(e.emcy_code, co::emcy_code::kTargetJump);
  EXPECT_EQ(r.emu.drives().node(6)->position(), 0);  // it refused to move
}

TEST(MasterEmulator, BringUpReportsAMissingDrive) {
  puma_drives::EmulatorConfig ec;
  ec.nodes = {1, 2, 3, 4, 6};  // node 5 absent
  co::MasterConfig mc;
  mc.sdo_timeout_ns = 20'000'000;
  Rig r(ec, mc);
  EXPECT_EQ(r.master.bring_up(), hal::BusStatus::Timeout);
  EXPECT_NE(std::string(r.master.failure()).find("node 5"), std::string::npos)
      << r.master.failure();
  hal::FaultEvent e{};
  ASSERT_TRUE(r.master.next_fault(e));
  EXPECT_EQ(e.kind, hal::FaultKind::SdoTimeout);
  EXPECT_EQ(e.node, 5);
  hal::CycleFeedback fb{};
  EXPECT_EQ(r.master.cycle({}, fb), hal::BusStatus::NotReady);
}

TEST(MasterEmulator, SubsetOfAxesAndDropsCounted) {
  puma_drives::EmulatorConfig ec;
  ec.nodes = {1, 2};
  co::MasterConfig mc;
  mc.axis_mask = 0x03;
  Rig r(ec, mc);
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  r.emu.master_port().refuse_next_sends(2);  // a full socket queue, twice
  hal::JointVector q{};
  EXPECT_EQ(r.cycle(q), hal::BusStatus::Ok);
  EXPECT_EQ(r.master.counters().frames_unsent, 2u);
  EXPECT_EQ(r.master.counters().frames_sent > 0, true);
}

TEST(MasterEmulator, DrainIsBoundedUnderAFlood) {
  Rig r;
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  hal::JointVector q{};
  for (int k = 0; k < 5; ++k) {
    // 200 frames of a foreign low-priority id arrive each cycle (no kernel filter in-process).
    for (int j = 0; j < 200; ++j) r.emu.drive_port().send(co::make_frame(0x7F0 - 0x70, 8));
    r.cycle(q);
  }
  const hal::BusCounters c = r.master.counters();
  EXPECT_GE(c.rx_drain_limit_hits, 1u);
  EXPECT_GE(c.rx_ignored, 5u * 64u - 200u);
}

TEST(MasterEmulator, RefusesABusLoadAboveTheLimit) {
  co::MasterConfig mc;
  mc.cycle_ns = 1'000'000;  // 1 ms on classical CAN at 1 Mbit/s: 182 %
  Rig r({}, mc);
  const std::uint64_t boot_frames = r.emu.bus().total_frames();  // the drives' boot-up messages
  EXPECT_EQ(r.master.bring_up(), hal::BusStatus::BusLoadTooHigh);
  EXPECT_NE(std::string(r.master.failure()).find("REFUSED"), std::string::npos)
      << r.master.failure();
  EXPECT_EQ(r.emu.bus().total_frames(), boot_frames);  // the master sent nothing
  mc.bus_kind = hal::BusKind::Vcan;                    // the same on vcan is reported, not refused
  Rig v({}, mc);
  EXPECT_EQ(v.master.bring_up(), hal::BusStatus::Ok) << v.master.failure();
}

TEST(MasterEmulator, CycleTrafficIsRpdoPerDriveThenSync) {
  Rig r;
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  r.emu.advance(kCycle);
  const std::uint64_t before = r.emu.bus().total_frames();
  ASSERT_EQ(r.master.cycle({}, r.fb), hal::BusStatus::Ok);
  // Six RPDO1, SYNC, and the master's own heartbeat (0x77F) after them when it is due.
  const std::uint64_t sent = r.emu.bus().total_frames() - before;
  ASSERT_TRUE(sent == 7u || (sent == 8u && r.emu.bus().log_at(before + 7).can_id == 0x77Fu));
  for (std::uint64_t k = 0; k < 6; ++k) EXPECT_EQ(r.emu.bus().log_at(before + k).can_id, 0x201 + k);
  EXPECT_EQ(r.emu.bus().log_at(before + 6).can_id, 0x080u);
  r.emu.advance(1'000'000);  // the drives answer the SYNC with six TPDO1
  int tpdos = 0;
  for (std::uint64_t k = before + sent; k < r.emu.bus().total_frames(); ++k)
    tpdos += (r.emu.bus().log_at(k).can_id & 0x780) == 0x180;
  EXPECT_EQ(tpdos, 6);
}

TEST(MasterEmulator, DriveLeavingOperationalIsAFault) {
  Rig r;
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  hal::JointVector q{};
  for (int k = 0; k < 5; ++k) ASSERT_EQ(r.cycle(q), hal::BusStatus::Ok);
  // Someone else on the bus stops node 2 (a third endpoint, e.g. a service tool).
  r.emu.bus().endpoint(2).send(co::encode_nmt(co::NmtCommand::Stop, 2));
  hal::FaultEvent e{};
  bool seen = false;
  for (int k = 0; k < 10 && !seen; ++k) {
    r.cycle(q);
    while (r.master.next_fault(e)) seen = seen || e.kind == hal::FaultKind::NmtState;
  }
  ASSERT_TRUE(seen);
  EXPECT_EQ(e.node, 2);
  EXPECT_EQ(e.detail, static_cast<std::uint32_t>(co::NmtState::Stopped));
  r.cycle(q);  // the quick stop sent in the detecting cycle reaches the drives
  EXPECT_EQ(r.emu.drives().node(1)->state(), co::Cia402State::QuickStopActive);
}

TEST(MasterEmulator, BringUpReadsIdentityAndDeviceName) {
  Rig r;
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  for (std::size_t i = 0; i < hal::kAxes; ++i) {
    EXPECT_STREQ(r.master.device_name(i), puma_drives::kDeviceName) << "axis " << i;
    const co::DriveIdentity& id = r.master.identity(i);
    EXPECT_EQ(id.device_type, puma_drives::kDeviceType);
    EXPECT_EQ(id.vendor_id, puma_drives::kVendorId);
    EXPECT_EQ(id.product_code, puma_drives::kProductCode);
    EXPECT_EQ(id.revision, puma_drives::kRevision);
    EXPECT_EQ(id.serial, i + 1);
    EXPECT_FALSE(id.name_truncated);
    // What bring-up wrote is what the drive now holds.
    const puma_drives::ObjectDictionary& od =
        r.emu.drives().node(static_cast<std::uint8_t>(i + 1))->od();
    EXPECT_EQ(od.get(0x1016, 1), (0x7Fu << 16) | 60u);
    EXPECT_EQ(od.get(0x1006, 0), 4000u);
    EXPECT_EQ(od.get(0x1400, 2), 1u);
    EXPECT_EQ(od.get(0x1800, 2), 1u);
    EXPECT_EQ(od.get(0x605A, 0), 6u);
    EXPECT_EQ(od.get(0x6061, 0), 8u);
  }
  EXPECT_STREQ(r.master.device_name(9), "");
}

TEST(MasterEmulator, BringUpRewritesADifferentFactoryMapping) {
  // Drives that leave the factory with another layout (target first; a TPDO that also carries
  // the error register): bring-up configures them rather than trusting their defaults.
  puma_drives::EmulatorConfig ec;
  for (auto& d : ec.drives) {
    d.rpdo1.entries[0] = {co::kTargetPosition, 0, 32};
    d.rpdo1.entries[1] = {co::kControlword, 0, 16};
    d.tpdo1.entries[2] = {0x1001, 0, 8};
    d.tpdo1.count = 3;
  }
  Rig r(ec);
  ASSERT_EQ(r.emu.drives().node(1)->od().get(0x1600, 1), 0x607A0020u);
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  EXPECT_EQ(r.emu.drives().node(1)->od().get(0x1600, 1), 0x60400010u);
  EXPECT_EQ(r.emu.drives().node(1)->od().get(0x1A00, 0), 2u);
  hal::JointVector q{};
  for (int k = 1; k <= 200; ++k) {
    q[1] = 0.3 * (1.0 - std::cos(std::numbers::pi * std::min(k, 150) / 150.0));
    ASSERT_EQ(r.cycle(q), hal::BusStatus::Ok) << "cycle " << k;
  }
  const auto enc = hal::puma560_encoders();
  EXPECT_LE(std::abs(r.fb.axes[1].position_counts - hal::joint_to_counts(enc[1], 0.6).counts), 1);
  EXPECT_EQ(r.master.counters().tpdo_missing, 0u);
}

namespace {
// Target first, then controlword; TPDO: position, mode display, statusword (7 bytes).
co::DriveSetup reordered_setup() {
  co::DriveSetup d;
  d.rpdo1.entries[0] = {co::kTargetPosition, 0, 32};
  d.rpdo1.entries[1] = {co::kControlword, 0, 16};
  d.tpdo1.entries[0] = {co::kPositionActual, 0, 32};
  d.tpdo1.entries[1] = {0x6061, 0, 8};
  d.tpdo1.entries[2] = {co::kStatusword, 0, 16};
  d.tpdo1.count = 3;
  return d;
}
}  // namespace

TEST(MasterEmulator, BothSidesFollowTheConfiguredMapping) {
  co::MasterConfig mc;
  for (auto& d : mc.drives) d = reordered_setup();
  Rig r({}, mc);
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  hal::JointVector q{};
  const std::uint64_t before = r.emu.bus().total_frames();
  for (int k = 1; k <= 200; ++k) {
    q[4] = -0.4 * (1.0 - std::cos(std::numbers::pi * std::min(k, 150) / 150.0));
    ASSERT_EQ(r.cycle(q), hal::BusStatus::Ok) << "cycle " << k;
  }
  const auto enc = hal::puma560_encoders();
  EXPECT_LE(std::abs(r.fb.axes[4].position_counts - hal::joint_to_counts(enc[4], -0.8).counts), 1);
  // On the wire: RPDO1 of node 5 has the controlword 0x000F in bytes 4..5; TPDO1 is 7 bytes.
  bool seen_rpdo = false, seen_tpdo = false;
  for (std::uint64_t k = before; k < r.emu.bus().total_frames(); ++k) {
    const co::Frame& f = r.emu.bus().log_at(k);
    if (f.can_id == 0x205) {
      seen_rpdo = true;
      ASSERT_EQ(f.len, 6);
      EXPECT_EQ(co::get_u16(&f.data[4]), 0x000F);
    }
    if (f.can_id == 0x185) {
      seen_tpdo = true;
      ASSERT_EQ(f.len, 7);
      EXPECT_EQ(f.data[4], 8);  // 0x6061: CSP
    }
  }
  EXPECT_TRUE(seen_rpdo && seen_tpdo);
}

TEST(MasterEmulator, AMappingChangedBehindTheMastersBackMakesThePairFail) {
  // Bring-up configured the predefined layout; then a service tool on the bus rewrites node
  // 4's RPDO1 mapping the other way round. The master still packs controlword first: the
  // drive decodes the controlword from the target's high half and no longer follows.
  Rig r;
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  hal::JointVector q{};
  for (int k = 0; k < 5; ++k) ASSERT_EQ(r.cycle(q), hal::BusStatus::Ok);
  hal::InprocEndpoint& tool = r.emu.bus().endpoint(2);
  co::Frame f{};
  while (tool.receive(f) == hal::RxResult::Frame) {  // what it overheard so far
  }
  const std::pair<std::uint16_t, std::uint8_t> obj[] = {{0x1400, 1}, {0x1600, 0}, {0x1600, 1},
                                                        {0x1600, 2}, {0x1600, 0}, {0x1400, 1}};
  const std::uint32_t val[] = {0x80000204, 0, 0x607A0020, 0x60400010, 2, 0x204};
  const std::uint8_t size[] = {4, 1, 4, 4, 1, 4};
  for (int k = 0; k < 6; ++k) {
    tool.send(co::encode_sdo_request(
        {co::SdoKind::DownloadRequest, 4, obj[k].first, obj[k].second, val[k], size[k]}));
    r.emu.advance(500'000);
  }
  int confirmed = 0;
  while (tool.receive(f) == hal::RxResult::Frame)
    confirmed += f.can_id == 0x584 && f.data[0] == 0x60;
  ASSERT_EQ(confirmed, 6);
  hal::FaultEvent e{};
  bool seen = false;
  for (int k = 0; k < 5 && !seen; ++k) {
    r.cycle(q);
    while (r.master.next_fault(e))
      seen = seen || (e.node == 4 && e.kind == hal::FaultKind::DriveFault);
  }
  ASSERT_TRUE(seen) << "the mismatch went unnoticed";
  EXPECT_NE(r.emu.drives().node(4)->state(), co::Cia402State::OperationEnabled);
  EXPECT_TRUE(r.fb.any_fault);
}

TEST(MasterEmulator, SdoAbortStopsBringUpNamingNodeObjectAndCode) {
  co::MasterConfig mc;
  mc.drives[2].quick_stop_option = 3;  // current limit: the emulated drive does not offer it
  Rig r({}, mc);
  EXPECT_EQ(r.master.bring_up(), hal::BusStatus::ConfigError);
  EXPECT_STREQ(r.master.failure(),
               "node 3: SDO download 0x605A:00 = 0x0003 aborted: 0x06090030 invalid value for "
               "parameter (value range exceeded)");
  hal::FaultEvent e{};
  ASSERT_TRUE(r.master.next_fault(e));
  EXPECT_EQ(e.kind, hal::FaultKind::SdoAbort);
  EXPECT_EQ(e.node, 3);
  EXPECT_EQ(e.detail, 0x06090030u);

  co::MasterConfig m2;
  m2.drives[0].rpdo1.entries[2] = {co::kStatusword, 0, 16};  // read-only: not into an RPDO
  m2.drives[0].rpdo1.count = 3;
  Rig r2({}, m2);
  EXPECT_EQ(r2.master.bring_up(), hal::BusStatus::ConfigError);
  EXPECT_STREQ(r2.master.failure(),
               "node 1: SDO download 0x1600:03 = 0x60410010 aborted: 0x06040041 object cannot be "
               "mapped to the PDO");
}

TEST(MasterEmulator, IdentityMismatchIsRefused) {
  co::MasterConfig mc;
  mc.drives[1].product_code = 0x560;  // right
  mc.drives[4].vendor_id = 0x1234;    // wrong
  Rig r({}, mc);
  EXPECT_EQ(r.master.bring_up(), hal::BusStatus::ConfigError);
  EXPECT_STREQ(r.master.failure(),
               "node 5: identity 0x1018:01 vendor id is 0x00000A5C, expected 0x00001234");
  puma_drives::EmulatorConfig ec;
  ec.drives[4].vendor_id = 0x1234;  // a drive of that vendor
  Rig ok(ec, mc);
  EXPECT_EQ(ok.master.bring_up(), hal::BusStatus::Ok) << ok.master.failure();
}

TEST(MasterEmulator, MasterHeartbeatAndASilentMaster) {
  Rig r;
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  hal::JointVector q{};
  const std::uint64_t before = r.emu.bus().total_frames();
  for (int k = 0; k < 250; ++k) ASSERT_EQ(r.cycle(q), hal::BusStatus::Ok);  // 1 s
  int beats = 0;
  for (std::uint64_t k = before; k < r.emu.bus().total_frames(); ++k) {
    const co::Frame& f = r.emu.bus().log_at(k);
    if (f.can_id == 0x77F) {
      ++beats;
      EXPECT_EQ(f.len, 1);
      EXPECT_EQ(f.data[0], 0x05);
    }
  }
  EXPECT_GE(beats, 49);
  EXPECT_LE(beats, 51);
  // The master stops (a hung controller): within the drives' consumer time (60 ms) after
  // its last heartbeat, which was at most 20 ms ago, each drive sends EMCY 0x8130 and faults
  // on its own.
  r.emu.advance(35'000'000);
  for (std::uint8_t id = 1; id <= 6; ++id)
    EXPECT_EQ(r.emu.drives().node(id)->state(), co::Cia402State::OperationEnabled);
  r.emu.advance(30'000'000);
  for (std::uint8_t id = 1; id <= 6; ++id) {
    EXPECT_EQ(r.emu.drives().node(id)->state(), co::Cia402State::Fault) << int(id);
    EXPECT_EQ(r.emu.drives().node(id)->last_emcy(), co::emcy_code::kHeartbeatError);
  }
  // When it comes back it hears why.
  EXPECT_EQ(r.cycle(q), hal::BusStatus::Fault);
  hal::FaultEvent e{};
  int emcys = 0;
  while (r.master.next_fault(e))
    if (e.kind == hal::FaultKind::Emcy && e.emcy_code == co::emcy_code::kHeartbeatError) ++emcys;
  EXPECT_EQ(emcys, 6);
}

// Found by the fuzz harness canopen_master: a TPDO claiming a position beyond the drive's
// software limits (0x7FFFFFFF) made the master hold the drive there, commanding it beyond its
// limits once it quick-stopped, and would have enabled a drive it then held out of range.
namespace {

co::MasterConfig limited_config() {
  co::MasterConfig mc;
  for (auto& d : mc.drives) {
    d.min_position_counts = -2'000'000;
    d.max_position_counts = 2'000'000;
  }
  return mc;
}

co::Frame impossible_tpdo(std::uint8_t node) {
  co::Frame f = co::make_frame(0x180u + node, 6);
  co::put_u16(f.data, 0x0237);  // operation enabled
  co::put_u32(f.data + 2, 0x7FFFFFFF);
  return f;
}

// The targets of the RPDOs of `node` sent since `from` (bus log index).
std::vector<std::int32_t> rpdo_targets(hal::InprocBus& bus, std::uint64_t from, std::uint8_t node) {
  std::vector<std::int32_t> t;
  for (std::uint64_t i = std::max(from, bus.first_logged()); i < bus.total_frames(); ++i) {
    const co::Frame& f = bus.log_at(static_cast<std::size_t>(i));
    if (f.can_id == 0x200u + node && f.len >= 6)
      t.push_back(static_cast<std::int32_t>(co::get_u32(f.data + 2)));
  }
  return t;
}

}  // namespace

TEST(MasterEmulator, QuickStopNeverHoldsADriveBeyondItsLimits) {
  Rig r({}, limited_config());
  ASSERT_EQ(r.master.bring_up(), hal::BusStatus::Ok) << r.master.failure();
  const hal::JointVector q = positions(r.master.feedback());
  ASSERT_EQ(r.cycle(q), hal::BusStatus::Ok);
  const std::uint64_t from = r.emu.bus().total_frames();
  r.emu.drive_port().send(impossible_tpdo(4));
  r.master.quick_stop();
  for (int k = 0; k < 5; ++k) r.cycle(q);
  const auto targets = rpdo_targets(r.emu.bus(), from, 4);
  ASSERT_FALSE(targets.empty());
  for (const std::int32_t t : targets) EXPECT_LE(t, 2'000'000);
}

TEST(MasterEmulator, DriveReportingAPositionBeyondItsLimitsIsNotEnabled) {
  Rig r({}, limited_config());
  ASSERT_EQ(r.master.begin_bring_up(), hal::BusStatus::NotReady);
  hal::BusStatus s = hal::BusStatus::NotReady;
  const std::uint64_t from = r.emu.bus().total_frames();
  for (int k = 0; k < 5000 && s == hal::BusStatus::NotReady; ++k) {
    // The forged TPDO arrives whenever the master polls, among the drive's own.
    r.emu.drive_port().send(impossible_tpdo(4));
    r.emu.advance(1'000'000);
    s = r.master.step_bring_up();
  }
  EXPECT_EQ(s, hal::BusStatus::Fault);
  EXPECT_NE(std::string(r.master.failure()).find("node 4: position 2147483647 counts is outside"),
            std::string::npos)
      << r.master.failure();
  for (const std::int32_t t : rpdo_targets(r.emu.bus(), from, 4)) EXPECT_LE(t, 2'000'000);
}
