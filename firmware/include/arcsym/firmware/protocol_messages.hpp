/// \file
/// The intake protocol's messages: fixed-size structs and their payload codecs (little-endian,
/// doubles as IEEE-754 bit patterns). encode_* returns the payload size (0: does not fit);
/// decode_* returns false for a payload of the wrong size or an out-of-range field.
///
/// Payloads (u8/u16/u32/u64, f64 = 8-byte double; [n] = repeated n times):
///   HELLO            u8 protocol version, char[16] client name (NUL-padded)
///   HELLO_ACK        u8 version, f64 cycle_s, u32 ring capacity, u16 max samples per batch,
///                    u8 strategy, f64[6] joint min, f64[6] joint max, f64 limit margin,
///                    f64[6] max velocity, f64[6] max acceleration, f64 max position jump,
///                    f64 max axis jump, f64[3] placement p, f64[9] placement R (row-major),
///                    char[32] cell name (NUL-padded), u8[32] cell digest (SHA-256 of
///                    cell_identity_text(), protocol_cell.hpp)
///   CELL_REQ         u32 offset into the controller's cell text (any time after HELLO)
///   CELL_TEXT        u32 total length, u32 offset, u16 count (<= kMaxCellChunk), count bytes:
///                    the controller's resolved cell file from offset on
///   PATH_BEGIN       u32 total samples (0: streamed, ends with PATH_END), f64 sample period
///   PATH_SAMPLES     u32 index of the first sample, u16 count (<= kMaxSamplesPerBatch),
///                    count x (f64[3] tip p, f64[3] tool axis q), part frame [m]
///   PATH_PIPE_BRIDE  f64 period_s, u32 turns, f64 radius, f64[3] centre, f64 beta, f64 ramp_s
///                    (ramp_s > 0: arcsym::PipeBrideRun, all turns from rest to rest)
///   PATH_END         u32 total samples sent (a check against the server's count)
///   PATH_ARC         u16 count (1..kMaxArcSegments), count x (u32 first sample, u32 end
///                    sample (exclusive), f64 wire feed [m/min], 0: weldctl's default); after
///                    PATH_BEGIN, before the first PATH_SAMPLES: where the arc burns
///   START/STOP/RESET_FAULT  u32 token (echoed in the status as last_token); RESET_FAULT is always
///                           refused (ERROR command_refused): a fault needs a restart of weldctl
///   STATUS_REQ       empty
///   TELEMETRY_SUBSCRIBE  u32 period_ms (0: unsubscribe)
///   ACK              u32 acknowledged sequence, u32 credit (samples the server takes now),
///                    u32 samples validated so far
///   ERROR            u32 sequence of the offending frame, u16 ErrorCode, u32 sample index
///                    (kNoSample: none), u8 text length (<= 200), text
///   STATUS/TELEMETRY/RUN_END  StatusMessage: u8 state, u8 last_stop, u8 fault_node,
///                    u16 fault_code, u32 path_index, u32 path_length, f64[6] theta,
///                    f64[6] actual, f64[6] margin, f64 virtual_joint, f64 position_error,
///                    f64 max_position_error, f64 axis_error, f64 rcond, u64 cycles,
///                    u64 overruns, u32 latency p50/p99/max ns, u32 compute p50/max ns,
///                    u64 heap_allocations, u64 ring_underruns, u32 last_token,
///                    u8 intake state, u32 validated, u32 credit, u32 token (the client's START
///                    token of the current or last run), u8 arc state (ArcState), f64 welding
///                    current [A], u32 arcs established, u32 cycles waited for the arc;
///                    283 bytes
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <cstdarg>
#include <cstddef>
#include <cstdint>

#include "arcsym/firmware/arc_segment.hpp"
#include "arcsym/firmware/controller_status.hpp"
#include "arcsym/firmware/protocol.hpp"
#include "arcsym/firmware/protocol_hmac.hpp"

