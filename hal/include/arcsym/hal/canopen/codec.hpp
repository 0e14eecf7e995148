/// \file
/// CiA 301 frame codec: pure functions between CAN frames and message values. Nothing here
/// touches a socket or a clock, so every frame layout is unit-tested on hand-checked bytes.
/// Decoders validate everything (identifier, length, flags, command specifier) and never read
/// past len: the emulator feeds them whatever the bus carries.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <cstdint>

#include "arcsym/hal/canopen/cob_id.hpp"
#include "arcsym/hal/canopen/frame.hpp"

namespace arcsym::hal::canopen {

/// Outcome of decoding a frame as one CANopen service. Decoders never read beyond the frame's
/// length.
enum class DecodeStatus : std::uint8_t {
  Ok,
  WrongId,      // not this service's COB-ID
  WrongLength,  // len does not match the service
  NotData,      // extended, remote or error frame
  BadValue,     // a field holds a value the service does not define
  Unsupported,  // valid CANopen but outside what we implement (segmented/block SDO)
};

// ---- NMT (0x000, 2 bytes: command, node id; node 0 addresses all nodes) ----
/// NMT command specifiers (CiA 301 7.2.8.3.1).
enum class NmtCommand : std::uint8_t {
  Start = 0x01,
  Stop = 0x02,
  EnterPreOperational = 0x80,
  ResetNode = 0x81,
  ResetCommunication = 0x82,
};
/// A decoded NMT command.
struct NmtMessage {
  NmtCommand command = NmtCommand::Start;  ///< the command
  std::uint8_t node = 0;                   ///< node addressed; 0 = all nodes
};
/// The NMT frame (0x000) commanding `node` (0 = all).
Frame encode_nmt(NmtCommand command, std::uint8_t node);
/// Decodes an NMT frame.
DecodeStatus decode_nmt(const Frame& f, NmtMessage& out);

// ---- SYNC (0x080, 0 bytes, or 1 byte counter per CiA 301 when 0x1019 is set) ----
/// A decoded SYNC.
struct SyncMessage {
  bool has_counter = false;  ///< the frame carried a counter byte
  std::uint8_t counter = 0;  ///< the counter (when has_counter)
};
/// A SYNC frame without a counter.
Frame encode_sync();
/// A SYNC frame with a counter (1..240 per CiA 301).
Frame encode_sync(std::uint8_t counter);
/// Decodes a SYNC frame.
DecodeStatus decode_sync(const Frame& f, SyncMessage& out);

// ---- Heartbeat / boot-up (0x700 + node, 1 byte NMT state) ----
/// NMT states as a heartbeat reports them.
enum class NmtState : std::uint8_t {
  BootUp = 0x00,
  Stopped = 0x04,
  Operational = 0x05,
  PreOperational = 0x7F,
};
/// A decoded heartbeat or boot-up message.
struct Heartbeat {
  std::uint8_t node = 0;              ///< the producing node
  NmtState state = NmtState::BootUp;  ///< its NMT state (BootUp for a boot-up message)
};
/// The heartbeat frame of `node` in `state`.
Frame encode_heartbeat(std::uint8_t node, NmtState state);
/// Decodes a heartbeat or boot-up frame.
DecodeStatus decode_heartbeat(const Frame& f, Heartbeat& out);

// ---- EMCY (0x080 + node, 8 bytes: error code u16, error register u8, 5 vendor bytes) ----
/// A decoded emergency message.
struct Emcy {
  std::uint8_t node = 0;            ///< the producing node
  std::uint16_t error_code = 0;     ///< 0x0000 = error reset / no error
  std::uint8_t error_register = 0;  ///< error register 0x1001 at the time (error_register bits)
  std::uint8_t vendor[5] = {0, 0, 0, 0, 0};  ///< manufacturer-specific bytes
};
/// The EMCY frame of e.
Frame encode_emcy(const Emcy& e);
/// Decodes an EMCY frame.
DecodeStatus decode_emcy(const Frame& f, Emcy& out);

// Emergency error codes used by the drives (CiA 301 Table 21, CiA 402 annex).
namespace emcy_code {
inline constexpr std::uint16_t kErrorReset = 0x0000;      ///< error reset or no error
inline constexpr std::uint16_t kGeneric = 0x1000;         ///< generic error
inline constexpr std::uint16_t kHeartbeatError = 0x8130;  ///< life guard / heartbeat error
inline constexpr std::uint16_t kFollowingError = 0x8611;  ///< following error
inline constexpr std::uint16_t kReferenceLimit = 0x8612;  ///< position outside software limits
/// Manufacturer-specific (0xFFxx): commanded step between two SYNCs beyond the drive's limit.
inline constexpr std::uint16_t kTargetJump = 0xFF01;
}  // namespace emcy_code

// Error register (object 0x1001) bits.
namespace error_register {
inline constexpr std::uint8_t kGeneric = 0x01;      ///< generic error
inline constexpr std::uint8_t kCurrent = 0x02;      ///< current
inline constexpr std::uint8_t kVoltage = 0x04;      ///< voltage
inline constexpr std::uint8_t kTemperature = 0x08;  ///< temperature
inline constexpr std::uint8_t kCommunication =
    0x10;  ///< communication error (overrun, error state)
inline constexpr std::uint8_t kDeviceProfile = 0x20;  ///< device profile specific
inline constexpr std::uint8_t kManufacturer = 0x80;   ///< manufacturer specific
}  // namespace error_register

// ---- PDOs with the mapping this project uses ----
/// RPDO1 (0x200 + node, 6 bytes): controlword 0x6040 u16, target position 0x607A i32.
struct Rpdo1 {
  std::uint8_t node = 0;             ///< the drive's node id
  std::uint16_t controlword = 0;     ///< controlword 0x6040
  std::int32_t target_position = 0;  ///< target position 0x607A [counts]
};
/// TPDO1 (0x180 + node, 6 bytes): statusword 0x6041 u16, position actual value 0x6064 i32.
struct Tpdo1 {
  std::uint8_t node = 0;             ///< the drive's node id
  std::uint16_t statusword = 0;      ///< statusword 0x6041
  std::int32_t actual_position = 0;  ///< position actual value 0x6064 [counts]
};
inline constexpr std::uint8_t kPdo1Length = 6;  ///< data length of RPDO1 and TPDO1 [bytes]
/// The RPDO1 frame of p.
Frame encode_rpdo1(const Rpdo1& p);
/// Decodes an RPDO1 frame (the emulator's side).
DecodeStatus decode_rpdo1(const Frame& f, Rpdo1& out);
/// The TPDO1 frame of p (the emulator's side).
Frame encode_tpdo1(const Tpdo1& p);
/// Decodes a TPDO1 frame.
DecodeStatus decode_tpdo1(const Frame& f, Tpdo1& out);

// ---- SDO (request 0x600 + node, response 0x580 + node, always 8 bytes) ----
/// Expedited transfers in both directions, and the segmented upload (CiA 301 7.2.4.3.5-7) for
/// values longer than four bytes such as the device name 0x1008.
enum class SdoKind : std::uint8_t {
  DownloadRequest,   // client writes: ccs = 1, e = 1
  DownloadResponse,  // server confirms: scs = 3
  UploadRequest,     // client reads: ccs = 2
  UploadResponse,    // server answers: scs = 2, e = 1
  Abort,             // either side: cs = 4, data = abort code
  // Server answers an upload with e = 0: segments follow; data = the byte count (s = 1) or
  // 0 when the server does not indicate it (s = 0). size is 0.
  UploadSegmentedResponse,
};
/// An SDO frame's content: the kind of message, the object and the value or abort code.
struct Sdo {
  SdoKind kind = SdoKind::UploadRequest;  ///< which message
  std::uint8_t node = 0;                  ///< the server's node id
  std::uint16_t index = 0;                ///< object index
  std::uint8_t subindex = 0;              ///< object sub-index
  std::uint32_t data = 0;                 ///< value (little-endian bytes 4..7) or abort code
  std::uint8_t size = 0;                  ///< 1..4 data bytes; 0 = size not indicated (s = 0)
};
/// Client -> server frames (DownloadRequest, UploadRequest, Abort).
Frame encode_sdo_request(const Sdo& s);
/// Server -> client frames (DownloadResponse, UploadResponse, Abort).
Frame encode_sdo_response(const Sdo& s);
/// Unsupported for segmented/block requests; index/subindex are still filled in when the
/// command carries them, so a server can abort the right object. decode_sdo_response answers
/// Unsupported for an upload segment (scs = 0, no multiplexer): see the segment codec below.
DecodeStatus decode_sdo_request(const Frame& f, Sdo& out);
/// Decodes a server-to-client SDO frame (expedited or segmented-initiate answers, aborts).
DecodeStatus decode_sdo_response(const Frame& f, Sdo& out);

/// Upload segments. The client asks with ccs = 3 and a toggle bit (bit 4) that starts at 0 and
/// alternates; the server answers scs = 0 with the same toggle, n = 7 - bytes carried (bits
/// 3..1) and c = 1 on the last segment (bit 0), data in bytes 1..7.
struct SdoSegment {
  std::uint8_t node = 0;                         ///< the server's node id
  bool toggle = false;                           ///< toggle bit of the segment
  bool last = false;                             ///< c bit: the last segment
  std::uint8_t len = 0;                          ///< 0..7 data bytes
  std::uint8_t data[7] = {0, 0, 0, 0, 0, 0, 0};  ///< the segment's data bytes (len of them used)
};
/// data bytes an upload segment carries at most
inline constexpr std::uint8_t kSdoSegmentBytes = 7;
/// The client's request for the next upload segment.
Frame encode_sdo_upload_segment_request(std::uint8_t node, bool toggle);
/// Decodes an upload segment request (the server's side).
DecodeStatus decode_sdo_upload_segment_request(const Frame& f, std::uint8_t& node, bool& toggle);
/// The server's upload segment frame.
Frame encode_sdo_upload_segment_response(const SdoSegment& s);
/// Decodes an upload segment (the client's side).
DecodeStatus decode_sdo_upload_segment_response(const Frame& f, SdoSegment& out);

// SDO abort codes (CiA 301 Table 22) that this project produces or interprets.
namespace sdo_abort {
inline constexpr std::uint32_t kToggle = 0x05030000;   ///< toggle bit not alternated
inline constexpr std::uint32_t kTimeout = 0x05040000;  ///< SDO protocol timed out
/// client/server command specifier not valid or unknown
inline constexpr std::uint32_t kBadCommand = 0x05040001;
inline constexpr std::uint32_t kUnsupportedAccess =
    0x06010000;                                          ///< unsupported access to an object
inline constexpr std::uint32_t kWriteOnly = 0x06010001;  ///< attempt to read a write-only object
inline constexpr std::uint32_t kReadOnly = 0x06010002;   ///< attempt to write a read-only object
/// object does not exist in the object dictionary
inline constexpr std::uint32_t kNoObject = 0x06020000;
inline constexpr std::uint32_t kNotMappable = 0x06040041;  ///< object cannot be mapped to the PDO
/// number and length of mapped objects exceed the PDO length
inline constexpr std::uint32_t kPdoLength = 0x06040042;
inline constexpr std::uint32_t kIncompatible = 0x06040043;  ///< general parameter incompatibility
/// data type does not match, length of service parameter does not match
inline constexpr std::uint32_t kLengthMismatch = 0x06070010;
inline constexpr std::uint32_t kNoSubindex = 0x06090011;  ///< sub-index does not exist
/// invalid value for parameter (download only)
inline constexpr std::uint32_t kValueRange = 0x06090030;
/// data cannot be transferred because of the present device state
inline constexpr std::uint32_t kDeviceState = 0x08000022;
inline constexpr std::uint32_t kGeneral = 0x08000000;  ///< general error
}  // namespace sdo_abort

/// The CiA 301 Table 22 wording of an abort code ("object does not exist in the object
/// dictionary"), or "unknown abort code" for one outside the table. A static string.
const char* sdo_abort_text(std::uint32_t code);

}  // namespace arcsym::hal::canopen
