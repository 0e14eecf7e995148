// The emulated welding power source (tools/puma-drives) in the DriveSet beside the drives: NMT,
// SDO server, process data at SYNC, arc physics, fault injection through DriveSet::command, the
// master's heartbeat. Frames in, frames out, explicit times; and, last, the CANopen master
// bringing it up and welding with it over the in-process bus.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "arcsym/hal/canopen/codec.hpp"
#include "arcsym/hal/canopen/power_source.hpp"
#include "emulated_bus.hpp"
#include "puma_drives/drive_set.hpp"
#include "puma_drives/power_source_node.hpp"

namespace hal = arcsym::hal;
namespace co = arcsym::hal::canopen;
namespace ab = co::sdo_abort;
using puma_drives::PowerSourceNode;

namespace {

constexpr std::uint8_t kNode = 10;
constexpr std::uint8_t kMaster = 0x7F;
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kPeriod = 4 * kMs;  // the cycle: one SYNC every 4 ms

constexpr std::uint8_t kGas = co::arc_out::kGas;
constexpr std::uint8_t kArcOn = co::arc_out::kArcOn;
constexpr std::uint8_t kInch = co::arc_out::kWireInch;
constexpr std::uint8_t kEstablished = co::arc_in::kEstablished;
constexpr std::uint8_t kReady = co::arc_in::kReady;
constexpr std::uint8_t kFault = co::arc_in::kFault;

constexpr co::PowerSourceOutputs kWeld{kGas | kArcOn, 800};  // gas, trigger, 8 m/min
constexpr co::PowerSourceOutputs kGasOnly{kGas, 800};

// Six drives (ids 1..6) and the power source at node 10, as puma-drives runs them.
struct Bench {
  explicit Bench(std::uint32_t ignition_ms = 120) : set(config(ignition_ms)) {
    set.power_on(t);
    boot = take();
  }
  static puma_drives::EmulatorConfig config(std::uint32_t ignition_ms) {
    puma_drives::EmulatorConfig c;
    c.power_source.node_id = kNode;
    c.power_source.ignition_ms = ignition_ms;
    return c;
  }
  PowerSourceNode& ps() { return *set.power_source(); }
  // Everything the emulator has to send now.
  std::vector<co::Frame> take() {
    std::vector<co::Frame> v;
    co::Frame f{};
    while (set.pop_due(t, f)) v.push_back(f);
    return v;
  }
  std::vector<co::Frame> feed(const co::Frame& f) {
    set.on_frame(f, t);
    return take();
  }
  // Time passes without a frame.
  std::vector<co::Frame> advance(std::int64_t dt) {
    t += dt;
    set.tick(t);
    return take();
  }
  std::string command(const std::string& c) {
    reply = set.command(c, t);
    return reply;
  }
  co::Sdo sdo(co::Sdo req) {
    req.node = kNode;
    const std::vector<co::Frame> out = feed(co::encode_sdo_request(req));
    co::Sdo r{};
    EXPECT_EQ(out.size(), 1u);
    if (!out.empty()) {
      EXPECT_EQ(out[0].can_id, 0x58Au);
      EXPECT_EQ(co::decode_sdo_response(out[0], r), co::DecodeStatus::Ok);
    }
    return r;
  }
  std::uint32_t write(std::uint16_t index, std::uint8_t sub, std::uint32_t v, std::uint8_t size) {
    const co::Sdo r = sdo({co::SdoKind::DownloadRequest, 0, index, sub, v, size});
    if (r.kind == co::SdoKind::Abort) return r.data;
    EXPECT_EQ(r.kind, co::SdoKind::DownloadResponse);
    return 0;
  }
  std::uint32_t read(std::uint16_t index, std::uint8_t sub) {
    const co::Sdo r = sdo({co::SdoKind::UploadRequest, 0, index, sub, 0, 0});
    EXPECT_EQ(r.kind, co::SdoKind::UploadResponse) << std::hex << index << ":" << int{sub};
    return r.data;
  }
  std::uint32_t read_abort(std::uint16_t index, std::uint8_t sub) {
    const co::Sdo r = sdo({co::SdoKind::UploadRequest, 0, index, sub, 0, 0});
    return r.kind == co::SdoKind::Abort ? r.data : 0;
  }
  void start() {
    EXPECT_TRUE(feed(co::encode_nmt(co::NmtCommand::Start, kNode)).empty());
    ASSERT_EQ(ps().nmt(), co::NmtState::Operational);
  }
  // One cycle, a period after the previous: the master's RPDO1 (when given), then SYNC. The
  // power source answers with exactly one frame, its TPDO1.
  co::PowerSourceInputs cycle(std::optional<co::PowerSourceOutputs> o = std::nullopt) {
    t += kPeriod;
    set.tick(t);
    EXPECT_TRUE(take().empty());
    if (o) {
      EXPECT_TRUE(feed(co::encode_power_source_rpdo(kNode, *o)).empty());
    }
    const std::vector<co::Frame> out = feed(co::encode_sync());
    co::PowerSourceInputs in{};
    EXPECT_EQ(out.size(), 1u);
    if (!out.empty()) {
      tpdo = out[0];
      EXPECT_EQ(co::decode_power_source_tpdo(out[0], kNode, in), co::DecodeStatus::Ok);
    }
    return in;
  }
  // Cycles with o until the arc is established; how many it took (0 if it never was).
  int cycles_to_establish(const co::PowerSourceOutputs& o, int limit) {
    for (int k = 0; k < limit; ++k)
      if (cycle(o).digital & kEstablished) return k;
    return 0;
  }

