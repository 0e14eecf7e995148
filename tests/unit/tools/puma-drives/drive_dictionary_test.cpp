// The emulated drive's object dictionary through its SDO server, and the behaviour the
// dictionary's objects decide: PDO mappings, transmission types, heartbeat consumer,
// quick-stop option, software limits, SYNC identifier.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "arcsym/hal/canopen/codec.hpp"
#include "arcsym/hal/canopen/pdo.hpp"
#include "puma_drives/drive_node.hpp"

namespace co = arcsym::hal::canopen;
namespace ab = co::sdo_abort;
using puma_drives::DriveNode;

namespace {

constexpr std::int64_t kPeriod = 4'000'000;

struct Drive {
  explicit Drive(const co::DriveSetup& s = {}, puma_drives::AxisLimits l = {})
      : node(2, l, 1000, s) {
    node.power_on(t, out);
    out.clear();
  }
  void feed(const co::Frame& f) { node.on_frame(f, t, out); }
  co::Frame sdo_frame(const co::Frame& req) {
    out.clear();
    feed(req);
    EXPECT_EQ(out.size(), 1u);
    return out.empty() ? co::Frame{} : out.back();
  }
  co::Sdo sdo(co::Sdo req) {
    req.node = 2;
    co::Sdo r{};
    EXPECT_EQ(co::decode_sdo_response(sdo_frame(co::encode_sdo_request(req)), r),
              co::DecodeStatus::Ok);
    return r;
  }
  std::uint32_t write(std::uint16_t index, std::uint8_t sub, std::uint32_t v, std::uint8_t size) {
    const co::Sdo r = sdo({co::SdoKind::DownloadRequest, 0, index, sub, v, size});
    return r.kind == co::SdoKind::Abort ? r.data : 0;
  }
  std::uint32_t read_abort(std::uint16_t index, std::uint8_t sub) {
    const co::Sdo r = sdo({co::SdoKind::UploadRequest, 0, index, sub, 0, 0});
    return r.kind == co::SdoKind::Abort ? r.data : 0;
  }
  // Rewrites a PDO's mapping the CiA 301 way; returns the first abort code, 0 when all passed.
  std::uint32_t remap(std::uint16_t comm, std::uint16_t map, std::uint32_t cob,
                      const std::vector<std::uint32_t>& entries) {
    std::uint32_t a = write(comm, 1, 0x80000000u | cob, 4);
    if (!a) a = write(map, 0, 0, 1);
    for (std::size_t k = 0; k < entries.size() && !a; ++k)
      a = write(map, static_cast<std::uint8_t>(k + 1), entries[k], 4);
    if (!a) a = write(map, 0, static_cast<std::uint32_t>(entries.size()), 1);
    if (!a) a = write(comm, 1, cob, 4);
    return a;
  }
  void enable() {
    ASSERT_EQ(write(0x6060, 0, 8, 1), 0u);
    feed(co::encode_nmt(co::NmtCommand::Start, 0));
    for (std::uint16_t cw : {0x06, 0x07, 0x0F}) step(cw, node.position());
    ASSERT_EQ(node.state(), co::Cia402State::OperationEnabled);
  }
  void tick_to(std::int64_t t_end) {
    while (t < t_end) {
      t += 1'000'000;
      node.on_tick(t, out);
    }
  }
  void step(std::uint16_t cw, std::int32_t target) {
    t += kPeriod;
    node.on_tick(t, out);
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
  std::vector<co::Frame> tpdos() const {
    std::vector<co::Frame> v;
    for (const auto& f : out)
      if ((f.can_id & 0x780) == 0x180) v.push_back(f);
    return v;
  }
  std::int64_t t = 0;
  std::vector<co::Frame> out;
  DriveNode node;
};

// Accelerates the drive to a steady 200 counts per step (50'000 counts/s).
std::int32_t get_moving(Drive& d) {
  std::int32_t x = d.node.position();
  for (int k = 1; k <= 20; ++k) {
    x += std::min(20 * k, 200);
    d.step(0x0F, x);
  }
  return x;
}

}  // namespace

TEST(DriveDictionary, DeviceNameBySegmentedUpload) {
  Drive d;
  co::Sdo r = d.sdo({co::SdoKind::UploadRequest, 0, 0x1008, 0, 0, 0});
  ASSERT_EQ(r.kind, co::SdoKind::UploadSegmentedResponse);
  const std::string want = puma_drives::kDeviceName;
  EXPECT_EQ(r.data, want.size());
  std::string got;
  bool toggle = false;
  for (int k = 0; k < 20; ++k) {
    co::SdoSegment s{};
    ASSERT_EQ(co::decode_sdo_upload_segment_response(
                  d.sdo_frame(co::encode_sdo_upload_segment_request(2, toggle)), s),
              co::DecodeStatus::Ok);
    EXPECT_EQ(s.toggle, toggle);
    got.append(reinterpret_cast<const char*>(s.data), s.len);
    toggle = !toggle;
    if (s.last) break;
  }
  EXPECT_EQ(got, want);
  // A segment request with nothing in progress, or with the wrong toggle, is aborted.
  co::Sdo a{};
  ASSERT_EQ(
      co::decode_sdo_response(d.sdo_frame(co::encode_sdo_upload_segment_request(2, false)), a),
      co::DecodeStatus::Ok);
  EXPECT_EQ(a.kind, co::SdoKind::Abort);
  EXPECT_EQ(a.data, ab::kBadCommand);
  d.sdo({co::SdoKind::UploadRequest, 0, 0x1008, 0, 0, 0});
  ASSERT_EQ(co::decode_sdo_response(d.sdo_frame(co::encode_sdo_upload_segment_request(2, true)), a),
            co::DecodeStatus::Ok);
  EXPECT_EQ(a.data, ab::kToggle);
}

TEST(DriveDictionary, AbortCodes) {
  Drive d;
  EXPECT_EQ(d.read_abort(0x2000, 0), ab::kNoObject);
  EXPECT_EQ(d.read_abort(0x1018, 5), ab::kNoSubindex);
  EXPECT_EQ(d.read_abort(0x1017, 1), ab::kNoSubindex);
  EXPECT_EQ(d.write(0x1000, 0, 0, 4), ab::kReadOnly);
  EXPECT_EQ(d.write(0x1008, 0, 0, 4), ab::kReadOnly);  // const
  EXPECT_EQ(d.write(0x1018, 0, 5, 1), ab::kReadOnly);
  EXPECT_EQ(d.write(0x6065, 0, 5, 2), ab::kLengthMismatch);
  EXPECT_EQ(d.write(0x605A, 0, 3, 2), ab::kValueRange);  // current limit: not implemented
  EXPECT_EQ(d.write(0x60C2, 2, static_cast<std::uint8_t>(-7), 1), ab::kValueRange);
  EXPECT_EQ(d.write(0x6085, 0, 0, 4), ab::kValueRange);
  EXPECT_EQ(d.write(0x1400, 2, 252, 1), ab::kValueRange);         // RTR-only: not for an RPDO
  EXPECT_EQ(d.write(0x1005, 0, 0x40000080, 4), ab::kValueRange);  // this drive makes no SYNC
  EXPECT_EQ(d.write(0x605A, 0, 2, 2), 0u);
  EXPECT_EQ(d.node.od().get(0x605A, 0), 2u);
}

TEST(DriveDictionary, MappingRules) {
  Drive d;
  // The PDO exists (COB-ID bit 31 clear): its mapping cannot change.
  EXPECT_EQ(d.write(0x1600, 1, 0x607A0020, 4), ab::kDeviceState);
  EXPECT_EQ(d.write(0x1600, 0, 0, 1), ab::kDeviceState);
  // Nor its identifier while it exists.
  EXPECT_EQ(d.write(0x1400, 1, 0x203, 4), ab::kValueRange);
  ASSERT_EQ(d.write(0x1400, 1, 0x80000202, 4), 0u);
  // Entries change only with sub-index 0 at zero.
  EXPECT_EQ(d.write(0x1600, 1, 0x607A0020, 4), ab::kDeviceState);
  ASSERT_EQ(d.write(0x1600, 0, 0, 1), 0u);
  EXPECT_EQ(d.write(0x1600, 1, 0x60410010, 4), ab::kNotMappable);  // statusword: read-only
  EXPECT_EQ(d.write(0x1600, 1, 0x607A0010, 4), ab::kNotMappable);  // 16 bits of a 32-bit object
  EXPECT_EQ(d.write(0x1600, 1, 0x605A0010, 4), ab::kNotMappable);  // not PDO-mappable
  EXPECT_EQ(d.write(0x1600, 1, 0x20000020, 4), ab::kNotMappable);  // no such object
  EXPECT_EQ(d.write(0x1A00, 1, 0x60410010, 4), ab::kDeviceState);  // the TPDO still exists
  for (std::uint8_t k = 1; k <= 3; ++k) ASSERT_EQ(d.write(0x1600, k, 0x607A0020, 4), 0u);
  EXPECT_EQ(d.write(0x1600, 0, 3, 1), ab::kPdoLength);  // 96 bits
  EXPECT_EQ(d.write(0x1600, 0, 9, 1), ab::kValueRange);
  EXPECT_EQ(d.write(0x1600, 0, 2, 1), 0u);
  EXPECT_EQ(d.write(0x1400, 1, 0x202, 4), 0u);
}

TEST(DriveDictionary, TheMappingDecidesHowPdosAreDecodedAndEncoded) {
  Drive d;
  // RPDO1: target, then controlword. TPDO1: position, mode display, statusword (7 bytes).
  ASSERT_EQ(d.remap(0x1400, 0x1600, 0x202, {0x607A0020, 0x60400010}), 0u);
  ASSERT_EQ(d.remap(0x1800, 0x1A00, 0x182, {0x60640020, 0x60610008, 0x60410010}), 0u);
  ASSERT_EQ(d.write(0x6060, 0, 8, 1), 0u);
  d.feed(co::encode_nmt(co::NmtCommand::Start, 2));
  co::DriveSetup s;
  s.rpdo1.entries[0] = {co::kTargetPosition, 0, 32};
  s.rpdo1.entries[1] = {co::kControlword, 0, 16};
  s.rpdo1.count = 2;
  s.tpdo1.entries[0] = {co::kPositionActual, 0, 32};
  s.tpdo1.entries[1] = {0x6061, 0, 8};
  s.tpdo1.entries[2] = {co::kStatusword, 0, 16};
  s.tpdo1.count = 3;
  co::Cia402Pdos p;
  const char* why = "";
  ASSERT_TRUE(co::cia402_pdos(s, p, why)) << why;
  for (std::uint16_t cw : {0x06, 0x07, 0x0F}) {
    d.t += kPeriod;
    d.out.clear();
    d.feed(co::encode_cia402_rpdo(p, 2, cw, 1000));
    d.feed(co::encode_sync());
  }
  EXPECT_EQ(d.node.state(), co::Cia402State::OperationEnabled);
  const auto t = d.tpdos();
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].len, 7);
  std::uint16_t sw = 0;
  std::int32_t pos = 0;
  ASSERT_EQ(co::decode_cia402_tpdo(p, t[0], 2, sw, pos), co::DecodeStatus::Ok);
  EXPECT_EQ(pos, 1000);
  EXPECT_EQ(co::decode_statusword(sw), co::Cia402State::OperationEnabled);
  EXPECT_EQ(t[0].data[4], 8);  // the mode display between them
  // The predefined layout (controlword first) is now read the other way round: what the
  // drive takes for its controlword is the high half of the target, 0x0000: disable voltage.
  d.t += kPeriod;
  d.feed(co::encode_rpdo1({2, 0x0F, 1000}));
  d.feed(co::encode_sync());
  EXPECT_EQ(d.node.state(), co::Cia402State::SwitchOnDisabled);
  EXPECT_EQ(d.node.od().get(0x6040, 0), 0u);
  EXPECT_EQ(d.node.od().get(0x607A, 0), 0x03E8000Fu);
}

