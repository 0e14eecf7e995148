#include "pass_feeder.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

namespace weldpath {

namespace {
constexpr std::size_t kDone = static_cast<std::size_t>(-1) / 2;  // "every chunk is consumed"

/// Keeps `thread` off the CPU the calling thread runs on, when the process may use another, and
/// returns whether it did. A new thread here often starts on its creator's CPU and shares it
/// until the scheduler's balancing moves one of them, a tick or more later (about 3.5 ms measured
/// here): the cycles waited for their first rows that long, then ran at half speed beside the
/// feeder. `allowed` receives the process's CPUs, for the feeder to take back once it runs.
bool away_from_caller(std::thread& thread, cpu_set_t& allowed) {
  const int here = sched_getcpu();
  if (here < 0 || sched_getaffinity(0, sizeof allowed, &allowed) != 0) return false;
  if (CPU_COUNT(&allowed) < 2 || !CPU_ISSET(here, &allowed)) return false;
  cpu_set_t elsewhere = allowed;
  CPU_CLR(here, &elsewhere);
  return pthread_setaffinity_np(thread.native_handle(), sizeof elsewhere, &elsewhere) == 0;
}
}  // namespace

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
  if (turn_) samples_ready_.store(kDone);
  thread_ = std::thread([this] { run(); });
  moved_.store(away_from_caller(thread_, allowed_), std::memory_order_release);
}

PassFeeder::~PassFeeder() {
  stop();
}

void PassFeeder::stop() {
  if (!thread_.joinable()) return;
  consumed_.store(kDone, std::memory_order_release);  // no ring slot is waited for any more
  thread_.join();
}

void PassFeeder::populate(std::size_t chunk, std::size_t chunks) {
#ifdef MADV_POPULATE_WRITE
  // Raw storage inside the reserved capacity, page-aligned outwards: the kernel maps it in one
  // call (here about a tenth of what the first touches cost page by page); it changes no byte,
  // so it needs no ordering with the cycles' writes. A kernel without it refuses; nothing else
  // depends on it.
  const std::uintptr_t page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto from = reinterpret_cast<std::uintptr_t>(base_ + std::min(count_, chunk * kChunk));
  const auto to =
      reinterpret_cast<std::uintptr_t>(base_ + std::min(count_, (chunk + chunks) * kChunk));
  const std::uintptr_t start = from / page * page, end = (to + page - 1) / page * page;
  if (end > start) madvise(reinterpret_cast<void*>(start), end - start, MADV_POPULATE_WRITE);
#else
  (void)chunk, (void)chunks;
#endif
}

void PassFeeder::run() {
  try {
    if (!turn_) {
      ring_.reserve(kRing);  // constructed chunk by chunk as the first pass reaches it
      ring_base_ = ring_.data();
    }
    const std::size_t chunks = (count_ + kChunk - 1) / kChunk;
    const std::size_t sample_chunks = turn_ ? 0 : (count_ - 1 + kChunk - 1) / kChunk;
    std::size_t rows_done = 0, samples_done = 0;
    while (rows_done < chunks || samples_done < sample_chunks) {
      // Samples first while a ring slot is free (the cycles need them in order), rows otherwise:
      // the rows run as far ahead as they can.
      // The first rows come first: the cycles cannot start without them.
      if (rows_done > 0 && samples_done < sample_chunks &&
          samples_done < kRingChunks + consumed_.load(std::memory_order_acquire)) {
        if (ring_.size() < kRing) ring_.resize(std::min(kRing, (samples_done + 1) * kChunk));
        const std::size_t end = std::min(count_ - 1, (samples_done + 1) * kChunk);
        for (std::size_t k = samples_done * kChunk; k < end; ++k)
          ring_base_[k % kRing] = arcsym::to_base_frame(
              placement_, path_.sample(static_cast<double>(k % steps_) * dt_));
        samples_ready_.store(++samples_done, std::memory_order_release);
      } else if (rows_done < chunks) {
        // The first chunk's pages alone first (the cycles are waiting for it: mapping a whole
        // window took 0.4-0.9 ms here), then a window at a time ahead of the rows.
        if (rows_done == 0)
          populate(0, 1);
        else if (rows_done % kPopulateChunks == 1)
          populate(rows_done, kPopulateChunks);
        rows_.resize(std::min(count_, (rows_done + 1) * kChunk));
        rows_ready_.store(++rows_done, std::memory_order_release);
        // Running apart from the cycles now: free to go wherever the scheduler finds room.
        if (rows_done == 1 && moved_.load(std::memory_order_acquire))
          pthread_setaffinity_np(pthread_self(), sizeof allowed_, &allowed_);
      } else {
        std::this_thread::yield();
      }
    }
  } catch (...) {
    error_ = std::current_exception();
    failed_.store(true, std::memory_order_release);
  }
}

void PassFeeder::wait(const std::atomic<std::size_t>& ready, std::size_t& known,
                      std::size_t chunk) {
  while (known <= chunk) {
    known = ready.load(std::memory_order_acquire);
    if (known > chunk) return;
    if (failed_.load(std::memory_order_acquire)) {
      finish();  // rethrows the feeder's error
      throw std::logic_error("the simulation's feeder failed without an error");
    }
    std::this_thread::yield();
  }
}

TrajectoryRow& PassFeeder::row(std::size_t k) {
  wait(rows_ready_, known_rows_, k / kChunk);
  return base_[k];
}

const arcsym::PathSample& PassFeeder::sample(std::size_t k) {
  const std::size_t chunk = k / kChunk;
  if (turn_) return (*turn_)[k % steps_];
  if (chunk > current_) {  // the cycles are done with every chunk before this one
    current_ = chunk;
    consumed_.store(chunk, std::memory_order_release);
  }
  wait(samples_ready_, known_samples_, chunk);
  return ring_base_[k % kRing];
}

void PassFeeder::finish() {
  stop();
  if (error_) std::rethrow_exception(error_);
}

}  // namespace weldpath
