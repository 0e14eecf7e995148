#include "arcsym/hal/canopen/bring_up.hpp"

#include <cstdio>

#include "arcsym/hal/canopen/pdo.hpp"
#include "arcsym/hal/canopen/power_source.hpp"

namespace arcsym::hal::canopen {

bool interpolation_period(std::int64_t period_ns, std::uint8_t& value, std::int8_t& exponent) {
  std::int64_t unit = 1'000'000;  // 10^-3 s
  for (std::int8_t e = -3; e >= -6; --e, unit /= 10) {
    if (period_ns % unit == 0 && period_ns / unit >= 1 && period_ns / unit <= 255) {
      value = static_cast<std::uint8_t>(period_ns / unit);
      exponent = e;
      return true;
    }
  }
  return false;
}

namespace {

struct Builder {
  SdoScript& s;
  bool ok = true;
  void add(SdoOp op, std::uint16_t index, std::uint8_t sub, std::uint8_t size, std::uint32_t value,
           SdoCheck check = SdoCheck::None) {
    if (s.count >= SdoScript::kMaxSteps) {
      ok = false;
      return;
    }
    s.steps[s.count++] = {op, index, sub, size, value, check};
  }
  void read(std::uint16_t index, std::uint8_t sub, SdoCheck check) {
    add(SdoOp::Read, index, sub, 0, 0, check);
  }
  void write(std::uint16_t index, std::uint8_t sub, std::uint8_t size, std::uint32_t value) {
    add(SdoOp::Write, index, sub, size, value);
  }
  // CiA 301 7.5.2.35/36: destroy the PDO, clear its mapping, write the entries, set the count,
  // create the PDO again.
  void pdo(std::uint16_t comm, std::uint16_t map, std::uint32_t cob_id, std::uint8_t type,
           const PdoMapping& m) {
    if (m.count > PdoMapping::kMaxEntries) {
      ok = false;
      return;
    }
    write(comm, 1, 4, kPdoInvalid | cob_id);
    write(comm, 2, 1, type);
    write(map, 0, 1, 0);
    for (std::uint8_t i = 0; i < m.count; ++i)
      write(map, static_cast<std::uint8_t>(i + 1), 4, pdo_map_value(m.entries[i]));
    write(map, 0, 1, m.count);
    write(comm, 1, 4, cob_id);
  }
};

}  // namespace

namespace {

// The heartbeats and SYNC every node of the cell gets: its producer time, its consumer of the
// master's heartbeat, the SYNC consumer and the cycle period.
void add_heartbeats_and_sync(Builder& b, const MasterConfig& cfg) {
  b.write(0x1017, 0, 2, cfg.producer_heartbeat_ms);
  const std::uint32_t consumer =
      cfg.master_heartbeat_ms == 0
          ? 0u
          : (std::uint32_t{cfg.master_node_id} << 16) | cfg.drive_consumer_heartbeat_ms;
  b.write(0x1016, 1, 4, consumer);
  b.write(0x1005, 0, 4, kSyncCobId);
  b.write(0x1006, 0, 4, static_cast<std::uint32_t>(cfg.cycle_ns / 1000));
}

void add_identity(Builder& b, SdoCheck device_type) {
  b.read(0x1000, 0, device_type);
  b.read(0x1018, 1, SdoCheck::Vendor);
  b.read(0x1018, 2, SdoCheck::Product);
  b.read(0x1018, 3, SdoCheck::Revision);
  b.read(0x1018, 4, SdoCheck::Serial);
  b.add(SdoOp::ReadString, 0x1008, 0, 0, 0, SdoCheck::Name);
}

}  // namespace

bool build_power_source_script(const MasterConfig& cfg, SdoScript& out) {
  out = SdoScript{};
  if (cfg.power_source_node == 0) return false;
  Builder b{out};
  add_identity(b, SdoCheck::DeviceType401);
  b.write(0x1400, 2, 1, kRpdoTransmissionType);
  b.write(0x1800, 2, 1, kTpdoTransmissionType);
  add_heartbeats_and_sync(b, cfg);
  return b.ok;
}

bool build_bring_up_script(const MasterConfig& cfg, std::size_t axis, SdoScript& out) {
  out = SdoScript{};
  if (axis >= kAxes) return false;
  const DriveSetup& d = cfg.drives[axis];
  const std::uint8_t id = cfg.node_ids[axis];
  std::uint8_t iv = 0;
  std::int8_t ie = 0;
  if (!interpolation_period(cfg.cycle_ns, iv, ie)) return false;
  Builder b{out};
  add_identity(b, SdoCheck::DeviceType);
  b.pdo(0x1400, 0x1600, rpdo1_cob_id(id), kRpdoTransmissionType, d.rpdo1);
  b.pdo(0x1800, 0x1A00, tpdo1_cob_id(id), kTpdoTransmissionType, d.tpdo1);
  add_heartbeats_and_sync(b, cfg);
  b.write(0x6060, 0, 1, kModeCsp);
  b.read(0x6061, 0, SdoCheck::ModeCsp);
  b.write(0x60C2, 1, 1, iv);
  b.write(0x60C2, 2, 1, static_cast<std::uint8_t>(ie));
  if (d.min_position_counts < d.max_position_counts) {
    b.write(0x607D, 1, 4, static_cast<std::uint32_t>(d.min_position_counts));
    b.write(0x607D, 2, 4, static_cast<std::uint32_t>(d.max_position_counts));
  }
  b.write(0x605A, 0, 2, static_cast<std::uint16_t>(d.quick_stop_option));
  const std::uint32_t window =
      d.following_error_window != 0 ? d.following_error_window : cfg.following_error_window;
  if (window != 0) b.write(0x6065, 0, 4, window);
  return b.ok;
}

void describe_step(const SdoStep& s, char* out, std::size_t cap) {
  if (s.op == SdoOp::Write)
    std::snprintf(out, cap, "download 0x%04X:%02X = 0x%0*X", s.index, s.subindex, 2 * s.size,
                  s.value);
  else
    std::snprintf(out, cap, "upload 0x%04X:%02X", s.index, s.subindex);
}

void DriveBringUp::begin_power_source(const MasterConfig& cfg) {
  identity_ = DriveIdentity{};
  step_ = 0;
  started_ = false;
  node_ = cfg.power_source_node;
  setup_ = DriveSetup{};
  if (!build_power_source_script(cfg, script_)) script_.count = 0;
}

void DriveBringUp::begin(const MasterConfig& cfg, std::size_t axis) {
  identity_ = DriveIdentity{};
  step_ = 0;
  started_ = false;
  node_ = axis < kAxes ? cfg.node_ids[axis] : 0;
  setup_ = axis < kAxes ? cfg.drives[axis] : DriveSetup{};
  if (!build_bring_up_script(cfg, axis, script_)) script_.count = 0;
}

bool DriveBringUp::accept(const SdoStep& st, const SdoClient& sdo, char* why, std::size_t cap) {
  const std::uint32_t v = sdo.value();
  auto identity_check = [&](std::uint32_t expected, const char* what) {
    if (expected == 0 || v == expected) return true;
    std::snprintf(why, cap, "node %u: identity 0x1018:%02X %s is 0x%08X, expected 0x%08X", node_,
                  st.subindex, what, v, expected);
    return false;
  };
  switch (st.check) {
    case SdoCheck::None:
      return true;
    case SdoCheck::DeviceType:
      identity_.device_type = v;
      if ((v & 0xFFFF) == kProfileCia402) return true;
      std::snprintf(why, cap,
                    "node %u: device type 0x1000:00 is 0x%08X: profile %u, not a CiA 402 drive",
                    node_, v, v & 0xFFFF);
      return false;
    case SdoCheck::DeviceType401:
      identity_.device_type = v;
      if ((v & 0xFFFF) == kProfileCia401) return true;
      std::snprintf(why, cap,
                    "node %u: device type 0x1000:00 is 0x%08X: profile %u, not a CiA 401 power "
                    "source",
                    node_, v, v & 0xFFFF);
      return false;
    case SdoCheck::Vendor:
      identity_.vendor_id = v;
      return identity_check(setup_.vendor_id, "vendor id");
    case SdoCheck::Product:
      identity_.product_code = v;
      return identity_check(setup_.product_code, "product code");
    case SdoCheck::Revision:
      identity_.revision = v;
      return true;
    case SdoCheck::Serial:
      identity_.serial = v;
      return true;
    case SdoCheck::Name: {
      const std::size_t n =
          sdo.length() < DriveIdentity::kNameCapacity ? sdo.length() : DriveIdentity::kNameCapacity;
      identity_.name[n] = '\0';
      identity_.name_truncated = sdo.truncated();
      // A VISIBLE_STRING has no terminator, but a device may count one; and it may only hold
      // printable characters, which keeps the operator's terminal safe.
      for (std::size_t i = 0; i < n; ++i) {
        const char c = identity_.name[i];
        if (c == '\0') break;
        if (c < 0x20 || c > 0x7E) identity_.name[i] = '?';
      }
      return true;
    }
    case SdoCheck::ModeCsp:
      if ((v & 0xFF) == kModeCsp) return true;
      std::snprintf(why, cap,
                    "node %u: mode display 0x6061:00 is %d after writing 0x6060 = 8 (CSP)", node_,
                    static_cast<std::int8_t>(v & 0xFF));
      return false;
  }
  return true;
}

DriveBringUp::Progress DriveBringUp::advance(SdoClient& sdo, std::int64_t now, Frame& out,
                                             char* why, std::size_t cap) {
  if (started_) {
    const SdoStep& st = script_.steps[step_];
    char what[48];
    switch (sdo.state()) {
      case SdoClientState::Busy:
        return Progress::Waiting;
      case SdoClientState::Aborted:
        describe_step(st, what, sizeof what);
        std::snprintf(why, cap, "node %u: SDO %s aborted%s: 0x%08X %s", node_, what,
                      sdo.aborted_by_client() ? " by the master" : "", sdo.abort_code(),
                      sdo_abort_text(sdo.abort_code()));
        return Progress::Aborted;
      case SdoClientState::TimedOut:
        describe_step(st, what, sizeof what);
        std::snprintf(why, cap, "node %u: no answer to SDO %s after %u attempts", node_, what,
                      sdo.tries());
        return Progress::TimedOut;
      case SdoClientState::Idle:
        return Progress::Waiting;
      case SdoClientState::Done:
        break;
    }
    if (st.op != SdoOp::Write && !accept(st, sdo, why, cap)) return Progress::Refused;
    started_ = false;
    ++step_;
  }
  if (step_ >= script_.count) return Progress::Complete;
  const SdoStep& st = script_.steps[step_];
  switch (st.op) {
    case SdoOp::Write:
      out = sdo.download(st.index, st.subindex, st.value, st.size, now);
      break;
    case SdoOp::Read:
      out = sdo.upload(st.index, st.subindex, now);
      break;
    case SdoOp::ReadString:
      out = sdo.upload(st.index, st.subindex, reinterpret_cast<std::uint8_t*>(identity_.name),
                       DriveIdentity::kNameCapacity, now);
      break;
  }
  started_ = true;
  return Progress::Sent;
}

}  // namespace arcsym::hal::canopen
