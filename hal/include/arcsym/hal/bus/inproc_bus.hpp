/// \file
/// An in-process CAN bus for host tests: a few endpoints, each a FrameTransport. A frame sent
/// on one endpoint is queued, in order, on every other endpoint (like vcan, a sender does not
/// receive its own frame). Queues are fixed rings; a full queue drops the frame and counts it.
/// Deterministic, single-threaded, no heap.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <cstddef>

#include "arcsym/hal/transport.hpp"

namespace arcsym::hal {

class InprocBus;

/// One node's port on an InprocBus: a FrameTransport whose sends reach every other endpoint of the
/// bus and whose receives come from a fixed ring of kDepth frames. No heap, no exceptions, no
/// blocking.
class InprocEndpoint final : public FrameTransport {
 public:
  /// frames an endpoint can hold before its sender gets WouldBlock
  static constexpr std::size_t kDepth = 256;

  /// Delivers f to every other endpoint of the bus; WouldBlock when one is full or refusal is set.
  TxResult send(const canopen::Frame& f) override;
  /// The oldest frame queued for this endpoint, or Empty.
  RxResult receive(canopen::Frame& f) override;
  /// Frames sent, refused and received so far.
  TransportCounters counters() const override { return counters_; }

  /// Frames queued for this endpoint.
  std::size_t pending() const { return count_; }
  /// Test hook: make the next n sends fail with WouldBlock, as a full socket queue would.
  void refuse_next_sends(std::size_t n) { refuse_ = n; }

 private:
  friend class InprocBus;
  bool push(const canopen::Frame& f);

  InprocBus* bus_ = nullptr;
  std::array<canopen::Frame, kDepth> ring_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::size_t refuse_ = 0;
  TransportCounters counters_{};
};

/// An in-process CAN bus for host tests: up to kMaxEndpoints endpoints (a master, the drive
/// emulator, a listener) exchanging frames without sockets, with a bounded log of the traffic.
/// Fixed storage, no heap; not thread-safe (one thread drives all endpoints).
class InprocBus {
 public:
  static constexpr std::size_t kMaxEndpoints = 4;  ///< endpoints the bus has

  InprocBus();
  InprocBus(const InprocBus&) = delete;
  InprocBus& operator=(const InprocBus&) = delete;

  /// Endpoint i (0 <= i < kMaxEndpoints; an index out of range gives endpoint 0).
  InprocEndpoint& endpoint(std::size_t i) { return endpoints_[i < kMaxEndpoints ? i : 0]; }
  /// Every frame that crossed the bus, for tests that inspect traffic (a bounded log).
  static constexpr std::size_t kLogDepth = 4096;
  /// Frames held in the log (at most kLogDepth).
  std::size_t logged() const { return log_count_; }
  /// Frames that crossed the bus since it was made.
  std::uint64_t total_frames() const { return total_; }
  /// Logged frame number i (see first_logged()).
  const canopen::Frame& log_at(std::size_t i) const { return log_[i % kLogDepth]; }
  /// Frames are logged into a ring; log_at(i) for i in [first_logged(), total_frames()).
  std::uint64_t first_logged() const { return total_ - log_count_; }

 private:
  friend class InprocEndpoint;
  void broadcast(const InprocEndpoint* from, const canopen::Frame& f);

  std::array<InprocEndpoint, kMaxEndpoints> endpoints_{};
  std::array<canopen::Frame, kLogDepth> log_{};
  std::size_t log_count_ = 0;
  std::uint64_t total_ = 0;
};

}  // namespace arcsym::hal