TEST(DriveDictionary, SynchronousRpdoTakesEffectAtTheNextSync) {
  Drive d;
  ASSERT_EQ(d.write(0x6060, 0, 8, 1), 0u);
  d.feed(co::encode_nmt(co::NmtCommand::Start, 2));
  // Factory type 0xFF: the controlword acts on arrival.
  d.feed(co::encode_rpdo1({2, 0x06, 1000}));
  EXPECT_EQ(d.node.state(), co::Cia402State::ReadyToSwitchOn);
  ASSERT_EQ(d.write(0x1400, 2, 1, 1), 0u);
  d.feed(co::encode_rpdo1({2, 0x07, 1000}));
  EXPECT_EQ(d.node.state(), co::Cia402State::ReadyToSwitchOn);
  d.feed(co::encode_sync());
  EXPECT_EQ(d.node.state(), co::Cia402State::SwitchedOn);
}

TEST(DriveDictionary, TpdoTransmissionTypeAndValidity) {
  Drive d;
  d.enable();
  ASSERT_EQ(d.write(0x1800, 2, 2, 1), 0u);  // every second SYNC
  d.out.clear();
  for (int k = 0; k < 6; ++k) d.step(0x0F, d.node.position());
  EXPECT_EQ(d.tpdos().size(), 3u);
  ASSERT_EQ(d.write(0x1800, 1, 0x80000182, 4), 0u);  // destroyed: none at all
  d.out.clear();
  for (int k = 0; k < 4; ++k) d.step(0x0F, d.node.position());
  EXPECT_TRUE(d.tpdos().empty());
  ASSERT_EQ(d.write(0x1800, 2, 0xFF, 1), 0u);  // event-driven: when the data changes
  ASSERT_EQ(d.write(0x1800, 1, 0x182, 4), 0u);
  d.out.clear();
  for (int k = 0; k < 4; ++k) d.step(0x0F, d.node.position());
  EXPECT_EQ(d.tpdos().size(), 1u);  // the first one; nothing changed after it
}