  std::int64_t t = 1'000'000'000;
  puma_drives::DriveSet set;
  std::vector<co::Frame> boot;
  co::Frame tpdo{};
  std::string reply;
};

std::vector<co::Emcy> emcys(const std::vector<co::Frame>& frames) {
  std::vector<co::Emcy> v;
  for (const co::Frame& f : frames) {
    co::Emcy e{};
    if (co::decode_emcy(f, e) == co::DecodeStatus::Ok) v.push_back(e);
  }
  return v;
}

void expect_frame(const co::Frame& f, std::uint32_t id, std::vector<std::uint8_t> bytes) {
  EXPECT_EQ(f.can_id, id);
  ASSERT_EQ(f.len, bytes.size()) << std::hex << f.can_id;
  for (std::size_t k = 0; k < bytes.size(); ++k)
    EXPECT_EQ(f.data[k], bytes[k]) << "byte " << k << " of 0x" << std::hex << f.can_id;
}

}  // namespace

TEST(PowerSourceNode, BootUpAfterPowerOnAndEveryReset) {
  Bench b;
  int boots = 0;
  for (const co::Frame& f : b.boot)
    if (f.can_id == 0x70Au) {
      ++boots;
      expect_frame(f, 0x70A, {0x00});
    }
  EXPECT_EQ(boots, 1);
  EXPECT_EQ(b.ps().nmt(), co::NmtState::PreOperational);
  ASSERT_EQ(b.write(0x1017, 0, 20, 2), 0u);
  b.start();
  std::vector<co::Frame> out = b.feed(co::encode_nmt(co::NmtCommand::ResetNode, kNode));
  ASSERT_EQ(out.size(), 1u);
  expect_frame(out[0], 0x70A, {0x00});
  EXPECT_EQ(b.ps().nmt(), co::NmtState::PreOperational);
  EXPECT_EQ(b.read(0x1017, 0), 0u);  // the communication objects are the factory's again
  // Stopped: no SDO answer, no TPDO; heartbeats say 0x04.
  ASSERT_EQ(b.write(0x1017, 0, 20, 2), 0u);
  b.start();
  EXPECT_TRUE(b.feed(co::encode_nmt(co::NmtCommand::Stop, kNode)).empty());
  EXPECT_EQ(b.ps().nmt(), co::NmtState::Stopped);
  EXPECT_TRUE(b.feed(co::encode_sync()).empty());
  EXPECT_TRUE(
      b.feed(co::encode_sdo_request({co::SdoKind::UploadRequest, kNode, 0x1000, 0, 0, 0})).empty());
  out = b.advance(20 * kMs);
  ASSERT_EQ(out.size(), 1u);
  expect_frame(out[0], 0x70A, {0x04});
  // Reset Communication (broadcast): boot-up again, Pre-operational.
  out = b.feed(co::encode_nmt(co::NmtCommand::ResetCommunication, 0));
  int ours = 0;
  for (const co::Frame& f : out)
    if ((f.can_id & 0x7F) == kNode) {
      ++ours;
      expect_frame(f, 0x70A, {0x00});
    }
  EXPECT_EQ(ours, 1);
  EXPECT_EQ(b.ps().nmt(), co::NmtState::PreOperational);
}

