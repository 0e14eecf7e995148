/// \file
/// SDO client (CiA 301 7.2.4) for one server node: one transfer at a time, expedited download
/// and upload, segmented upload into a buffer the caller owns (for values longer than four
/// bytes, such as the device name 0x1008), a timeout per frame and a bounded number of
/// attempts (each attempt restarts the transfer from its initiate request).
///
/// Frames go out through the return values: the caller sends what start/poll/on_frame hand it,
/// so the client needs no transport and no clock of its own. No heap, no loops but fixed ones.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <cstddef>
#include <cstdint>

#include "arcsym/hal/canopen/codec.hpp"

namespace arcsym::hal::canopen {

/// Where the client's current transfer stands.
enum class SdoClientState : std::uint8_t {
  Idle,      // nothing started (or cancelled)
  Busy,      // a request is outstanding
  Done,      // finished: value() / length() hold the result
  Aborted,   // the server aborted (or the client did, on a protocol error): abort_code()
  TimedOut,  // no answer after the configured attempts
};

/// What on_frame() did with a frame.
enum class SdoRx : std::uint8_t {
  Ignored,   // not for this transfer (stale answer, other node, nothing outstanding)
  Consumed,  // taken; the state may have changed
  Reply,     // taken, and the caller must send the frame written to `reply`
};

/// SDO client for one server (drive): one transfer at a time, expedited downloads and uploads and
/// the segmented upload, with timeouts and retries. Fixed storage; never allocates, never blocks
/// (the caller sends the frames it returns and polls for timeouts).
class SdoClient {
 public:
  /// Sets the server's node id, the answer timeout [ns] and the attempts per transfer; cancels any
  /// transfer.
  void init(std::uint8_t node, std::int64_t timeout_ns, std::uint8_t attempts);

  /// Expedited download of 1..4 bytes; returns the request to send.
  Frame download(std::uint16_t index, std::uint8_t subindex, std::uint32_t value, std::uint8_t size,
                 std::int64_t now);
  /// Upload of a value of up to four bytes (expedited, or segmented by the server's choice).
  Frame upload(std::uint16_t index, std::uint8_t subindex, std::int64_t now);
  /// Upload of any length into buffer[0..capacity); bytes beyond capacity are received and
  /// counted but not stored (truncated() says so).
  Frame upload(std::uint16_t index, std::uint8_t subindex, std::uint8_t* buffer,
               std::size_t capacity, std::int64_t now);

  /// A frame from the server (0x580 + node).
  SdoRx on_frame(const Frame& f, std::int64_t now, Frame& reply);
  /// Timeouts: true when a retry was started and its request written to `retry`.
  bool poll(std::int64_t now, Frame& retry);
  /// Abandons the current transfer without telling the server.
  void cancel() { state_ = SdoClientState::Idle; }

  /// The transfer's state.
  SdoClientState state() const { return state_; }
  /// True while a request is outstanding.
  bool busy() const { return state_ == SdoClientState::Busy; }
  /// Index of the current or last transfer's object.
  std::uint16_t index() const { return index_; }
  /// Sub-index of the current or last transfer's object.
  std::uint8_t subindex() const { return subindex_; }
  /// True when the current or last transfer is an upload.
  bool is_upload() const { return upload_; }
  /// True when the server chose a segmented upload.
  bool segmented() const { return segmented_; }
  /// Attempts made for the current transfer.
  std::uint8_t tries() const { return tries_; }
  std::uint32_t value() const { return value_; }       ///< upload: the first four bytes, LE
  std::uint32_t written() const { return written_; }   ///< download: the value sent
  std::uint32_t abort_code() const { return abort_; }  ///< when Aborted
  /// True when the client aborted the transfer (a protocol error of the server).
  bool aborted_by_client() const { return client_abort_; }
  std::size_t length() const { return length_; }  ///< upload: bytes the server sent
  /// True when an upload sent more bytes than the buffer held.
  bool truncated() const { return length_ > capacity_; }

 private:
  Frame initiate(std::int64_t now);
  Frame client_abort(std::uint32_t code);
  void store(const std::uint8_t* p, std::size_t n);

  std::uint8_t node_ = 0;
  std::int64_t timeout_ns_ = 0;
  std::uint8_t attempts_ = 1;
  SdoClientState state_ = SdoClientState::Idle;
  bool upload_ = false;
  bool segmented_ = false;
  bool toggle_ = false;
  bool client_abort_ = false;
  std::uint16_t index_ = 0;
  std::uint8_t subindex_ = 0;
  std::uint8_t size_ = 0;
  std::uint8_t tries_ = 0;
  std::uint32_t written_ = 0;
  std::uint32_t value_ = 0;
  std::uint32_t abort_ = 0;
  std::uint32_t indicated_ = 0;  // segmented: size the server announced (0: not indicated)
  std::int64_t deadline_ns_ = 0;
  std::uint8_t* buffer_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t length_ = 0;
  std::uint8_t scratch_[4] = {0, 0, 0, 0};  // the buffer of a plain upload()
};

}  // namespace arcsym::hal::canopen
