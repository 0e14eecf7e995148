// The simulation's final pass, fed from a second thread: ahead of the cycles (one dependent
// chain, so they stay on the calling thread) the feeder constructs the trajectory rows, which is
// their memory's first touch, and takes the path's samples into a small ring. On this project's
// virtual machines the first touch of a fresh page costs several microseconds: the 7.8 MB of
// rows of one 280 s turn at 4 ms took 17 ms to construct and the path's samples 4 ms more,
// beside 25 ms of cycles, and neither depends on the cycles. The feeder starts off the CPU its
// creator runs on (when the process has another), so the two do not share one CPU while the
// scheduler gets round to separating them, and takes back the process's CPUs once it runs.
#pragma once

#include <sched.h>

#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

#include "simulation.hpp"
#include "weld_path.hpp"

namespace weldpath {

class PassFeeder {
 public:
  /// Rows and samples come in chunks of this many.
  static constexpr std::size_t kChunk = 512;

  /// Constructs `rows` (reserved to `count` first) to `count` rows on the feeder thread. The
  /// sample of cycle k (k < count - 1) is that of time (k % steps) dt on `path` in the base
  /// frame at `placement`, taken from `turn` when it is not null (one turn's samples,
  /// precomputed) and computed on the feeder thread otherwise. path, turn and rows must outlive
  /// the feeder.
  PassFeeder(const WeldPath& path, const arcsym::Pose& placement, double dt, std::size_t steps,
             const std::vector<arcsym::PathSample>* turn, std::vector<TrajectoryRow>& rows,
             std::size_t count);
  ~PassFeeder();
  PassFeeder(const PassFeeder&) = delete;
  PassFeeder& operator=(const PassFeeder&) = delete;

  /// Row k, constructed (waits for it). Calling thread only.
  TrajectoryRow& row(std::size_t k);
  /// The desired sample of cycle k (waits for it). Calling thread only, k never decreasing; the
  /// reference is good until a sample of a later chunk is asked for.
  const arcsym::PathSample& sample(std::size_t k);
  /// Waits for the feeder to finish; rethrows what it threw.
  void finish();

 private:
  static constexpr std::size_t kRingChunks = 4;
  static constexpr std::size_t kRing = kRingChunks * kChunk;
  static constexpr std::size_t kPopulateChunks = 16;  // rows' pages mapped this far ahead
  void run();
  /// Maps the rows' pages of chunks [chunk, chunk + chunks) (no byte changes).
  void populate(std::size_t chunk, std::size_t chunks);
  void wait(const std::atomic<std::size_t>& ready, std::size_t& known, std::size_t chunk);
  void stop();

  const WeldPath& path_;
  const arcsym::Pose placement_;
  const double dt_;
  const std::size_t steps_;
  const std::vector<arcsym::PathSample>* turn_;
  std::vector<TrajectoryRow>& rows_;
  const std::size_t count_;
  TrajectoryRow* base_ = nullptr;
  std::vector<arcsym::PathSample> ring_;  // the feeder's; the cycles read it through ring_base_
  arcsym::PathSample* ring_base_ = nullptr;
  std::atomic<std::size_t> rows_ready_{0};     // chunks of rows constructed
  std::atomic<std::size_t> samples_ready_{0};  // chunks of samples in the ring
  std::atomic<std::size_t> consumed_{0};       // sample chunks the cycles are done with
  std::atomic<bool> failed_{false};
  std::atomic<bool> moved_{false};  // kept off the creator's CPU; allowed_ holds the process's
  cpu_set_t allowed_{};
  std::exception_ptr error_;
  std::size_t known_rows_ = 0, known_samples_ = 0;
  std::size_t current_ = 0;  // the sample chunk the cycles are in
  std::thread thread_;
};

}  // namespace weldpath