TEST(PowerSourceNode, SdoUploadOfTheDeviceType) {
  Bench b;
  const std::vector<co::Frame> out =
      b.feed(co::encode_sdo_request({co::SdoKind::UploadRequest, kNode, 0x1000, 0, 0, 0}));
  ASSERT_EQ(out.size(), 1u);
  // scs 2, expedited, size 4: 0x43; index 0x1000 sub 0; 0x000F0191 little-endian.
  expect_frame(out[0], 0x58A, {0x43, 0x00, 0x10, 0x00, 0x91, 0x01, 0x0F, 0x00});
  EXPECT_EQ(b.read(0x1000, 0), co::kPowerSourceDeviceType);
  EXPECT_EQ(b.read(0x1018, 1), puma_drives::kPowerSourceVendorId);
  EXPECT_EQ(b.read(0x1018, 2), puma_drives::kPowerSourceProductCode);
  EXPECT_EQ(b.read(0x1018, 4), std::uint32_t{kNode});  // serial number = node id
  EXPECT_EQ(b.read(0x1001, 0), 0u);
  EXPECT_EQ(b.read(0x1600, 1), 0x62000108u);  // the fixed mappings, readable
  EXPECT_EQ(b.read(0x1600, 2), 0x64110110u);
  EXPECT_EQ(b.read(0x1A00, 1), 0x60000108u);
  EXPECT_EQ(b.read(0x1A00, 2), 0x64010110u);
  EXPECT_EQ(b.read_abort(0x2000, 0), ab::kNoObject);
  EXPECT_EQ(b.read_abort(0x6000, 2), ab::kNoSubindex);
  EXPECT_EQ(b.write(0x1000, 0, 0, 4), ab::kReadOnly);
  EXPECT_EQ(b.write(0x1600, 1, 0x62000108u, 4), ab::kReadOnly);
  EXPECT_EQ(b.write(0x6000, 1, 1, 1), ab::kReadOnly);
  EXPECT_EQ(b.write(0x6401, 1, 1, 2), ab::kReadOnly);
  EXPECT_EQ(b.write(0x1017, 0, 20, 4), ab::kLengthMismatch);
  EXPECT_EQ(b.write(0x6200, 1, 0x08, 1), ab::kValueRange);         // bit 3 is no output
  EXPECT_EQ(b.write(0x6411, 1, 3001, 2), ab::kValueRange);         // above 30 m/min
  EXPECT_EQ(b.write(0x6411, 1, 0xFFFF, 2), ab::kValueRange);       // -1
  EXPECT_EQ(b.write(0x1005, 0, 0x40000080u, 4), ab::kValueRange);  // no SYNC producer
}

TEST(PowerSourceNode, DeviceNameBySegmentedUpload) {
  Bench b;
  std::vector<co::Frame> out =
      b.feed(co::encode_sdo_request({co::SdoKind::UploadRequest, kNode, 0x1008, 0, 0, 0}));
  ASSERT_EQ(out.size(), 1u);
  // scs 2, not expedited, size indicated (0x41); 19 bytes follow.
  expect_frame(out[0], 0x58A, {0x41, 0x08, 0x10, 0x00, 19, 0, 0, 0});
  std::string name;
  const std::uint8_t headers[] = {0x00, 0x10, 0x05};  // toggle 0, 1, 0; the last: n = 2, c = 1
  for (int k = 0; k < 3; ++k) {
    out = b.feed(co::encode_sdo_upload_segment_request(kNode, (k % 2) == 1));
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].can_id, 0x58Au);
    EXPECT_EQ(out[0].data[0], headers[k]) << "segment " << k;
    co::SdoSegment s{};
    ASSERT_EQ(co::decode_sdo_upload_segment_response(out[0], s), co::DecodeStatus::Ok);
    name.append(reinterpret_cast<const char*>(s.data), s.len);
    EXPECT_EQ(s.last, k == 2);
  }
  EXPECT_EQ(name, "arcsym power source");
  // The transfer is over: another segment request is a protocol error.
  out = b.feed(co::encode_sdo_upload_segment_request(kNode, true));
  ASSERT_EQ(out.size(), 1u);
  co::Sdo a{};
  ASSERT_EQ(co::decode_sdo_response(out[0], a), co::DecodeStatus::Ok);
  EXPECT_EQ(a.kind, co::SdoKind::Abort);
  EXPECT_EQ(a.data, ab::kBadCommand);
}

