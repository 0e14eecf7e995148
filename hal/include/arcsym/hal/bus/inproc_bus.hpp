// An in-process CAN bus for host tests: a few endpoints, each a FrameTransport. A frame sent
// on one endpoint is queued, in order, on every other endpoint (like vcan, a sender does not
// receive its own frame). Queues are fixed rings; a full queue drops the frame and counts it.
// Deterministic, single-threaded, no heap.
#pragma once

#include <array>
#include <cstddef>

#include "arcsym/hal/transport.hpp"

namespace arcsym::hal {

class InprocBus;

class InprocEndpoint final : public FrameTransport {
 public:
  static constexpr std::size_t kDepth = 256;

  TxResult send(const canopen::Frame& f) override;
  RxResult receive(canopen::Frame& f) override;
  TransportCounters counters() const override { return counters_; }

  std::size_t pending() const { return count_; }
  // Test hook: make the next n sends fail with WouldBlock, as a full socket queue would.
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

class InprocBus {
 public:
  static constexpr std::size_t kMaxEndpoints = 4;

  InprocBus();
  InprocBus(const InprocBus&) = delete;
  InprocBus& operator=(const InprocBus&) = delete;

  InprocEndpoint& endpoint(std::size_t i) { return endpoints_[i < kMaxEndpoints ? i : 0]; }
  // Every frame that crossed the bus, for tests that inspect traffic (a bounded log).
  static constexpr std::size_t kLogDepth = 4096;
  std::size_t logged() const { return log_count_; }
  std::uint64_t total_frames() const { return total_; }
  const canopen::Frame& log_at(std::size_t i) const { return log_[i % kLogDepth]; }
  // Frames are logged into a ring; log_at(i) for i in [first_logged(), total_frames()).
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
