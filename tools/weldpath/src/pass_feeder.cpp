#include "pass_feeder.hpp"

#include <algorithm>
#include <stdexcept>

namespace weldpath {

PassFeeder::PassFeeder(const WeldPath& path, const arcsym::Pose& placement, double dt,
                       std::size_t steps, const std::vector<arcsym::PathSample>* turn,
                       std::vector<TrajectoryRow>& rows, std::size_t count)
    : path_(path),
      placement_(placement),
      dt_(dt),
      steps_(steps),
      turn_(turn),
      rows_(rows),
      count_(count) {
  rows_.clear();
  rows_.reserve(count_);
  base_ = rows_.data();  // stays: the feeder's resizes never go past the reserved capacity
  if (!turn_) ring_.resize(kRingChunks * kChunk);
  thread_ = std::thread([this] { run(); });
}

PassFeeder::~PassFeeder() {
  if (thread_.joinable()) {
    consumed_.store(static_cast<std::size_t>(-1) / 2, std::memory_order_release);  // unblock it
    thread_.join();
  }
}

void PassFeeder::run() {
  try {
    const std::size_t chunks = (count_ + kChunk - 1) / kChunk;
    for (std::size_t c = 0; c < chunks; ++c) {
      rows_.resize(std::min(count_, (c + 1) * kChunk));
      if (!turn_) {
        // Its ring slot is free once the cycles are past chunk c - kRingChunks.
        while (c >= kRingChunks + consumed_.load(std::memory_order_acquire))
          std::this_thread::yield();
        const std::size_t end = std::min(count_ - 1, (c + 1) * kChunk);
        for (std::size_t k = c * kChunk; k < end; ++k)
          ring_[k % ring_.size()] = arcsym::to_base_frame(
              placement_, path_.sample(static_cast<double>(k % steps_) * dt_));
      }
      ready_.store(c + 1, std::memory_order_release);
    }
  } catch (...) {
    error_ = std::current_exception();
    failed_.store(true, std::memory_order_release);
  }
}

void PassFeeder::wait_for(std::size_t chunk) {
  while (known_ready_ <= chunk) {
    if (failed_.load(std::memory_order_acquire)) {
      finish();  // rethrows
      throw std::runtime_error("the simulation's feeder stopped");
    }
    known_ready_ = ready_.load(std::memory_order_acquire);
    if (known_ready_ <= chunk) std::this_thread::yield();
  }
}

TrajectoryRow& PassFeeder::row(std::size_t k) {
  wait_for(k / kChunk);
  return base_[k];
}

const arcsym::PathSample& PassFeeder::sample(std::size_t k) {
  const std::size_t chunk = k / kChunk;
  if (chunk > current_) {  // the cycles are done with every chunk before this one
    current_ = chunk;
    consumed_.store(chunk, std::memory_order_release);
  }
  wait_for(chunk);
  return turn_ ? (*turn_)[k % steps_] : ring_[k % ring_.size()];
}

void PassFeeder::finish() {
  if (thread_.joinable()) {
    consumed_.store(static_cast<std::size_t>(-1) / 2, std::memory_order_release);
    thread_.join();
  }
  if (error_) std::rethrow_exception(error_);
}

}  // namespace weldpath