TEST(PowerSourceNode, OnlyTransmissionTypeOne) {
  Bench b;
  for (std::uint32_t type : {0u, 2u, 240u, 254u, 255u}) {
    EXPECT_EQ(b.write(0x1400, 2, type, 1), ab::kValueRange) << type;
    EXPECT_EQ(b.write(0x1800, 2, type, 1), ab::kValueRange) << type;
  }
  EXPECT_EQ(b.read(0x1400, 2), 1u);
  EXPECT_EQ(b.read(0x1800, 2), 1u);
  EXPECT_EQ(b.write(0x1400, 2, 1, 1), 0u);
  EXPECT_EQ(b.write(0x1800, 2, 1, 1), 0u);
}

TEST(PowerSourceNode, TpdoAfterEverySyncOnlyWhenOperational) {
  Bench b;
  // Pre-operational: the RPDO is ignored and SYNC answered by nothing.
  EXPECT_TRUE(b.feed(co::encode_power_source_rpdo(kNode, kWeld)).empty());
  EXPECT_TRUE(b.feed(co::encode_sync()).empty());
  b.start();
  const co::PowerSourceInputs in = b.cycle();
  expect_frame(b.tpdo, 0x18A, {kReady, 0x00, 0x00});
  EXPECT_EQ(in.digital, kReady);
  EXPECT_EQ(b.ps().outputs(), 0u);  // the pre-operational RPDO never took effect
  EXPECT_EQ(b.cycle().digital, kReady);
  EXPECT_EQ(b.ps().counters().tpdos, 2u);
  // TPDO1 destroyed (0x1800:1 bit 31): SYNC is answered by nothing.
  ASSERT_EQ(b.write(0x1800, 1, 0x8000018Au, 4), 0u);
  EXPECT_TRUE(b.feed(co::encode_sync()).empty());
}

TEST(PowerSourceNode, RpdoIsLatchedUntilTheNextSync) {
  Bench b;
  b.start();
  b.cycle();
  EXPECT_TRUE(b.feed(co::encode_power_source_rpdo(kNode, kWeld)).empty());
  EXPECT_EQ(b.ps().outputs(), 0u);  // not yet
  EXPECT_EQ(b.read(0x6200, 1), 0u);
  EXPECT_EQ(b.feed(co::encode_sync()).size(), 1u);
  EXPECT_EQ(b.ps().outputs(), kGas | kArcOn);
  EXPECT_EQ(b.read(0x6200, 1), std::uint32_t{kGas | kArcOn});
  EXPECT_EQ(b.read(0x6411, 1), 800u);
  // A frame of another length is no RPDO1 of this mapping: counted, not applied.
  co::Frame bad = co::encode_power_source_rpdo(kNode, {0, 0});
  bad.len = 2;
  EXPECT_TRUE(b.feed(bad).empty());
  EXPECT_EQ(b.feed(co::encode_sync()).size(), 1u);
  EXPECT_EQ(b.ps().outputs(), kGas | kArcOn);
  EXPECT_EQ(b.ps().counters().malformed, 1u);
}

