/// \file
/// PathRing: the fixed-capacity single-producer / single-consumer queue of path samples between
/// the intake thread (producer: validated samples, one per control cycle) and the cycle
/// (consumer: one sample per period). Lock-free, no heap, wait-free on both sides.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "arcsym/path_sample.hpp"

namespace arcsym::firmware {

/// One cycle's worth of path: the desired frame and twist (robot base frame) and the index of
/// the sample in its path (for progress and telemetry).
struct RingSample {
  PathSample sample;        ///< the desired frame and twist (robot base frame)
  std::uint32_t index = 0;  ///< index of the sample in its path
  bool last = false;        ///< the path's final sample: after it the robot holds position
};

template <std::size_t Capacity>
/// Single-producer single-consumer ring of path samples between the intake and the cycle: fixed
/// capacity (a power of two), lock-free, never allocates, blocks or throws.
class PathRing {
  static_assert((Capacity & (Capacity - 1)) == 0, "capacity must be a power of two");

 public:
  /// Samples the ring holds at most.
  static constexpr std::size_t capacity() { return Capacity; }

  /// Producer: false when full (the caller applies flow control and retries later).
  bool push(const RingSample& s) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == Capacity) return false;
    slots_[head & (Capacity - 1)] = s;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer: false when empty (an underrun if a path is running).
  bool pop(RingSample& out) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = slots_[tail & (Capacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Either side: samples queued now (a snapshot).
  std::size_t size() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  /// Either side: samples that fit now (a snapshot).
  std::size_t free_slots() const { return Capacity - size(); }

  /// Consumer side only, with the producer quiescent (between paths): drop everything.
  void clear() { tail_.store(head_.load(std::memory_order_acquire), std::memory_order_release); }

 private:
  std::array<RingSample, Capacity> slots_{};
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
};

/// The ring weldctl uses: 4096 cycles = 16.4 s of path at 4 ms.
inline constexpr std::size_t kPathRingCapacity = 4096;
/// The path ring weldctl uses.
using WeldPathRing = PathRing<kPathRingCapacity>;

}  // namespace arcsym::firmware