TEST(DriveDictionary, SilentMasterFaultsTheDriveOnTheQuickStopRamp) {
  Drive d;
  ASSERT_EQ(d.write(0x1016, 1, (0x7Fu << 16) | 50, 4), 0u);
  d.enable();
  // No heartbeat heard yet: the consumer has not started, however long it is quiet.
  d.tick_to(d.t + 200'000'000);
  EXPECT_EQ(d.node.counters().heartbeat_events, 0u);
  EXPECT_EQ(d.node.state(), co::Cia402State::OperationEnabled);
  const std::int32_t x = get_moving(d);
  d.feed(co::encode_heartbeat(0x7F, co::NmtState::Operational));
  const std::int64_t last = d.t;
  d.out.clear();
  // The master goes quiet: no SYNC, no RPDO, no heartbeat. Another node's heartbeat does not
  // count for it.
  d.feed(co::encode_heartbeat(0x05, co::NmtState::Operational));
  d.tick_to(last + 50'000'000);
  EXPECT_TRUE(d.emcys().empty());
  d.tick_to(last + 52'000'000);
  ASSERT_EQ(d.emcys().size(), 1u);
  EXPECT_EQ(d.emcys()[0].error_code, co::emcy_code::kHeartbeatError);
  EXPECT_EQ(d.emcys()[0].error_register,
            co::error_register::kGeneric | co::error_register::kCommunication);
  EXPECT_EQ(d.node.state(), co::Cia402State::FaultReactionActive);
  // It brakes on the 0x6085 ramp (6 M counts/s^2 from 50 k counts/s: ~8.3 ms, ~208 counts)
  // rather than at once, and then sits in Fault.
  d.tick_to(d.t + 20'000'000);
  EXPECT_EQ(d.node.state(), co::Cia402State::Fault);
  EXPECT_GT(d.node.position(), x + 150);
  EXPECT_LT(d.node.position(), x + 260);
  EXPECT_EQ(d.node.counters().heartbeat_events, 1u);
}

