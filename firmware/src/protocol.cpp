#include "arcsym/firmware/protocol.hpp"

#include <array>
#include <cstring>

#include "arcsym/firmware/protocol_wire.hpp"

namespace arcsym::firmware::protocol {

namespace {

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

constexpr std::array<std::uint32_t, 256> kCrcTable = make_crc_table();

bool magic_at(const std::uint8_t* p, std::size_t n) {
  // A partial magic at the end of the buffer counts: more bytes may complete it.
  const std::size_t m = n < 4 ? n : 4;
  return std::memcmp(p, kMagic, m) == 0;
}

/// Bytes to drop so that the buffer starts at the next place a frame could begin (after the
/// first byte, which is known not to start a good frame).
std::size_t skip_to_magic(const std::uint8_t* data, std::size_t n) {
  for (std::size_t i = 1; i < n; ++i)
    if (magic_at(data + i, n - i)) return i;
  return n;
}

}  // namespace

std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc) {
  std::uint32_t c = crc ^ 0xFFFFFFFFU;
  for (std::size_t i = 0; i < n; ++i) c = kCrcTable[(c ^ data[i]) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

bool is_known_type(std::uint8_t t) {
  return (t >= 0x01 && t <= 0x0E) || (t >= 0x81 && t <= 0x88);
}

const char* to_string(MsgType t) {
  switch (t) {
    case MsgType::hello:
      return "HELLO";
    case MsgType::path_begin:
      return "PATH_BEGIN";
    case MsgType::path_samples:
      return "PATH_SAMPLES";
    case MsgType::path_pipe_bride:
      return "PATH_PIPE_BRIDE";
    case MsgType::path_end:
      return "PATH_END";
    case MsgType::path_arc:
      return "PATH_ARC";
    case MsgType::cell_req:
      return "CELL_REQ";
    case MsgType::start:
      return "START";
    case MsgType::stop:
      return "STOP";
    case MsgType::status_req:
      return "STATUS_REQ";
    case MsgType::telemetry_subscribe:
      return "TELEMETRY_SUBSCRIBE";
    case MsgType::reset_fault:
      return "RESET_FAULT";
    case MsgType::auth_hello:
      return "AUTH_HELLO";
    case MsgType::auth_proof:
      return "AUTH_PROOF";
    case MsgType::auth_challenge:
      return "AUTH_CHALLENGE";
    case MsgType::cell_text:
      return "CELL_TEXT";
    case MsgType::hello_ack:
      return "HELLO_ACK";
    case MsgType::ack:
      return "ACK";
    case MsgType::error:
      return "ERROR";
    case MsgType::status:
      return "STATUS";
    case MsgType::telemetry:
      return "TELEMETRY";
    case MsgType::run_end:
      return "RUN_END";
  }
  return "?";
}

const char* to_string(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::ok:
      return "ok";
    case DecodeStatus::need_more:
      return "incomplete frame";
    case DecodeStatus::bad_magic:
      return "bad magic";
    case DecodeStatus::bad_length:
      return "payload length beyond 4096";
    case DecodeStatus::bad_version:
      return "unsupported protocol version";
    case DecodeStatus::unknown_type:
      return "unknown message type";
    case DecodeStatus::bad_crc:
      return "CRC mismatch";
  }
  return "?";
}

Decoded decode_frame(const std::uint8_t* data, std::size_t n) {
  Decoded d;
  if (n == 0) return d;
  if (!magic_at(data, n)) {
    d.status = DecodeStatus::bad_magic;
    d.consumed = skip_to_magic(data, n);
    return d;
  }
  if (n < kHeaderSize) return d;
  Reader r(data + 4, kHeaderSize - 4);
  d.header.version = r.u8();
  const std::uint8_t type = r.u8();
  d.header.type = static_cast<MsgType>(type);
  d.header.sequence = r.u32();
  d.header.length = r.u16();
  if (d.header.length > kMaxPayload) {
    d.status = DecodeStatus::bad_length;
    d.consumed = skip_to_magic(data, n);
    return d;
  }
  const std::size_t total = kHeaderSize + d.header.length + kCrcSize;
  if (n < total) return d;
  d.consumed = total;
  // Version before CRC: a newer client's frame may checksum differently, and the useful answer
  // to it is "wrong version".
  if (d.header.version != kVersion) {
    d.status = DecodeStatus::bad_version;
    return d;
  }
  Reader c(data + kHeaderSize + d.header.length, kCrcSize);
  if (c.u32() != crc32(data, kHeaderSize + d.header.length)) {
    d.status = DecodeStatus::bad_crc;
    return d;
  }
  if (!is_known_type(type)) {
    d.status = DecodeStatus::unknown_type;
    return d;
  }
  d.status = DecodeStatus::ok;
  d.payload = data + kHeaderSize;
  return d;
}

std::size_t encode_frame(MsgType type, std::uint32_t sequence, const std::uint8_t* payload,
                         std::size_t length, std::uint8_t* out, std::size_t cap) {
  const std::size_t total = kHeaderSize + length + kCrcSize;
  if (length > kMaxPayload || cap < total) return 0;
  if (length > 0) std::memcpy(out + kHeaderSize, payload, length);
  return finish_frame(type, sequence, length, out, cap);
}

std::size_t finish_frame(MsgType type, std::uint32_t sequence, std::size_t length,
                         std::uint8_t* out, std::size_t cap) {
  const std::size_t total = kHeaderSize + length + kCrcSize;
  if (length > kMaxPayload || cap < total) return 0;
  Writer w(out, cap);
  for (std::uint8_t m : kMagic) w.u8(m);
  w.u8(kVersion);
  w.u8(static_cast<std::uint8_t>(type));
  w.u32(sequence);
  w.u16(static_cast<std::uint16_t>(length));
  Writer tail(out + kHeaderSize + length, kCrcSize);
  tail.u32(crc32(out, kHeaderSize + length));
  return total;
}

}  // namespace arcsym::firmware::protocol
