/// \file
/// The queue behind a bus's next_fault(): fault events in the order the bus saw them, in fixed
/// storage. One thread (the cycle's) pushes and pops. Real time: never allocates or throws.
#pragma once

#include <array>
#include <cstddef>

#include "arcsym/hal/drive_bus.hpp"

namespace arcsym::hal {

/// A fixed-capacity FIFO of fault events: the oldest comes out first; a full queue refuses the
/// newest (the bus counts it in BusCounters::faults_dropped).
class FaultQueue {
 public:
  /// Events held at most.
  static constexpr std::size_t kCapacity = 32;

  /// Appends e; false when the queue is full (e is dropped).
  bool push(const FaultEvent& e) {
    if (count_ == kCapacity) return false;
    events_[(head_ + count_) % kCapacity] = e;
    ++count_;
    return true;
  }

  /// The oldest event into out, removed; false when the queue is empty.
  bool pop(FaultEvent& out) {
    if (count_ == 0) return false;
    out = events_[head_];
    head_ = (head_ + 1) % kCapacity;
    --count_;
    return true;
  }

  /// Events held.
  std::size_t size() const { return count_; }

 private:
  std::array<FaultEvent, kCapacity> events_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

}  // namespace arcsym::hal