TEST(DriveDictionary, QuickStopOptionCode) {
  auto stop_with = [](std::int16_t option, std::int32_t& travel) {
    Drive d;
    EXPECT_EQ(d.write(0x605A, 0, static_cast<std::uint16_t>(option), 2), 0u);
    EXPECT_EQ(d.write(0x6084, 0, 1'000'000, 4), 0u);  // slow-down ramp, gentler than 0x6085
    d.enable();
    const std::int32_t x = get_moving(d);
    for (int k = 0; k < 40; ++k) d.step(0x02, x);
    travel = d.node.position() - x;
    return d.node.state();
  };
  std::int32_t travel = 0;
  EXPECT_EQ(stop_with(6, travel), co::Cia402State::QuickStopActive);
  const std::int32_t quick = travel;
  EXPECT_EQ(stop_with(2, travel), co::Cia402State::SwitchOnDisabled);
  EXPECT_EQ(travel, quick);
  EXPECT_EQ(stop_with(5, travel), co::Cia402State::QuickStopActive);
  EXPECT_GT(travel, 4 * quick);  // 1 M vs 6 M counts/s^2
  EXPECT_EQ(stop_with(0, travel), co::Cia402State::SwitchOnDisabled);
  EXPECT_EQ(travel, 0);
}

TEST(DriveDictionary, SoftwareLimitsAndSyncIdentifierComeFromTheDictionary) {
  Drive d;
  d.enable();
  ASSERT_EQ(d.write(0x607D, 2, 1100, 4), 0u);
  d.out.clear();
  d.step(0x0F, 1050);
  EXPECT_TRUE(d.emcys().empty());
  d.step(0x0F, 1150);
  ASSERT_EQ(d.emcys().size(), 1u);
  EXPECT_EQ(d.emcys()[0].error_code, co::emcy_code::kReferenceLimit);

  Drive e;
  e.enable();
  ASSERT_EQ(e.write(0x1005, 0, 0x90, 4), 0u);
  e.out.clear();
  e.feed(co::encode_sync());  // 0x080 is no longer SYNC for this drive
  EXPECT_TRUE(e.tpdos().empty());
  e.feed(co::make_frame(0x90, 0));
  EXPECT_EQ(e.tpdos().size(), 1u);
}

