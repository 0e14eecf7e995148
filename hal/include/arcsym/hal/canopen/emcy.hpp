/// \file
/// EMCY consumer (CiA 301 7.2.7) for one node: decodes the node's emergency messages and keeps
/// whether an error is active (an error code other than 0x0000 "error reset / no error").
/// A value type the caller owns, one per watched node.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <cstdint>

#include "arcsym/hal/canopen/codec.hpp"

namespace arcsym::hal::canopen {

/// What an EMCY frame meant to the consumer.
enum class EmcyRx : std::uint8_t {
  Malformed,  // not a valid EMCY frame
  Reset,      // error code 0x0000: the node's errors are gone
  Error,      // a new error: its code and register are in the message
};

/// Watches one node's EMCY messages: a new error or the error reset. No heap, no exceptions.
class EmcyConsumer {
 public:
  /// Forgets any active error.
  void reset() { active_ = false; }
  /// Decodes an EMCY frame of the node into out and says what it meant.
  EmcyRx on_frame(const Frame& f, Emcy& out);
  /// True while the node has an error it has not reset.
  bool active() const { return active_; }

 private:
  bool active_ = false;
};

}  // namespace arcsym::hal::canopen
