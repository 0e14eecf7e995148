// The simulation's final pass, fed from a second thread: ahead of the cycles (one dependent
// chain, so they stay on the calling thread) the feeder constructs the trajectory rows, which is
// their memory's first touch, and takes the path's samples into a ring of chunks. On this
// project's virtual machines the first touch of a fresh page costs several microseconds (the
// 7.8 MB of rows of one 280 s turn at 4 ms took 17 ms to construct, the path's samples 4 ms more,
// beside 26 ms of cycles), and both are independent of the cycles.
#pragma once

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
  /// Rows come in chunks of this many.
  static constexpr std::size_t kChunk = 2048;

  /// Constructs `rows` (reserved to `count` first) to `count` rows on the feeder thread. The
  /// samples of cycle k are those of time (k % steps) dt on `path` in the base frame at
  /// `placement`, taken from `turn` when it is not null (one turn's samples, precomputed) and
  /// computed on the feeder thread otherwise. path, turn and rows must outlive the feeder.
  PassFeeder(const WeldPath& path, const arcsym::Pose& placement, double dt, std::size_t steps,
             const std::vector<arcsym::PathSample>* turn, std::vector<TrajectoryRow>& rows,
             std::size_t count);
  ~PassFeeder();
  PassFeeder(const PassFeeder&) = delete;
  PassFeeder& operator=(const PassFeeder&) = delete;

  /// Row k, constructed (waits for its chunk). Calling thread only, k increasing.
  TrajectoryRow& row(std::size_t k);
  /// The desired sample of cycle k (waits for its chunk); valid until sample(k + kChunk * 2) is
  /// asked for. Calling thread only, k increasing, k < count - 1.
  const arcsym::PathSample& sample(std::size_t k);
  /// Waits for the feeder to finish; rethrows what it threw.
  void finish();

 private:
  static constexpr std::size_t kRingChunks = 3;
  void run();
  void wait_for(std::size_t chunk);

  const WeldPath& path_;
  const arcsym::Pose placement_;
  const double dt_;
  const std::size_t steps_;
  const std::vector<arcsym::PathSample>* turn_;
  std::vector<TrajectoryRow>& rows_;
  const std::size_t count_;
  TrajectoryRow* base_;
  std::vector<arcsym::PathSample> ring_;
  std::atomic<std::size_t> ready_{0};     // chunks whose rows and samples are in place
  std::atomic<std::size_t> consumed_{0};  // chunks the cycles are done with
  std::atomic<bool> failed_{false};
  std::exception_ptr error_;
  std::size_t known_ready_ = 0;
  std::size_t current_ = 0;  // the chunk the cycles are in
  std::thread thread_;
};

}  // namespace weldpath