TEST(DriveDictionary, FactoryValuesFromTheDriveSetupAndResetRestoresThem) {
  co::DriveSetup s;
  s.rpdo1.entries[0] = {co::kTargetPosition, 0, 32};
  s.rpdo1.entries[1] = {co::kControlword, 0, 16};
  s.vendor_id = 0x1234;
  s.following_error_window = 777;
  s.min_position_counts = -10;
  s.max_position_counts = 10'000;
  Drive d(s);
  EXPECT_EQ(d.node.od().get(0x1600, 1), 0x607A0020u);
  EXPECT_EQ(d.node.od().get(0x1018, 1), 0x1234u);
  EXPECT_EQ(d.node.od().get(0x1018, 2), puma_drives::kProductCode);
  EXPECT_EQ(d.node.od().get(0x6065, 0), 777u);
  EXPECT_EQ(d.node.od().get_signed(0x607D, 1), -10);
  ASSERT_EQ(d.remap(0x1400, 0x1600, 0x202, {0x60400010, 0x607A0020}), 0u);
  ASSERT_EQ(d.write(0x1017, 0, 20, 2), 0u);
  EXPECT_EQ(d.node.od().get(0x1600, 1), 0x60400010u);
  d.feed(co::encode_nmt(co::NmtCommand::ResetNode, 2));
  EXPECT_EQ(d.node.od().get(0x1600, 1), 0x607A0020u);
  EXPECT_EQ(d.node.od().get(0x1017, 0), 0u);
  EXPECT_EQ(d.node.position(), 1000);  // the absolute encoder keeps its position
  EXPECT_EQ(d.node.od().get_signed(0x6064, 0), 1000);
}
