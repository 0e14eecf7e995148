// The emulated drive on its own: it validates what it receives and supervises the motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "arcsym/hal/canopen/codec.hpp"
#include "puma_drives/drive_node.hpp"
#include "puma_drives/drive_set.hpp"

namespace co = arcsym::hal::canopen;
using puma_drives::DriveNode;

namespace {

struct Drive {
  Drive() : node(2, puma_drives::AxisLimits{}, 1000) {
    node.power_on(t, out);
    out.clear();
  }
  void feed(const co::Frame& f) { node.on_frame(f, t, out); }
  co::Sdo sdo(co::Sdo req) {
    out.clear();
    req.node = 2;
    feed(co::encode_sdo_request(req));
    co::Sdo r{};
    EXPECT_EQ(out.size(), 1u);
    if (!out.empty()) {
      EXPECT_EQ(co::decode_sdo_response(out.back(), r), co::DecodeStatus::Ok);
    }
    return r;
  }
  std::uint32_t write(std::uint16_t index, std::uint8_t sub, std::uint32_t v, std::uint8_t size) {
    const co::Sdo r = sdo({co::SdoKind::DownloadRequest, 0, index, sub, v, size});
    return r.kind == co::SdoKind::Abort ? r.data : 0;
  }
  // Configure for CSP, start, walk to Operation Enabled via RPDO + SYNC.
  void enable() {
    ASSERT_EQ(write(0x6060, 0, 8, 1), 0u);
    feed(co::encode_nmt(co::NmtCommand::Start, 0));
    for (std::uint16_t cw : {0x06, 0x07, 0x0F}) step(cw, node.position());
    ASSERT_EQ(node.state(), co::Cia402State::OperationEnabled);
  }
  void step(std::uint16_t cw, std::int32_t target) {
    t += 4'000'000;
    feed(co::encode_rpdo1({2, cw, target}));
    feed(co::encode_sync());
  }
  std::vector<co::Emcy> emcys() const {
    std::vector<co::Emcy> v;
    for (const auto& f : out) {
      co::Emcy e{};
      if (co::decode_emcy(f, e) == co::DecodeStatus::Ok) v.push_back(e);
    }
    return v;
  }
  std::int64_t t = 0;
  std::vector<co::Frame> out;
  DriveNode node;
};

}  // namespace

TEST(DriveNode, BootsIntoPreOperationalWithBootUpMessage) {
  DriveNode n(5, {}, 0);
  std::vector<co::Frame> out;
  n.power_on(0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].can_id, 0x705u);
  EXPECT_EQ(out[0].data[0], 0x00);
  EXPECT_EQ(n.nmt(), co::NmtState::PreOperational);
  EXPECT_EQ(n.state(), co::Cia402State::SwitchOnDisabled);
}

TEST(DriveNode, SdoServerAnswersAndAborts) {
  Drive d;
  co::Sdo r = d.sdo({co::SdoKind::UploadRequest, 0, 0x1000, 0, 0, 0});
  EXPECT_EQ(r.kind, co::SdoKind::UploadResponse);
  EXPECT_EQ(r.data, 0x00020192u);
  r = d.sdo({co::SdoKind::UploadRequest, 0, 0x1018, 4, 0, 0});
  EXPECT_EQ(r.data, 2u);                                            // serial number = node id
  EXPECT_EQ(d.write(0x6060, 0, 3, 1), co::sdo_abort::kValueRange);  // only CSP
  EXPECT_EQ(d.write(0x6041, 0, 0, 2), co::sdo_abort::kReadOnly);
  EXPECT_EQ(d.write(0x2000, 0, 0, 2), co::sdo_abort::kNoObject);
  EXPECT_EQ(d.write(0x1017, 0, 20, 4), co::sdo_abort::kLengthMismatch);
  EXPECT_EQ(d.write(0x1017, 1, 20, 2), co::sdo_abort::kNoSubindex);
  EXPECT_EQ(d.write(0x60C2, 2, static_cast<std::uint8_t>(-1), 1), co::sdo_abort::kValueRange);
  EXPECT_EQ(d.write(0x1017, 0, 20, 2), 0u);
  EXPECT_EQ(d.node.heartbeat_ms(), 20);
  // Segmented download initiate (e = 0): not supported, aborted rather than ignored.
  co::Frame seg = co::make_frame(0x602, 8);
  seg.data[0] = 0x21;
  d.out.clear();
  d.feed(seg);
  ASSERT_EQ(d.out.size(), 1u);
  co::Sdo a{};
  ASSERT_EQ(co::decode_sdo_response(d.out[0], a), co::DecodeStatus::Ok);
  EXPECT_EQ(a.kind, co::SdoKind::Abort);
  EXPECT_EQ(a.data, co::sdo_abort::kBadCommand);
}

TEST(DriveNode, IgnoresMalformedFrames) {
  Drive d;
  d.enable();
  d.out.clear();
  co::Frame short_sdo = co::make_frame(0x602, 7);
  short_sdo.data[0] = 0x40;
  d.feed(short_sdo);
  co::Frame short_rpdo = co::make_frame(0x202, 5);
  d.feed(short_rpdo);
  co::Frame rtr = co::encode_rpdo1({2, 0x00, 0});
  rtr.can_id |= CAN_RTR_FLAG;
  d.feed(rtr);
  co::Frame other_node = co::encode_rpdo1({3, 0x00, 0});
  d.feed(other_node);
  EXPECT_TRUE(d.out.empty());
  EXPECT_EQ(d.node.counters().malformed, 2u);
  d.feed(co::encode_sync());
  EXPECT_EQ(d.node.state(), co::Cia402State::OperationEnabled);  // nothing above disabled it
}

