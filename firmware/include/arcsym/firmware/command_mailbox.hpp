/// \file
/// Commands from the intake thread to the cycle: one pending command at a time, taken by the
/// cycle at its next period. Lock-free; the intake sees the outcome in the StatusBoard.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <atomic>
#include <cstdint>

#include "arcsym/firmware/controller_status.hpp"
#include "arcsym/kinematics/types.hpp"

namespace arcsym::firmware {

/// A command from the intake to the cycle.
enum class Command : std::uint8_t {
  none,
  start,  ///< begin the path queued in the ring (only from idle)
  stop,   ///< controlled stop of the running path
  // No reset: a fault is left only by restarting weldctl (the intake refuses RESET_FAULT).
};

/// A command and its arguments, as the intake posts it.
struct CommandRequest {
  Command command = Command::none;  ///< what to do
  std::uint32_t path_length = 0;    ///< start: samples in the path (0: streamed, ends at `last`)
  std::uint32_t token = 0;          ///< echoed in the status so a client can match its request
  /// start: the configuration (six joints + virtual joint) at the path's first pose, solved by
  /// the intake's validation from the current command; the cycle moves there first (joint-space
  /// approach at the configured speed), then follows the ring's samples from it.
  Vec7 start_theta = Vec7::Zero();
  /// stop: why (operator_stop, host_lost or shutdown; anything else counts as operator_stop).
  StopReason reason = StopReason::operator_stop;
};

/// One-slot, lock-free mailbox from the intake thread to the cycle: post() and take() never block,
/// allocate or throw.
class CommandMailbox {
 public:
  /// Intake side: false if the previous command has not been taken yet.
  bool post(const CommandRequest& r) {
    if (full_.load(std::memory_order_acquire)) return false;
    request_ = r;
    full_.store(true, std::memory_order_release);
    return true;
  }
  /// Cycle side.
  bool take(CommandRequest& out) {
    if (!full_.load(std::memory_order_acquire)) return false;
    out = request_;
    full_.store(false, std::memory_order_release);
    return true;
  }

 private:
  std::atomic<bool> full_{false};
  CommandRequest request_{};
};

}  // namespace arcsym::firmware