TEST(PowerSourceNode, ArcEstablishedExactlyAfterTheIgnitionTime) {
  Bench b;
  b.start();
  // The SYNC that applies gas, trigger and 8 m/min starts the 120 ms: 30 periods of 4 ms.
  co::PowerSourceInputs in = b.cycle(kWeld);
  EXPECT_EQ(in.digital, kReady);
  for (int k = 1; k < 30; ++k) {
    in = b.cycle(kWeld);
    ASSERT_EQ(in.digital, kReady) << "established early, " << 4 * k << " ms after the trigger";
    ASSERT_EQ(in.current_a, 0);
  }
  // 120 ms: established, 30 A + 20 A * 8 = 190 A.
  in = b.cycle(kWeld);
  expect_frame(b.tpdo, 0x18A, {kEstablished | kReady, 190, 0});
  EXPECT_TRUE(b.ps().established());
  // The current follows the wire feed while the arc burns: 30 A + 20 A per m/min.
  in = b.cycle(co::PowerSourceOutputs{kGas | kArcOn, 1250});
  EXPECT_EQ(in.current_a, 280);
  expect_frame(b.tpdo, 0x18A, {kEstablished | kReady, 0x18, 0x01});  // 280 = 0x0118
  // 3.33 m/min: 96.6 A, to the nearest ampere.
  EXPECT_EQ(b.cycle(co::PowerSourceOutputs{kGas | kArcOn, 333}).current_a, 97);
  EXPECT_EQ(b.read(0x6401, 1), 97u);
  // Trigger released: out at this very SYNC, current 0.
  in = b.cycle(kGasOnly);
  expect_frame(b.tpdo, 0x18A, {kReady, 0, 0});
  EXPECT_FALSE(b.ps().established());
}

TEST(PowerSourceNode, IgnitionTimeIsConfigurable) {
  Bench b(50);
  b.start();
  b.cycle(kWeld);
  // 48 ms after the trigger: not yet; 52 ms: established.
  EXPECT_EQ(b.cycles_to_establish(kWeld, 100), 12);
}

TEST(PowerSourceNode, NeverIgnitesWithoutGasWireOrTrigger) {
  Bench b;
  b.start();
  for (const co::PowerSourceOutputs o :
       {co::PowerSourceOutputs{kArcOn, 800},        // no gas
        co::PowerSourceOutputs{kGas | kArcOn, 0},   // no wire
        co::PowerSourceOutputs{kGas | kInch, 800},  // wire inch, no trigger
        co::PowerSourceOutputs{kGas | kInch | kArcOn, 0}}) {
    for (int k = 0; k < 100; ++k) {
      const co::PowerSourceInputs in = b.cycle(o);
      ASSERT_EQ(in.digital, kReady) << "outputs 0x" << std::hex << int{o.digital};
      ASSERT_EQ(in.current_a, 0);
    }
    b.cycle(co::PowerSourceOutputs{0, 0});
  }
}

TEST(PowerSourceNode, NoIgniteKeepsTheArcFromStrikingUntilCleared) {
  Bench b;
  b.start();
  ASSERT_EQ(b.command("arc no-ignite").rfind("ok", 0), 0u) << b.reply;
  for (int k = 0; k < 200; ++k) ASSERT_EQ(b.cycle(kWeld).digital, kReady) << k;
  EXPECT_NE(b.command("status").find("injected no-ignite"), std::string::npos) << b.reply;
  ASSERT_EQ(b.command("arc clear").rfind("ok", 0), 0u) << b.reply;
  EXPECT_TRUE(b.take().empty());  // no fault was active: no EMCY
  // Cleared with the trigger held: the 120 ms count from the clear.
  EXPECT_EQ(b.cycles_to_establish(kWeld, 100), 29);
}

TEST(PowerSourceNode, LostArcStaysOutUntilTheTriggerIsCycled) {
  Bench b;
  b.start();
  EXPECT_EQ(b.command("arc lose").rfind("error:", 0), 0u) << "no arc burns yet";
  b.cycle(kWeld);
  ASSERT_EQ(b.cycles_to_establish(kWeld, 100), 29);
  ASSERT_EQ(b.command("arc lose").rfind("ok", 0), 0u) << b.reply;
  EXPECT_FALSE(b.ps().established());
  EXPECT_TRUE(b.take().empty());
  for (int k = 0; k < 100; ++k) {
    b.cycle(kWeld);
    ASSERT_EQ(b.tpdo.data[0], kReady) << "came back with the trigger held, cycle " << k;
    ASSERT_EQ(b.tpdo.data[1], 0);
  }
  b.cycle(kGasOnly);  // released
  b.cycle(kWeld);     // applied again: 120 ms from here
  EXPECT_EQ(b.cycles_to_establish(kWeld, 100), 29);
  EXPECT_EQ(b.ps().current_a(), 190);
}

