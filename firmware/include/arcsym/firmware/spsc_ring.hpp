/// \file
/// SpscRing: the one fixed-capacity single-producer / single-consumer queue between weldctl's
/// threads (path samples from the intake to the cycle, log and trace records from the cycle to
/// their writers). Lock-free and wait-free on both sides; the slots are part of the object, so
/// the caller owns the storage.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>

namespace arcsym::firmware {

/// Single producer, single consumer, fixed capacity (a power of two). push and pop are each
/// called from one thread only; size and free_slots from either.
template <typename T, std::size_t Capacity>
class SpscRing {
  static_assert(Capacity > 0 && (Capacity & (Capacity - 1)) == 0,
                "capacity must be a power of two");

 public:
  /// Entries the ring holds at most.
  static constexpr std::size_t capacity() { return Capacity; }

  /// Producer: queues v; false when the ring is full (v is not queued).
  bool push(const T& v) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == Capacity) return false;
    slots_[head & (Capacity - 1)] = v;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer: the oldest entry into out; false when the ring is empty.
  bool pop(T& out) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = slots_[tail & (Capacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Either side: entries queued now (a snapshot).
  std::size_t size() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  /// Either side: entries that fit now (a snapshot).
  std::size_t free_slots() const { return Capacity - size(); }

  /// Consumer side only, with the producer quiescent: drop everything queued.
  void clear() { tail_.store(head_.load(std::memory_order_acquire), std::memory_order_release); }

 private:
  std::array<T, Capacity> slots_{};
  alignas(64) std::atomic<std::size_t> head_{0};  // written by the producer only
  alignas(64) std::atomic<std::size_t> tail_{0};  // written by the consumer only
};

}  // namespace arcsym::firmware
