/// \file
/// What the cycle tells the rest of weldctl: state, progress, joints, margins, stop reasons,
/// cycle statistics. The cycle writes a snapshot every cycle; readers (intake server, telemetry,
/// logging) copy it through a sequence lock, never blocking the writer.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace arcsym::firmware {

/// The weld controller's state machine.
enum class ControllerState : std::uint8_t {
  boot,        ///< before the configuration is read
  configured,  ///< configuration valid, bus not yet up
  idle,        ///< drives enabled, holding position; a path may start
  running,     ///< approaching the path start or following the path
  stopping,    ///< controlled stop: decelerating to rest, then idle
  fault,       ///< quick-stopped after a fault; left only by restarting weldctl
};

/// The state's name ("running"), a static string.
const char* to_string(ControllerState s);

/// Why the last run ended (or none yet).
enum class StopReason : std::uint8_t {
  none,
  path_complete,        ///< normal end: holding the last pose
  operator_stop,        ///< STOP from a client
  joint_limit,          ///< a target would come within the margin of a joint limit
  velocity_limit,       ///< a joint rate beyond its limit
  acceleration_limit,   ///< a joint acceleration beyond its limit
  following_error,      ///< feedback too far from the command
  drive_fault,          ///< a drive reported a fault (EMCY or statusword)
  heartbeat_lost,       ///< a drive stopped answering
  singularity,          ///< the core's conditioning fell below the floor
  path_underrun,        ///< the path ring ran dry while the path was not finished
  bad_sample,           ///< a non-finite sample reached the cycle
  bus_error,            ///< the transport failed
  host_lost,            ///< the client streaming the path went before its end (intake's stop)
  shutdown,             ///< weldctl was told to exit (SIGTERM, SIGINT) during a run
  arc_not_established,  ///< the power source reported no arc within the ignition timeout
  arc_lost,             ///< the arc went out while welding
  arc_fault,            ///< the power source faulted or stopped answering
};

/// The reason's name ("joint limit"), a static string.
const char* to_string(StopReason r);

/// Reaction class of a stop reason: a controlled stop ramps the joints down along their
/// current motion; a quick stop tells the drives to stop by themselves (CiA 402 quick stop).
bool needs_quick_stop(StopReason r);

/// Cycle timing figures of weldctl's loop.
struct CycleStats {
  std::uint64_t cycles = 0;          ///< cycles run
  std::uint64_t overruns = 0;        ///< cycles whose work ran past the next deadline
  std::uint32_t latency_p50_ns = 0;  ///< wake-up latency percentiles from the histogram
  std::uint32_t latency_p99_ns = 0;  ///< wake-up latency, 99th percentile [ns]
  std::uint32_t latency_max_ns = 0;  ///< wake-up latency, largest [ns]
  std::uint32_t compute_p50_ns = 0;  ///< cycle work (feedback to publish)
  std::uint32_t compute_max_ns = 0;  ///< cycle work, largest [ns]
};

/// What the cycle publishes each cycle: state, progress, joints (commanded and actual, rad),
/// margins, errors and timing. Plain fixed-size data, copied without allocation.
struct ControllerStatus {
  ControllerState state = ControllerState::boot;  ///< the controller's state
  StopReason last_stop = StopReason::none;        ///< why the last run ended
  std::uint8_t fault_node = 0;        ///< CANopen node of the last drive fault (0: none, bus error)
  std::uint16_t fault_code = 0;       ///< its EMCY code; bus error: CAN error class (0: transport)
  std::uint32_t path_index = 0;       ///< samples executed of the current / last path
  std::uint32_t path_length = 0;      ///< samples in it (0 when streaming without a length)
  std::uint32_t approach_cycles = 0;  ///< cycles of the current / last run's move to its start
  std::uint32_t path_cycles = 0;      ///< cycles of it that followed (or tried) a path sample
  std::array<double, 6> theta{};      ///< commanded joint positions [rad]
  std::array<double, 6> actual{};     ///< drive feedback [rad]
  std::array<double, 6> margin{};     ///< distance of the command to the nearer limit [rad]
  double virtual_joint = 0.0;         ///< theta7 [rad]
  double position_error_m = 0.0;      ///< tip error of the core's model this cycle
  double max_position_error_m = 0.0;  ///< over the current / last path
  double axis_error_rad = 0.0;        ///< tool-axis error of the core's model this cycle [rad]
  double rcond = 0.0;                 ///< conditioning figure of the core's solve this cycle
  CycleStats stats;                   ///< cycle timing
  std::uint64_t heap_allocations = 0;  ///< since the cycle started (must stay 0)
  std::uint64_t ring_underruns = 0;    ///< cycles that found the path ring empty while a path ran
  std::uint32_t last_token = 0;        ///< token of the last command the cycle took
  std::uint8_t arc_state = 0;          ///< the arc's sequence (ArcState)
  double arc_current_a = 0.0;          ///< welding current the power source reported [A]
  std::uint32_t arc_hold_cycles = 0;   ///< cycles the current / last run waited for the arc
  std::uint32_t arcs_established = 0;  ///< arcs struck in the current / last run
};

/// Single writer (the cycle), many readers; a reader retries while a write is in progress.
class StatusBoard {
 public:
  /// The cycle's side: publishes s (never blocks, allocates or throws).
  void publish(const ControllerStatus& s) {
    publish_begin();
    publish_end(s);
  }

  /// publish()'s first half, for a test to stop after: from here every read() fails, as it
  /// does while the cycle's thread is stalled inside a publish (a preempted vCPU), until
  /// publish_end().
  void publish_begin() {
    const std::uint32_t v = seq_.load(std::memory_order_relaxed);
    seq_.store(v + 1, std::memory_order_relaxed);  // odd: writing
    std::atomic_thread_fence(std::memory_order_release);
  }
  /// publish()'s second half: writes s and completes the publish publish_begin() opened.
  void publish_end(const ControllerStatus& s) {
    data_ = s;
    std::atomic_thread_fence(std::memory_order_release);
    seq_.store(seq_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }

  /// Copies a consistent snapshot; false if 64 attempts all collided with writes.
  bool read(ControllerStatus& out) const {
    for (int attempt = 0; attempt < 64; ++attempt) {
      const std::uint32_t before = seq_.load(std::memory_order_acquire);
      if (before & 1U) continue;
      std::atomic_thread_fence(std::memory_order_acquire);
      out = data_;
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) == before) return true;
    }
    return false;
  }

 private:
  std::atomic<std::uint32_t> seq_{0};
  ControllerStatus data_{};
};

}  // namespace arcsym::firmware
