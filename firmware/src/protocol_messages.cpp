#include "arcsym/firmware/protocol_messages.hpp"

#include <cstdarg>
#include <cstdio>

#include "arcsym/firmware/protocol_wire.hpp"

namespace arcsym::firmware::protocol {

namespace {

template <std::size_t N>
void put(Writer& w, const std::array<double, N>& a) {
  for (double v : a) w.f64(v);
}
template <std::size_t N>
void get(Reader& r, std::array<double, N>& a) {
  for (double& v : a) v = r.f64();
}

std::size_t finish(const Writer& w) {
  return w.ok() ? w.size() : 0;
}

}  // namespace

const char* to_string(ErrorCode c) {
  switch (c) {
    case ErrorCode::none:
      return "none";
    case ErrorCode::bad_frame:
      return "bad frame";
    case ErrorCode::bad_version:
      return "bad version";
    case ErrorCode::unknown_type:
      return "unknown type";
    case ErrorCode::bad_sequence:
      return "bad sequence";
    case ErrorCode::bad_payload:
      return "bad payload";
    case ErrorCode::not_hello:
      return "HELLO first";
    case ErrorCode::not_idle:
      return "controller not idle";
    case ErrorCode::no_path:
      return "no validated path";
    case ErrorCode::path_rejected:
      return "path rejected";
    case ErrorCode::busy:
      return "busy";
    case ErrorCode::bad_period:
      return "bad sample period";
    case ErrorCode::protocol_order:
      return "out of order";
    case ErrorCode::command_refused:
      return "command refused";
    case ErrorCode::auth_required:
      return "authentication required";
    case ErrorCode::auth_failed:
      return "authentication failed";
    case ErrorCode::limit:
      return "limit exceeded";
  }
  return "?";
}

const char* to_string(IntakeState s) {
  switch (s) {
    case IntakeState::empty:
      return "empty";
    case IntakeState::receiving:
      return "receiving";
    case IntakeState::validated:
      return "validated";
    case IntakeState::streaming:
      return "streaming";
    case IntakeState::rejected:
      return "rejected";
  }
  return "?";
}

std::size_t encode(const Hello& m, std::uint8_t* out, std::size_t cap) {
  Writer w(out, cap);
  w.u8(m.version);
  w.bytes(m.client.data(), m.client.size());
  return finish(w);
}

bool decode(const std::uint8_t* p, std::size_t n, Hello& m) {
  Reader r(p, n);
  m.version = r.u8();
  r.bytes(m.client.data(), m.client.size());
  m.client.back() = '\0';
  return r.done();
}

std::size_t encode(const HelloAck& m, std::uint8_t* out, std::size_t cap) {
  Writer w(out, cap);
  w.u8(m.version);
  w.f64(m.cycle_s);
  w.u32(m.ring_capacity);
  w.u16(m.max_batch);
  w.u8(m.strategy);
  put(w, m.joint_min);
  put(w, m.joint_max);
  w.f64(m.limit_margin);
  put(w, m.max_velocity);
  put(w, m.max_acceleration);
  w.f64(m.max_position_jump);
  w.f64(m.max_axis_jump);
  put(w, m.placement_p);
  put(w, m.placement_R);
  w.bytes(m.cell_name.data(), m.cell_name.size());
  w.bytes(m.cell_digest.data(), m.cell_digest.size());
  return finish(w);
}

bool decode(const std::uint8_t* p, std::size_t n, HelloAck& m) {
  Reader r(p, n);
  m.version = r.u8();
  m.cycle_s = r.f64();
  m.ring_capacity = r.u32();
  m.max_batch = r.u16();
  m.strategy = r.u8();
  get(r, m.joint_min);
  get(r, m.joint_max);
  m.limit_margin = r.f64();
  get(r, m.max_velocity);
  get(r, m.max_acceleration);
  m.max_position_jump = r.f64();
  m.max_axis_jump = r.f64();
  get(r, m.placement_p);
  get(r, m.placement_R);
  r.bytes(m.cell_name.data(), m.cell_name.size());
  m.cell_name.back() = '\0';
  r.bytes(m.cell_digest.data(), m.cell_digest.size());
  return r.done() && m.cycle_s > 0.0 && m.max_batch >= 1 && m.max_batch <= kMaxSamplesPerBatch;
}

std::size_t encode(const CellText& m, std::uint8_t* out, std::size_t cap) {
  if (m.count > kMaxCellChunk) return 0;
  Writer w(out, cap);
  w.u32(m.total);
  w.u32(m.offset);
  w.u16(m.count);
  w.bytes(m.bytes.data(), m.count);
  return finish(w);
}

bool decode(const std::uint8_t* p, std::size_t n, CellText& m) {
  Reader r(p, n);
  m.total = r.u32();
  m.offset = r.u32();
  m.count = r.u16();
  if (!r.ok() || m.count > kMaxCellChunk || r.remaining() != m.count) return false;
  if (m.offset > m.total || m.count > m.total - m.offset) return false;
  r.bytes(m.bytes.data(), m.count);
  return r.done();
}

std::size_t encode(const PathBegin& m, std::uint8_t* out, std::size_t cap) {
  Writer w(out, cap);
  w.u32(m.total);
  w.f64(m.period_s);
  return finish(w);
}

bool decode(const std::uint8_t* p, std::size_t n, PathBegin& m) {
  Reader r(p, n);
  m.total = r.u32();
  m.period_s = r.f64();
  return r.done();
}

std::size_t encode(const PathSamples& m, std::uint8_t* out, std::size_t cap) {
  if (m.count > kMaxSamplesPerBatch) return 0;
  Writer w(out, cap);
  w.u32(m.first);
  w.u16(m.count);
  for (std::size_t i = 0; i < m.count; ++i) {
    put(w, m.samples[i].p);
    put(w, m.samples[i].q);
  }
  return finish(w);
}

bool decode(const std::uint8_t* p, std::size_t n, PathSamples& m) {
  Reader r(p, n);
  m.first = r.u32();
  m.count = r.u16();
  if (!r.ok() || m.count == 0 || m.count > kMaxSamplesPerBatch || r.remaining() != m.count * 48u)
    return false;
  for (std::size_t i = 0; i < m.count; ++i) {
    get(r, m.samples[i].p);
    get(r, m.samples[i].q);
  }
  return r.done();
}

std::size_t encode(const PathArc& m, std::uint8_t* out, std::size_t cap) {
  if (m.count == 0 || m.count > kMaxArcSegments) return 0;
  Writer w(out, cap);
  w.u16(m.count);
  for (std::size_t i = 0; i < m.count; ++i) {
    w.u32(m.segments[i].first);
    w.u32(m.segments[i].end);
    w.f64(m.segments[i].wire_feed_m_min);
  }
  return finish(w);
}

bool decode(const std::uint8_t* p, std::size_t n, PathArc& m) {
  Reader r(p, n);
  m.count = r.u16();
  if (!r.ok() || m.count == 0 || m.count > kMaxArcSegments || r.remaining() != m.count * 16u)
    return false;
  for (std::size_t i = 0; i < m.count; ++i) {
    m.segments[i].first = r.u32();
    m.segments[i].end = r.u32();
    m.segments[i].wire_feed_m_min = r.f64();
  }
  return r.done();
}

std::size_t encode(const PathPipeBride& m, std::uint8_t* out, std::size_t cap) {
  Writer w(out, cap);
  w.f64(m.period_s);
  w.u32(m.turns);
  w.f64(m.radius);
  put(w, m.centre);
  w.f64(m.beta);
  w.f64(m.ramp_s);
  return finish(w);
}

bool decode(const std::uint8_t* p, std::size_t n, PathPipeBride& m) {
  Reader r(p, n);
  m.period_s = r.f64();
  m.turns = r.u32();
  m.radius = r.f64();
  get(r, m.centre);
  m.beta = r.f64();
  m.ramp_s = r.f64();
  return r.done();
}

std::size_t encode(const Token& m, std::uint8_t* out, std::size_t cap) {
  return encode_u32(m.token, out, cap);
}

bool decode(const std::uint8_t* p, std::size_t n, Token& m) {
  return decode_u32(p, n, m.token);
}

std::size_t encode_u32(std::uint32_t v, std::uint8_t* out, std::size_t cap) {
  Writer w(out, cap);
  w.u32(v);
  return finish(w);
}

bool decode_u32(const std::uint8_t* p, std::size_t n, std::uint32_t& v) {
  Reader r(p, n);
  v = r.u32();
  return r.done();
}

std::size_t encode(const Ack& m, std::uint8_t* out, std::size_t cap) {
  Writer w(out, cap);
  w.u32(m.sequence);
  w.u32(m.credit);
  w.u32(m.validated);
  return finish(w);
}

bool decode(const std::uint8_t* p, std::size_t n, Ack& m) {
  Reader r(p, n);
  m.sequence = r.u32();
  m.credit = r.u32();
  m.validated = r.u32();
  return r.done();
}

std::size_t encode(const Error& m, std::uint8_t* out, std::size_t cap) {
  if (m.length > kMaxErrorText) return 0;
  Writer w(out, cap);
  w.u32(m.sequence);
  w.u16(static_cast<std::uint16_t>(m.code));
  w.u32(m.sample);
  w.u8(m.length);
  w.bytes(m.text.data(), m.length);
  return finish(w);
}

bool decode(const std::uint8_t* p, std::size_t n, Error& m) {
  Reader r(p, n);
  m.sequence = r.u32();
  m.code = static_cast<ErrorCode>(r.u16());
  m.sample = r.u32();
  m.length = r.u8();
  if (!r.ok() || m.length > kMaxErrorText || r.remaining() != m.length) return false;
  r.bytes(m.text.data(), m.length);
  m.text[m.length] = '\0';
  return r.done();
}

std::size_t encode(const StatusMessage& m, std::uint8_t* out, std::size_t cap) {
  const ControllerStatus& s = m.status;
  Writer w(out, cap);
  w.u8(static_cast<std::uint8_t>(s.state));
  w.u8(static_cast<std::uint8_t>(s.last_stop));
  w.u8(s.fault_node);
  w.u16(s.fault_code);
  w.u32(s.path_index);
  w.u32(s.path_length);
  put(w, s.theta);
  put(w, s.actual);
  put(w, s.margin);
  w.f64(s.virtual_joint);
  w.f64(s.position_error_m);
  w.f64(s.max_position_error_m);
  w.f64(s.axis_error_rad);
  w.f64(s.rcond);
  w.u64(s.stats.cycles);
  w.u64(s.stats.overruns);
  w.u32(s.stats.latency_p50_ns);
  w.u32(s.stats.latency_p99_ns);
  w.u32(s.stats.latency_max_ns);
  w.u32(s.stats.compute_p50_ns);
  w.u32(s.stats.compute_max_ns);
  w.u64(s.heap_allocations);
  w.u64(s.ring_underruns);
  w.u32(s.last_token);
  w.u8(static_cast<std::uint8_t>(m.intake));
  w.u32(m.validated);
  w.u32(m.credit);
  w.u32(m.token);
  w.u8(s.arc_state);
  w.f64(s.arc_current_a);
  w.u32(s.arcs_established);
  w.u32(s.arc_hold_cycles);
  return finish(w);
}

bool decode(const std::uint8_t* p, std::size_t n, StatusMessage& m) {
  ControllerStatus& s = m.status;
  Reader r(p, n);
  const std::uint8_t state = r.u8();
  const std::uint8_t stop = r.u8();
  s.fault_node = r.u8();
  s.fault_code = r.u16();
  s.path_index = r.u32();
  s.path_length = r.u32();
  get(r, s.theta);
  get(r, s.actual);
  get(r, s.margin);
  s.virtual_joint = r.f64();
  s.position_error_m = r.f64();
  s.max_position_error_m = r.f64();
  s.axis_error_rad = r.f64();
  s.rcond = r.f64();
  s.stats.cycles = r.u64();
  s.stats.overruns = r.u64();
  s.stats.latency_p50_ns = r.u32();
  s.stats.latency_p99_ns = r.u32();
  s.stats.latency_max_ns = r.u32();
  s.stats.compute_p50_ns = r.u32();
  s.stats.compute_max_ns = r.u32();
  s.heap_allocations = r.u64();
  s.ring_underruns = r.u64();
  s.last_token = r.u32();
  const std::uint8_t intake = r.u8();
  m.validated = r.u32();
  m.credit = r.u32();
  m.token = r.u32();
  s.arc_state = r.u8();
  s.arc_current_a = r.f64();
  s.arcs_established = r.u32();
  s.arc_hold_cycles = r.u32();
  // Enumerations out of range mean a peer of another build: refuse rather than misreport.
  if (state > static_cast<std::uint8_t>(ControllerState::fault) ||
      stop > static_cast<std::uint8_t>(StopReason::arc_fault) ||
      intake > static_cast<std::uint8_t>(IntakeState::rejected) || s.arc_state > 5)
    return false;
  s.state = static_cast<ControllerState>(state);
  s.last_stop = static_cast<StopReason>(stop);
  m.intake = static_cast<IntakeState>(intake);
  return r.done();
}

Error make_error_v(std::uint32_t sequence, ErrorCode code, std::uint32_t sample, const char* fmt,
                   va_list ap) {
  Error e;
  e.sequence = sequence;
  e.code = code;
  e.sample = sample;
  const int n = std::vsnprintf(e.text.data(), e.text.size(), fmt, ap);
  e.length = static_cast<std::uint8_t>(
      n < 0 ? 0 : (n > static_cast<int>(kMaxErrorText) ? kMaxErrorText : n));
  return e;
}

Error make_error(std::uint32_t sequence, ErrorCode code, std::uint32_t sample, const char* fmt,
                 ...) {
  va_list ap;
  va_start(ap, fmt);
  const Error e = make_error_v(sequence, code, sample, fmt, ap);
  va_end(ap);
  return e;
}

}  // namespace arcsym::firmware::protocol