TEST(PowerSourceNode, InjectedFaultSendsEmcyAndClearResetsIt) {
  Bench b;
  b.start();
  b.cycle(kWeld);
  ASSERT_EQ(b.cycles_to_establish(kWeld, 100), 29);
  EXPECT_EQ(b.command("arc fault 3110"), "ok arc fault 0x3110");
  std::vector<co::Frame> out = b.take();
  ASSERT_EQ(out.size(), 1u);
  // EMCY 0x3110, error register generic | voltage.
  expect_frame(out[0], 0x08A, {0x10, 0x31, 0x05, 0, 0, 0, 0, 0});
  EXPECT_FALSE(b.ps().established());
  for (int k = 0; k < 100; ++k) {
    b.cycle(kWeld);
    ASSERT_EQ(b.tpdo.data[0], kFault) << "arc out, not ready, fault; cycle " << k;
    ASSERT_EQ(b.tpdo.data[1], 0);
  }
  EXPECT_EQ(b.read(0x1001, 0), 0x05u);
  EXPECT_EQ(b.read(0x6000, 1), std::uint32_t{kFault});
  EXPECT_NE(b.command("status").find("injected fault 0x3110"), std::string::npos) << b.reply;
  EXPECT_EQ(b.command("arc clear"), "ok arc cleared");
  out = b.take();
  ASSERT_EQ(out.size(), 1u);
  expect_frame(out[0], 0x08A, {0, 0, 0, 0, 0, 0, 0, 0});  // error reset
  EXPECT_EQ(b.read(0x1001, 0), 0u);
  EXPECT_EQ(b.cycle(kWeld).digital, kReady);
  EXPECT_EQ(b.cycles_to_establish(kWeld, 100), 28);  // 120 ms from the clear
}

TEST(PowerSourceNode, ArcCommandsAreChecked) {
  Bench b;
  EXPECT_EQ(b.command("arc fault 0").rfind("error:", 0), 0u);
  EXPECT_EQ(b.command("arc fault 10000").rfind("error:", 0), 0u);
  EXPECT_EQ(b.command("arc fault xyz").rfind("error:", 0), 0u);
  EXPECT_EQ(b.command("arc fault 0x8130"), "ok arc fault 0x8130");
  EXPECT_EQ(emcys(b.take()).size(), 1u);
  EXPECT_EQ(b.command("arc spark").rfind("error: unknown arc command", 0), 0u) << b.reply;
  EXPECT_EQ(b.command("arc").rfind("error:", 0), 0u);
  EXPECT_EQ(b.command("fault 10 0x3110").rfind("error:", 0), 0u) << "drives only";
  // The power source can be silenced like a drive.
  ASSERT_EQ(b.command("silence 10").rfind("ok", 0), 0u) << b.reply;
  EXPECT_TRUE(b.feed(co::encode_nmt(co::NmtCommand::ResetNode, kNode)).empty());
  ASSERT_EQ(b.command("resume 10").rfind("ok", 0), 0u) << b.reply;
  EXPECT_EQ(b.feed(co::encode_nmt(co::NmtCommand::ResetNode, kNode)).size(), 2u);  // + EMCY

  puma_drives::DriveSet none({});
  const std::string r = none.command("arc clear", 0);
  EXPECT_EQ(r.rfind("error:", 0), 0u);
  EXPECT_NE(r.find("no power source"), std::string::npos) << r;
  EXPECT_EQ(none.command("status", 0).find("power-source"), std::string::npos);
}

