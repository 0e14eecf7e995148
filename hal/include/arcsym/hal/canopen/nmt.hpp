/// \file
/// NMT master side (CiA 301 7.2.8): the node-control commands, the heartbeat consumer that
/// watches one remote node, and the heartbeat producer with which the master announces itself
/// on 0x700 + its own node id, so that a drive whose heartbeat consumer (0x1016) watches the
/// master notices a silent master and stops on its own. Value types; the caller owns them and
/// sends the frames they hand out.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <cstdint>

#include "arcsym/hal/canopen/codec.hpp"

namespace arcsym::hal::canopen {

/// Watches one node's heartbeat. Armed once the node's producer is configured (from then on
/// its absence is a loss); a loss is reported once and stays until reset().
class HeartbeatConsumer {
 public:
  /// Back to the state before arm(): unarmed, nothing seen, not lost.
  void reset() { *this = HeartbeatConsumer{}; }
  /// The node's producer time is configured: monitoring starts now.
  void arm(std::int64_t now);
  /// A heartbeat or boot-up message from the node.
  void on_heartbeat(NmtState s, std::int64_t now);
  /// True once, when the node has been silent for longer than limit_ns; silence_ns is then how
  /// long it was silent.
  bool expired(std::int64_t now, std::int64_t limit_ns, std::int64_t& silence_ns);

  bool booted() const { return booted_; }  ///< a boot-up message was seen
  /// The node's producer is configured and being watched.
  bool armed() const { return armed_; }
  bool seen() const { return seen_; }  ///< a heartbeat arrived since arm()
  /// The node was declared lost (stays until reset()).
  bool lost() const { return lost_; }
  /// The NMT state of the node's last heartbeat.
  NmtState state() const { return state_; }

 private:
  bool booted_ = false;
  bool armed_ = false;
  bool seen_ = false;
  bool lost_ = false;
  NmtState state_ = NmtState::BootUp;
  std::int64_t last_ns_ = 0;
};

/// The master's own heartbeat: state Operational every period, from start() until stop().
class HeartbeatProducer {
 public:
  /// period_ms 0 leaves the producer off. The first heartbeat is due at once.
  void start(std::uint8_t node, std::uint16_t period_ms, std::int64_t now);
  /// Stops the producer (no more heartbeats).
  void stop() { period_ns_ = 0; }
  /// True when a heartbeat is due; written to out. One per call at most: after a stall the
  /// next one is a period after now, never a burst.
  bool poll(std::int64_t now, Frame& out);
  /// True between start() with a period and stop().
  bool running() const { return period_ns_ > 0; }

 private:
  std::uint8_t node_ = 0;
  std::int64_t period_ns_ = 0;
  std::int64_t next_ns_ = 0;
};

}  // namespace arcsym::hal::canopen
