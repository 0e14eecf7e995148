/// \file
/// The intake protocol's framing: a versioned, length-bounded, CRC-protected binary frame over TCP,
/// shared by weldctl (server) and weldpath (client). Pure functions on caller-owned buffers: no
/// heap, no exceptions, every loop bounded by the frame limits.
///
/// Frame (little-endian):
///   offset 0  magic    4 bytes "AWLD"
///          4  version  u8  (kVersion)
///          5  type     u8  (MsgType)
///          6  sequence u32 (each side counts its own frames, +1 per frame)
///         10  length   u16 payload bytes, <= kMaxPayload
///         12  payload  `length` bytes
///   12+length crc32    u32 IEEE 802.3 CRC-32 over header and payload
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <cstddef>
#include <cstdint>

namespace arcsym::firmware::protocol {

/// the bytes every frame starts with
inline constexpr std::uint8_t kMagic[4] = {'A', 'W', 'L', 'D'};
inline constexpr std::uint8_t kVersion = 2;  ///< protocol version of this build
/// frame header: magic, version, type, sequence, length [bytes]
inline constexpr std::size_t kHeaderSize = 12;
inline constexpr std::size_t kCrcSize = 4;        ///< CRC-32 trailer [bytes]
inline constexpr std::size_t kMaxPayload = 4096;  ///< largest payload [bytes]
/// largest frame [bytes]
inline constexpr std::size_t kMaxFrame = kHeaderSize + kMaxPayload + kCrcSize;

/// Message types: client to server below 0x80, server to client from 0x81.
enum class MsgType : std::uint8_t {
  // client -> server
  hello = 0x01,
  path_begin = 0x02,
  path_samples = 0x03,
  path_pipe_bride = 0x04,
  path_end = 0x05,
  start = 0x06,
  stop = 0x07,
  status_req = 0x08,
  telemetry_subscribe = 0x09,
  reset_fault = 0x0A,
  auth_hello = 0x0B,  ///< authentication (protocol_auth.hpp): the client's nonce
  auth_proof = 0x0C,  ///< the client's proof of the key
  path_arc = 0x0D,    ///< the arc segments of the sampled path begun
  cell_req = 0x0E,    ///< a part of the controller's cell text
  // server -> client
  hello_ack = 0x81,
  ack = 0x82,
  error = 0x83,
  status = 0x84,
  telemetry = 0x85,
  run_end = 0x86,
  auth_challenge = 0x87,  ///< the server's nonce and proof of the key
  cell_text = 0x88,       ///< a part of the controller's cell text (CellText)
};

/// True for a type this version defines.
bool is_known_type(std::uint8_t t);
/// The type's name ("PATH_SAMPLES"), a static string.
const char* to_string(MsgType t);

/// A frame's header fields.
struct FrameHeader {
  std::uint8_t version = kVersion;  ///< protocol version
  MsgType type = MsgType::hello;    ///< message type
  std::uint32_t sequence = 0;       ///< sender's sequence number (each side counts its own frames)
  std::uint16_t length = 0;         ///< payload length [bytes]
};

/// What decode_frame() found at the front of a buffer.
enum class DecodeStatus : std::uint8_t {
  ok,
  need_more,     ///< not a whole frame yet: read more bytes (nothing consumed)
  bad_magic,     ///< garbage before a frame: `consumed` skips to the next possible magic
  bad_length,    ///< length > kMaxPayload: the header is skipped, framing resyncs on magic
  bad_version,   ///< a whole frame of another version: `consumed` skips it
  unknown_type,  ///< a whole frame of an unknown type: `consumed` skips it
  bad_crc,       ///< a whole frame whose CRC does not match: `consumed` skips it
};

/// The status's name, a static string.
const char* to_string(DecodeStatus s);

/// decode_frame()'s result: the status, the header, the payload and how much to drop.
struct Decoded {
  DecodeStatus status = DecodeStatus::need_more;  ///< what was found
  FrameHeader header;                             ///< valid from bad_version on (the header parsed)
  const std::uint8_t* payload = nullptr;          ///< into the caller's buffer (ok only)
  std::size_t consumed = 0;  ///< bytes the caller drops from the front of its buffer
};

/// Looks at the front of `data`: one frame, or the reason there is none. Always makes progress
/// on an error (consumed > 0), so a stream of garbage cannot wedge a reader.
Decoded decode_frame(const std::uint8_t* data, std::size_t n);

/// Writes one frame into `out`; returns its size, or 0 if `length` > kMaxPayload or `cap` is
/// too small.
std::size_t encode_frame(MsgType type, std::uint32_t sequence, const std::uint8_t* payload,
                         std::size_t length, std::uint8_t* out, std::size_t cap);

/// Writes header and CRC around `length` payload bytes already at out + kHeaderSize; returns
/// the frame's size, or 0 as encode_frame does.
std::size_t finish_frame(MsgType type, std::uint32_t sequence, std::size_t length,
                         std::uint8_t* out, std::size_t cap);

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320, init and final xor 0xFFFFFFFF).
std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc = 0);

}  // namespace arcsym::firmware::protocol