namespace arcsym::firmware::protocol {

/// Samples per PATH_SAMPLES frame: 48 bytes each, 6 bytes of batch header, within kMaxPayload.
inline constexpr std::size_t kMaxSamplesPerBatch = 80;
inline constexpr std::size_t kMaxErrorText = 200;  ///< longest error text [bytes]
/// Error::sample when the error names no sample
inline constexpr std::uint32_t kNoSample = 0xFFFFFFFFU;

/// Error codes of the ERROR message.
enum class ErrorCode : std::uint16_t {
  none = 0,
  bad_frame = 1,    ///< magic, length or CRC
  bad_version = 2,  ///< frame or HELLO version not supported
  unknown_type = 3,
  bad_sequence = 4,      ///< not the previous sequence + 1
  bad_payload = 5,       ///< wrong size or out-of-range field
  not_hello = 6,         ///< a request before HELLO
  not_idle = 7,          ///< the controller is not idle
  no_path = 8,           ///< START without a validated path
  path_rejected = 9,     ///< the validator refused the path (text names sample and reason)
  busy = 10,             ///< another client owns the path intake
  bad_period = 11,       ///< sample period differs from the controller's cycle
  protocol_order = 12,   ///< e.g. PATH_SAMPLES without PATH_BEGIN
  command_refused = 13,  ///< the cycle did not take the command
  auth_required = 14,    ///< the server needs the key handshake first (protocol_auth.hpp)
  auth_failed = 15,      ///< the key proof, a frame's tag or its sequence did not check out
  limit = 16,            ///< a limit of [server] was exceeded (frame size, time, clients)
};

/// The code's name, a static string.
const char* to_string(ErrorCode c);

/// HELLO: a client introduces itself.
struct Hello {
  std::uint8_t version = kVersion;  ///< protocol version the client speaks
  std::array<char, 16> client{};    ///< client name, NUL-padded
};

/// HELLO_ACK: the server's answer, with what a client needs to plan a path.
struct HelloAck {
  std::uint8_t version = kVersion;                ///< protocol version of the server
  double cycle_s = 0.0;                           ///< control cycle [s]
  std::uint32_t ring_capacity = 0;                ///< path ring capacity [samples]
  std::uint16_t max_batch = kMaxSamplesPerBatch;  ///< largest PATH_SAMPLES batch
  std::uint8_t strategy = 0;  ///< the controller's strategy (arcsym::Strategy as a number)
  /// lower joint limits [rad]
  std::array<double, 6> joint_min{}, joint_max{};  ///< upper joint limits [rad]
  double limit_margin = 0.0;                       ///< supervision margin to the limits [rad]
  /// supervised joint velocity [rad/s] and acceleration [rad/s^2] bounds
  std::array<double, 6> max_velocity{}, max_acceleration{};  ///< [rad/s^2]
  /// intake bounds on tip [m] and tool-axis [rad] steps between samples
  double max_position_jump = 0.0, max_axis_jump = 0.0;  ///< tool-axis step bound [rad]
  std::array<double, 3> placement_p{};  ///< placement: part frame origin in the base frame [m]
  std::array<double, 9> placement_R{};  ///< placement: part frame rotation, row-major
  std::array<char, 32> cell_name{};     ///< the controller's cell, by name (NUL-padded)
  Digest cell_digest{};                 ///< SHA-256 of the cell's identity text
};

/// Bytes of cell text in one CELL_TEXT.
inline constexpr std::size_t kMaxCellChunk = 1024;

/// CELL_TEXT: a part of the controller's resolved cell file (cell::resolved_cell_text).
struct CellText {
  std::uint32_t total = 0;                  ///< length of the whole text [bytes]
  std::uint32_t offset = 0;                 ///< where this part starts
  std::uint16_t count = 0;                  ///< bytes in this part
  std::array<char, kMaxCellChunk> bytes{};  ///< the part (count of them used)
};

/// PATH_BEGIN: a sampled path follows.
struct PathBegin {
  std::uint32_t total = 0;  ///< samples in the path (0: streamed, ended by PATH_END)
  double period_s = 0.0;    ///< sample period [s] (must equal the control cycle)
};

/// One sample on the wire: tip position and tool axis in the part frame.
struct WireSample {
  std::array<double, 3> p{};  ///< tip position [m]
  std::array<double, 3> q{};  ///< tool axis
};

/// PATH_SAMPLES: a batch of consecutive samples.
struct PathSamples {
  std::uint32_t first = 0;                                ///< index of the first sample in its path
  std::uint16_t count = 0;                                ///< samples in the batch
  std::array<WireSample, kMaxSamplesPerBatch> samples{};  ///< the samples (count of them used)
};

/// PATH_ARC: the arc segments of the sampled path being loaded, in order.
struct PathArc {
  std::uint16_t count = 0;                             ///< segments used
  std::array<ArcSegment, kMaxArcSegments> segments{};  ///< the segments (count of them used)
};

/// PATH_PIPE_BRIDE: the parametric pipe-bride, generated by the server (arcsym::PipeBrideRun).
struct PathPipeBride {
  double period_s = 280.0;                           ///< one turn at full speed [s]
  std::uint32_t turns = 1;                           ///< turns
  double radius = 0.1;                               ///< circle radius [m]
  std::array<double, 3> centre = {0.0, 0.6, -0.59};  ///< circle centre in the part frame [m]
  double beta = -0.75 * 3.14159265358979323846;      ///< torch tilt [rad]
  double ramp_s = 0.0;  ///< 0: turns at full speed from the first sample (the paper's runs)
};

/// START, STOP, RESET_FAULT: a client token echoed in the status.
struct Token {
  std::uint32_t token = 0;  ///< the client's token
};

/// ACK: a request was taken.
struct Ack {
  std::uint32_t sequence = 0;   ///< sequence of the acknowledged frame
  std::uint32_t credit = 0;     ///< samples the server takes now (flow control)
  std::uint32_t validated = 0;  ///< samples validated so far
};

/// ERROR: a request was refused, with the reason in words.
struct Error {
  std::uint32_t sequence = 0;                  ///< sequence of the refused frame
  ErrorCode code = ErrorCode::none;            ///< what went wrong
  std::uint32_t sample = kNoSample;            ///< index of the offending sample, or kNoSample
  std::uint8_t length = 0;                     ///< bytes of text used
  std::array<char, kMaxErrorText + 1> text{};  ///< NUL-terminated
};

/// What the intake knows beyond the cycle's status.
enum class IntakeState : std::uint8_t {
  empty,      ///< no path loaded
  receiving,  ///< samples arriving, validated so far
  validated,  ///< the whole path passed: START may be sent
  streaming,  ///< started while samples still arrive (or are generated)
  rejected,   ///< the validator refused the path
};

/// The state's name, a static string.
const char* to_string(IntakeState s);

/// STATUS, TELEMETRY and RUN_END: the controller's status and the intake's.
struct StatusMessage {
  ControllerStatus status;                  ///< the cycle's status
  IntakeState intake = IntakeState::empty;  ///< where the intake is
  std::uint32_t validated = 0;              ///< samples validated of the current path
  std::uint32_t credit = 0;                 ///< samples the server takes now (flow control)
  std::uint32_t token = 0;                  ///< token of the run this client started (RUN_END)
};

/// Payload of HELLO into out (at most cap bytes); its size, 0 when it does not fit.
std::size_t encode(const Hello& m, std::uint8_t* out, std::size_t cap);
/// Payload of HELLO_ACK; its size, 0 when it does not fit.
std::size_t encode(const HelloAck& m, std::uint8_t* out, std::size_t cap);
/// Payload of CELL_TEXT; its size, 0 when it does not fit.
std::size_t encode(const CellText& m, std::uint8_t* out, std::size_t cap);
/// Payload of PATH_BEGIN; its size, 0 when it does not fit.
std::size_t encode(const PathBegin& m, std::uint8_t* out, std::size_t cap);
/// Payload of PATH_SAMPLES; its size, 0 when it does not fit.
std::size_t encode(const PathSamples& m, std::uint8_t* out, std::size_t cap);
/// Payload of PATH_ARC; its size, 0 when it does not fit.
std::size_t encode(const PathArc& m, std::uint8_t* out, std::size_t cap);
/// Payload of PATH_PIPE_BRIDE; its size, 0 when it does not fit.
std::size_t encode(const PathPipeBride& m, std::uint8_t* out, std::size_t cap);
/// Payload of START/STOP/RESET_FAULT; its size, 0 when it does not fit.
std::size_t encode(const Token& m, std::uint8_t* out, std::size_t cap);
/// Payload of ACK; its size, 0 when it does not fit.
std::size_t encode(const Ack& m, std::uint8_t* out, std::size_t cap);
/// Payload of ERROR; its size, 0 when it does not fit.
std::size_t encode(const Error& m, std::uint8_t* out, std::size_t cap);
/// Payload of STATUS/TELEMETRY/RUN_END; its size, 0 when it does not fit.
std::size_t encode(const StatusMessage& m, std::uint8_t* out, std::size_t cap);
/// TELEMETRY_SUBSCRIBE and PATH_END carry one u32 too.
std::size_t encode_u32(std::uint32_t v, std::uint8_t* out, std::size_t cap);

/// HELLO from a payload of n bytes; false for a wrong size or an out-of-range field.
bool decode(const std::uint8_t* p, std::size_t n, Hello& m);
/// HELLO_ACK from a payload; false when malformed.
bool decode(const std::uint8_t* p, std::size_t n, HelloAck& m);
/// CELL_TEXT from a payload; false when malformed (count beyond kMaxCellChunk or the payload,
/// or a part that reaches past total).
bool decode(const std::uint8_t* p, std::size_t n, CellText& m);
/// PATH_BEGIN from a payload; false when malformed.
bool decode(const std::uint8_t* p, std::size_t n, PathBegin& m);
/// PATH_ARC from a payload; false when malformed (a count of 0 or beyond kMaxArcSegments, a
/// length that does not match it). The order of the segments is the validator's to judge.
bool decode(const std::uint8_t* p, std::size_t n, PathArc& m);
/// PATH_SAMPLES from a payload; false when malformed (count beyond the batch limit included).
bool decode(const std::uint8_t* p, std::size_t n, PathSamples& m);
/// PATH_PIPE_BRIDE from a payload; false when malformed.
bool decode(const std::uint8_t* p, std::size_t n, PathPipeBride& m);
/// START/STOP/RESET_FAULT from a payload; false when malformed.
bool decode(const std::uint8_t* p, std::size_t n, Token& m);
/// ACK from a payload; false when malformed.
bool decode(const std::uint8_t* p, std::size_t n, Ack& m);
/// ERROR from a payload; false when malformed.
bool decode(const std::uint8_t* p, std::size_t n, Error& m);
/// STATUS/TELEMETRY/RUN_END from a payload; false when malformed.
bool decode(const std::uint8_t* p, std::size_t n, StatusMessage& m);
/// A single u32 payload (TELEMETRY_SUBSCRIBE, PATH_END); false unless exactly four bytes.
bool decode_u32(const std::uint8_t* p, std::size_t n, std::uint32_t& v);

/// An Error with printf-style text, truncated to kMaxErrorText.
Error make_error(std::uint32_t sequence, ErrorCode code, std::uint32_t sample, const char* fmt, ...)
    __attribute__((format(printf, 4, 5)));
/// make_error with the arguments as a va_list (for callers that are variadic themselves).
Error make_error_v(std::uint32_t sequence, ErrorCode code, std::uint32_t sample, const char* fmt,
                   va_list ap);

}  // namespace arcsym::firmware::protocol