TEST(PowerSourceNode, StatusShowsThePowerSource) {
  Bench b;
  b.start();
  b.cycle(kWeld);
  ASSERT_EQ(b.cycles_to_establish(kWeld, 100), 29);
  const std::string s = b.command("status");
  EXPECT_NE(s.find("\npower-source 10 nmt 0x05 outputs 0x03 (gas arc-on) wire-feed 8.00 m/min "
                   "arc established current 190 A inputs 0x03 emcy 0x0000 injected none"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("\nnode 6 "), std::string::npos) << "the drives are listed still";
}

TEST(PowerSourceNode, MasterHeartbeatLossTurnsEverythingOff) {
  Bench b;
  ASSERT_EQ(b.write(0x1016, 1, (std::uint32_t{kMaster} << 16) | 100, 4), 0u);
  b.start();
  for (int k = 0; k < 40; ++k) {
    if (k % 5 == 0) {  // every 20 ms
      EXPECT_TRUE(b.feed(co::encode_heartbeat(kMaster, co::NmtState::Operational)).empty());
    }
    b.cycle(kWeld);
  }
  ASSERT_TRUE(b.ps().established());
  ASSERT_TRUE(b.feed(co::encode_heartbeat(kMaster, co::NmtState::Operational)).empty());
  const std::int64_t heard = b.t;
  // The master falls silent (no heartbeat, no SYNC): 100 ms is still within the consumer time.
  for (int k = 0; k < 25; ++k) ASSERT_TRUE(b.advance(4 * kMs).empty()) << k;
  ASSERT_EQ(b.t - heard, 100 * kMs);
  EXPECT_TRUE(b.ps().established());
  const std::vector<co::Frame> out = b.advance(4 * kMs);
  ASSERT_EQ(out.size(), 1u);
  // EMCY 0x8130, error register generic | communication.
  expect_frame(out[0], 0x08A, {0x30, 0x81, 0x11, 0, 0, 0, 0, 0});
  EXPECT_EQ(b.ps().outputs(), 0u);  // gas closed, trigger off, wire stopped
  EXPECT_EQ(b.ps().wire_feed(), 0);
  EXPECT_FALSE(b.ps().established());
  EXPECT_EQ(b.read(0x6200, 1), 0u);
  EXPECT_EQ(b.read(0x6411, 1), 0u);
  EXPECT_EQ(b.read(0x1001, 0), 0x11u);
  // The event is signalled once.
  EXPECT_TRUE(b.advance(500 * kMs).empty());
  // A master that comes back finds the source faulted and its outputs held off.
  b.cycle(kWeld);
  expect_frame(b.tpdo, 0x18A, {kFault, 0, 0});
  EXPECT_EQ(b.ps().outputs(), 0u);
  // Reset Communication ends the fault.
  b.feed(co::encode_nmt(co::NmtCommand::ResetCommunication, kNode));
  b.start();
  EXPECT_EQ(b.cycle().digital, kReady);
}

TEST(PowerSourceNode, IgnoresFramesOfOtherNodes) {
  Bench b;
  ASSERT_EQ(b.write(0x1016, 1, (std::uint32_t{kMaster} << 16) | 100, 4), 0u);
  b.start();
  b.cycle();
  const puma_drives::NodeCounters before = b.ps().counters();
  std::vector<co::Frame> in = {
      co::encode_nmt(co::NmtCommand::Stop, 11),
      co::encode_nmt(co::NmtCommand::ResetNode, 11),
      co::encode_sdo_request({co::SdoKind::UploadRequest, 11, 0x1000, 0, 0, 0}),
      co::encode_sdo_request({co::SdoKind::DownloadRequest, 11, 0x6200, 1, 0x03, 1}),
      co::encode_power_source_rpdo(11, kWeld),
      co::encode_power_source_tpdo(11, {kEstablished, 190}),
      co::encode_heartbeat(11, co::NmtState::Operational),
      co::encode_heartbeat(9, co::NmtState::Operational),
  };
  co::Emcy e{};
  e.node = 11;
  e.error_code = 0x3110;
  in.push_back(co::encode_emcy(e));
  for (const co::Frame& f : in) EXPECT_TRUE(b.feed(f).empty()) << std::hex << f.can_id;
  EXPECT_EQ(b.ps().nmt(), co::NmtState::Operational);
  for (int k = 0; k < 50; ++k) {
    b.cycle();
    ASSERT_EQ(b.tpdo.data[0], kReady) << k;
  }
  EXPECT_EQ(b.ps().outputs(), 0u);
  // No heartbeat of the master was heard, so none was missed: no EMCY after 200 ms.
  EXPECT_EQ(b.ps().counters().heartbeat_events, 0u);
  EXPECT_EQ(b.ps().counters().sdo_requests, before.sdo_requests);
  EXPECT_EQ(b.ps().counters().rpdos, before.rpdos);
  EXPECT_EQ(b.ps().counters().malformed, before.malformed);
}

TEST(PowerSourceNode, StoppingTurnsTheOutputsOff) {
  Bench b;
  b.start();
  b.cycle(kWeld);
  ASSERT_EQ(b.cycles_to_establish(kWeld, 100), 29);
  EXPECT_TRUE(b.feed(co::encode_nmt(co::NmtCommand::EnterPreOperational, kNode)).empty());
  EXPECT_EQ(b.ps().outputs(), 0u);
  EXPECT_FALSE(b.ps().established());
  b.start();
  EXPECT_EQ(b.cycle().digital, kReady);
}

TEST(PowerSourceNode, RefusesANodeIdOfADrive) {
  puma_drives::EmulatorConfig c;
  EXPECT_EQ(puma_drives::power_source_problem(c), "");  // none
  c.power_source.node_id = 10;
  EXPECT_EQ(puma_drives::power_source_problem(c), "");
  c.power_source.node_id = 3;
  EXPECT_EQ(puma_drives::power_source_problem(c), "node 3 is the drive of joint 3");
  EXPECT_EQ(puma_drives::DriveSet(c).power_source(), nullptr);
  c.power_source.node_id = 128;
  EXPECT_EQ(puma_drives::power_source_problem(c), "node id 128 is outside 1..127");
  c.power_source.node_id = 10;
  c.power_source.ignition_ms = puma_drives::kMaxIgnitionMs + 1;
  EXPECT_NE(puma_drives::power_source_problem(c), "");
}

TEST(PowerSourceNode, TheMasterBringsItUpAndWeldsWithIt) {
  puma_drives::EmulatorConfig ec;
  ec.power_source.node_id = kNode;
  hal::test::EmulatedBus emu(ec);
  co::MasterConfig mc;
  mc.power_source_node = kNode;
  co::CanopenMaster master(emu.master_port(), emu, mc);
  ASSERT_EQ(master.bring_up(), hal::BusStatus::Ok) << master.failure();
  const PowerSourceNode& ps = *emu.drives().power_source();
  EXPECT_EQ(ps.nmt(), co::NmtState::Operational);
  EXPECT_EQ(ps.heartbeat_ms(), mc.producer_heartbeat_ms);
  EXPECT_EQ(ps.od().get(0x1016, 1),
            (std::uint32_t{mc.master_node_id} << 16) | mc.drive_consumer_heartbeat_ms);
  EXPECT_TRUE(master.feedback().arc.ready);
  hal::JointVector q{};
  for (std::size_t i = 0; i < hal::kAxes; ++i) q[i] = master.feedback().axes[i].position_rad;
  hal::CycleFeedback fb{};
  master.set_arc({true, true, false, 8.0});
  // Cycle j's RPDO1 and SYNC reach the source a pump step after they are sent; the SYNC 120 ms
  // after the first (j = 30) establishes the arc, and the master reads that TPDO1 in cycle 31.
  int first = -1;
  for (int k = 0; k < 60 && first < 0; ++k) {
    emu.advance(kPeriod);
    ASSERT_EQ(master.cycle(q, fb), hal::BusStatus::Ok) << k;
    if (fb.arc.established) first = k;
  }
  EXPECT_EQ(first, 31);
  EXPECT_DOUBLE_EQ(fb.arc.current_a, 190.0);
  // A fault of the source reaches the master as its EMCY and the fault bit.
  ASSERT_EQ(emu.command("arc fault 3110"), "ok arc fault 0x3110");
  for (int k = 0; k < 3; ++k) {
    emu.advance(kPeriod);
    master.cycle(q, fb);
  }
  EXPECT_TRUE(fb.arc.fault);
  EXPECT_FALSE(fb.arc.established);
  EXPECT_EQ(fb.arc.emcy_code, 0x3110);
  // The source's faults are the arc's: no drive fault is queued for them.
  hal::FaultEvent ev{};
  EXPECT_FALSE(master.next_fault(ev))
      << "a drive fault queued for the source: node " << int(ev.node);
  // Cleared at the source (its EMCY "error reset"), the fault bit drops and it is ready again.
  ASSERT_EQ(emu.command("arc clear"), "ok arc cleared");
  for (int k = 0; k < 3; ++k) {
    emu.advance(kPeriod);
    master.cycle(q, fb);
  }
  EXPECT_FALSE(fb.arc.fault);
  EXPECT_TRUE(fb.arc.ready);
  // The master goes silent: after the consumer time the source turns everything off.
  emu.advance(std::int64_t{mc.drive_consumer_heartbeat_ms + 30} * kMs);
  EXPECT_EQ(ps.outputs(), 0u);
  EXPECT_EQ(ps.last_emcy(), co::emcy_code::kHeartbeatError);
  EXPECT_TRUE(ps.heartbeat_lost());
}