TEST(DriveNode, RefusesToEnableOutsideCsp) {
  Drive d;
  d.feed(co::encode_nmt(co::NmtCommand::Start, 2));
  for (std::uint16_t cw : {0x06, 0x07, 0x0F}) d.step(cw, 1000);
  EXPECT_EQ(d.node.state(), co::Cia402State::SwitchedOn);
}

TEST(DriveNode, PdosOnlyWhenOperational) {
  Drive d;
  ASSERT_EQ(d.write(0x6060, 0, 8, 1), 0u);
  d.out.clear();
  d.step(0x06, 1000);  // pre-operational: RPDO ignored, no TPDO on SYNC
  EXPECT_TRUE(d.out.empty());
  EXPECT_EQ(d.node.state(), co::Cia402State::SwitchOnDisabled);
}

TEST(DriveNode, FollowsWithinLimitsAndFaultsOnJump) {
  Drive d;
  d.enable();
  std::int32_t t = d.node.position();
  for (int k = 1; k <= 50; ++k) {
    // Ramp up by 40 counts per step per step (2.5 M counts/s^2, limit 3 M) to 400 counts per
    // step (100'000 counts/s, limit 300'000): the drive lands on every target exactly.
    t += std::min(40 * k, 400);
    d.step(0x0F, t);
    ASSERT_EQ(d.node.position(), t);
  }
  d.out.clear();
  d.step(0x0F, t + 5000);  // 1.25 M counts/s in one step
  const auto e = d.emcys();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].node, 2);
  EXPECT_EQ(e[0].error_code, co::emcy_code::kTargetJump);
  EXPECT_EQ(e[0].error_register, co::error_register::kGeneric | co::error_register::kManufacturer);
  EXPECT_EQ(d.node.position(), t);
  d.step(0x0F, t);
  EXPECT_EQ(d.node.state(), co::Cia402State::Fault);
  // Fault reset on the rising edge of bit 7, announced by EMCY 0x0000.
  d.out.clear();
  d.step(0x80, t);
  EXPECT_EQ(d.node.state(), co::Cia402State::SwitchOnDisabled);
  ASSERT_EQ(d.emcys().size(), 1u);
  EXPECT_EQ(d.emcys()[0].error_code, 0x0000);
}

TEST(DriveNode, FollowingErrorWhenTheTargetRunsAway) {
  Drive d;
  ASSERT_EQ(d.write(0x6065, 0, 500, 4), 0u);
  d.enable();
  std::int32_t t = d.node.position();
  bool faulted = false;
  for (int k = 0; k < 200 && !faulted; ++k) {
    t += 1300;  // 325'000 counts/s: 8 % over the velocity limit, below the jump limit
    d.out.clear();
    d.step(0x0F, t);
    for (const auto& e : d.emcys()) faulted = e.error_code == co::emcy_code::kFollowingError;
  }
  EXPECT_TRUE(faulted);
  EXPECT_NE(d.node.statusword() & co::statusword::kFollowingError, 0);
}

TEST(DriveNode, PositionLimit) {
  puma_drives::AxisLimits l;
  l.max_position = 1200;
  DriveNode n(2, l, 1000);
  std::vector<co::Frame> out;
  n.power_on(0, out);
  n.on_frame(co::encode_sdo_request({co::SdoKind::DownloadRequest, 2, 0x6060, 0, 8, 1}), 0, out);
  n.on_frame(co::encode_nmt(co::NmtCommand::Start, 2), 0, out);
  std::int32_t t = 1000;
  for (std::uint16_t cw : {0x06, 0x07, 0x0F, 0x0F, 0x0F}) {
    n.on_frame(co::encode_rpdo1({2, cw, t}), 0, out);
    n.on_frame(co::encode_sync(), 0, out);
    if (n.state() == co::Cia402State::OperationEnabled) t += 150;
  }
  EXPECT_EQ(n.last_emcy(), co::emcy_code::kReferenceLimit);
  EXPECT_LE(n.position(), 1200);
}

TEST(DriveNode, HeartbeatAtTheConfiguredPeriod) {
  Drive d;
  ASSERT_EQ(d.write(0x1017, 0, 20, 2), 0u);
  d.out.clear();
  int beats = 0;
  for (int ms = 1; ms <= 200; ++ms) {
    d.t = ms * 1'000'000;
    d.node.on_tick(d.t, d.out);
  }
  for (const auto& f : d.out) beats += f.can_id == 0x702u && f.data[0] == 0x7F;
  EXPECT_EQ(beats, 10);
}

TEST(DriveSet, SilencedNodeDoesNotHoldTheNextDeadline) {
  // Regression: the socket loop sleeps until next_deadline_ns(); a silenced node's heartbeat
  // deadline stopped moving and made the emulator spin at real-time priority.
  puma_drives::DriveSet set({});
  std::int64_t t = 0;
  set.power_on(t);
  co::Frame f{};
  for (std::uint8_t id = 1; id <= 6; ++id)
    set.on_frame(co::encode_sdo_request({co::SdoKind::DownloadRequest, id, 0x1017, 0, 50, 2}), t);
  while (set.pop_due(t, f)) {
  }
  ASSERT_EQ(set.command("silence 3", t).rfind("ok", 0), 0u);
  for (int k = 0; k < 20; ++k) {
    t = set.next_deadline_ns();
    ASSERT_LT(t, INT64_MAX);
    set.tick(t);
    while (set.pop_due(t, f)) EXPECT_NE(f.can_id, 0x703u);
    EXPECT_GT(set.next_deadline_ns(), t) << "deadline did not advance at step " << k;
  }
  EXPECT_GE(t, 19 * 50'000'000);  // time moved on, one 50 ms heartbeat per step
}
