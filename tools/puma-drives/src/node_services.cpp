#include "puma_drives/node_services.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>

#include "arcsym/hal/canopen/cob_id.hpp"

namespace puma_drives {

namespace co = arcsym::hal::canopen;
namespace ab = co::sdo_abort;
using co::DecodeStatus;

std::uint8_t error_register_for(std::uint16_t code) {
  std::uint8_t r = co::error_register::kGeneric;
  switch (code >> 12) {
    case 0x2:
      r |= co::error_register::kCurrent;
      break;
    case 0x3:
      r |= co::error_register::kVoltage;
      break;
    case 0x4:
      r |= co::error_register::kTemperature;
      break;
    case 0x8:
      r |= ((code >> 8) == 0x81) ? co::error_register::kCommunication
                                 : co::error_register::kDeviceProfile;
      break;
    case 0xF:
      r |= co::error_register::kManufacturer;
      break;
    default:
      break;
  }
  return r;
}

std::uint32_t check_sync_cob_id(std::uint32_t v) {
  if ((v & (kSyncGenerate | kCobIdExtended)) || (v & 0x1FFFF800u) || (v & CAN_SFF_MASK) == 0)
    return ab::kValueRange;
  return 0;
}

std::uint32_t check_pdo_cob_id(std::uint32_t cur, std::uint32_t v) {
  if (v & kCobIdExtended) return ab::kValueRange;
  const std::uint32_t id = v & CAN_SFF_MASK;
  if ((v & 0x1FFFF800u) != 0 || id < 0x181 || id > 0x57F) return ab::kValueRange;
  if ((cur & kPdoInvalid) == 0 && (v & kPdoInvalid) == 0 && id != (cur & CAN_SFF_MASK))
    return ab::kValueRange;
  return 0;
}

bool nmt_command_for(const Frame& f, std::uint8_t self, co::NmtCommand& command,
                     NodeCounters& counters) {
  co::NmtMessage m{};
  if (co::decode_nmt(f, m) != DecodeStatus::Ok) {
    ++counters.malformed;
    return false;
  }
  if (m.node != 0 && m.node != self) return false;
  command = m.command;
  return true;
}

void SdoServer::send_abort(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                           std::uint32_t code, std::vector<Frame>& out, NodeCounters& counters) {
  seg_active_ = false;
  co::Sdo r{};
  r.node = node;
  r.kind = co::SdoKind::Abort;
  r.index = index;
  r.subindex = sub;
  r.data = code;
  ++counters.sdo_aborts;
  out.push_back(co::encode_sdo_response(r));
}

void SdoServer::on_upload_segment(const Frame& f, std::uint8_t node, const ObjectDictionary& od,
                                  std::vector<Frame>& out, NodeCounters& counters) {
  std::uint8_t to = 0;
  bool toggle = false;
  if (co::decode_sdo_upload_segment_request(f, to, toggle) != DecodeStatus::Ok || !seg_active_)
    return send_abort(node, seg_index_, seg_sub_, ab::kBadCommand, out, counters);
  if (toggle != seg_toggle_)
    return send_abort(node, seg_index_, seg_sub_, ab::kToggle, out, counters);
  const OdEntry* e = od.find(seg_index_, seg_sub_);
  const std::string& s = e ? e->text : std::string();
  co::SdoSegment seg{};
  seg.node = node;
  seg.toggle = toggle;
  const std::size_t rest = s.size() > seg_offset_ ? s.size() - seg_offset_ : 0;
  seg.len = static_cast<std::uint8_t>(std::min<std::size_t>(rest, co::kSdoSegmentBytes));
  std::memcpy(seg.data, s.data() + seg_offset_, seg.len);
  seg_offset_ += seg.len;
  seg.last = seg_offset_ >= s.size();
  seg_toggle_ = !seg_toggle_;
  if (seg.last) seg_active_ = false;
  out.push_back(co::encode_sdo_upload_segment_response(seg));
}

void SdoServer::on_upload(const co::Sdo& q, std::uint8_t node, const OdEntry* e, SdoHooks& hooks,
                          std::vector<Frame>& out, NodeCounters& counters) {
  co::Sdo r{};
  r.node = node;
  r.index = q.index;
  r.subindex = q.subindex;
  if (!readable(e->access))
    return send_abort(node, q.index, q.subindex, ab::kWriteOnly, out, counters);
  hooks.sdo_before_upload();
  if (e->type == DataType::VisibleString) {
    if (e->text.size() <= 4) {
      std::uint8_t b[4] = {0, 0, 0, 0};
      std::memcpy(b, e->text.data(), e->text.size());
      r.kind = co::SdoKind::UploadResponse;
      r.data = co::get_u32(b);
      r.size = static_cast<std::uint8_t>(e->text.size());
    } else {
      r.kind = co::SdoKind::UploadSegmentedResponse;
      r.data = static_cast<std::uint32_t>(e->text.size());
      seg_active_ = true;
      seg_toggle_ = false;
      seg_index_ = q.index;
      seg_sub_ = q.subindex;
      seg_offset_ = 0;
    }
  } else {
    r.kind = co::SdoKind::UploadResponse;
    r.data = e->value;
    r.size = type_size(e->type);
  }
  out.push_back(co::encode_sdo_response(r));
}

void SdoServer::on_download(const co::Sdo& q, std::uint8_t node, OdEntry* e, SdoHooks& hooks,
                            std::int64_t now, std::vector<Frame>& out, NodeCounters& counters) {
  co::Sdo r{};
  r.node = node;
  r.index = q.index;
  r.subindex = q.subindex;
  if (!writable(e->access))
    return send_abort(node, q.index, q.subindex, ab::kReadOnly, out, counters);
  if (q.size != 0 && q.size != type_size(e->type))
    return send_abort(node, q.index, q.subindex, ab::kLengthMismatch, out, counters);
  const std::uint32_t v = raw(e->type, static_cast<std::int32_t>(q.data));
  OdEntry probe = *e;
  probe.value = v;
  const std::int64_t n = numeric(probe);
  if (e->limited && (n < e->low || n > e->high))
    return send_abort(node, q.index, q.subindex, ab::kValueRange, out, counters);
  if (const std::uint32_t a = hooks.sdo_write(*e, v, n, now, out))
    return send_abort(node, q.index, q.subindex, a, out, counters);
  r.kind = co::SdoKind::DownloadResponse;
  out.push_back(co::encode_sdo_response(r));
}

void SdoServer::on_request(const Frame& f, std::uint8_t node, ObjectDictionary& od, SdoHooks& hooks,
                           std::int64_t now, std::vector<Frame>& out, NodeCounters& counters) {
  if (f.len != 8) {
    ++counters.malformed;  // CiA 301: SDO frames are always 8 bytes; anything else is noise
    return;
  }
  ++counters.sdo_requests;
  const std::uint8_t ccs = f.data[0] >> 5;
  if (ccs == 3) return on_upload_segment(f, node, od, out, counters);
  co::Sdo q{};
  const DecodeStatus d = co::decode_sdo_request(f, q);
  if (d == DecodeStatus::NotData || d == DecodeStatus::WrongId) {
    ++counters.malformed;
    return;
  }
  if (d != DecodeStatus::Ok)  // segmented
    return send_abort(node, q.index, q.subindex, ab::kBadCommand, out, counters);
  if (q.kind == co::SdoKind::Abort) {
    seg_active_ = false;  // the client gave up
    return;
  }
  seg_active_ = false;  // a new request ends any transfer in progress
  OdEntry* e = od.find(q.index, q.subindex);
  if (e == nullptr)
    return send_abort(node, q.index, q.subindex,
                      od.object(q.index) ? ab::kNoSubindex : ab::kNoObject, out, counters);
  switch (q.kind) {
    case co::SdoKind::UploadRequest:
      return on_upload(q, node, e, hooks, out, counters);
    case co::SdoKind::DownloadRequest:
      return on_download(q, node, e, hooks, now, out, counters);
    default:
      return send_abort(node, q.index, q.subindex, ab::kBadCommand, out, counters);
  }
}

void Heartbeat::reset(std::int64_t now) {
  watching_ = false;
  next_ns_ = now;
}

void Heartbeat::producer_written(std::uint16_t period_ms, std::int64_t now) {
  next_ns_ = now + std::int64_t{period_ms} * 1'000'000;
}

void Heartbeat::on_frame(const Frame& f, std::uint8_t self, std::uint32_t consumer,
                         std::int64_t now, NodeCounters& counters) {
  const std::uint32_t node = (consumer >> 16) & 0xFF;
  if ((consumer & 0xFFFF) == 0 || !co::valid_node_id(node) || node == self) return;
  if ((f.can_id & CAN_SFF_MASK) != co::heartbeat_cob_id(static_cast<std::uint8_t>(node))) return;
  co::Heartbeat h{};
  if (co::decode_heartbeat(f, h) != DecodeStatus::Ok) {
    ++counters.malformed;
    return;
  }
  watching_ = true;
  last_heard_ns_ = now;
}

bool Heartbeat::on_tick(std::uint8_t self, NmtState nmt, std::uint16_t period_ms,
                        std::uint32_t consumer, std::int64_t now, std::vector<Frame>& out,
                        NodeCounters& counters) {
  if (period_ms > 0 && now >= next_ns_) {
    out.push_back(co::encode_heartbeat(self, nmt));
    const std::int64_t period = std::int64_t{period_ms} * 1'000'000;
    next_ns_ += period;
    if (next_ns_ <= now) next_ns_ = now + period;  // after a stall
  }
  // CiA 301 7.2.8.3.2.2: the event is signalled once; monitoring restarts with the next
  // heartbeat received.
  const std::int64_t limit = std::int64_t{consumer & 0xFFFF} * 1'000'000;
  if (watching_ && limit > 0 && now - last_heard_ns_ > limit) {
    watching_ = false;
    ++counters.heartbeat_events;
    return true;
  }
  return false;
}

std::int64_t Heartbeat::next_deadline_ns(std::uint16_t period_ms, std::uint32_t consumer) const {
  std::int64_t t = INT64_MAX;
  if (period_ms > 0) t = next_ns_;
  if (watching_ && (consumer & 0xFFFF) != 0)
    t = std::min(t, last_heard_ns_ + std::int64_t{consumer & 0xFFFF} * 1'000'000 + 1);
  return t;
}

}  // namespace puma_drives
