// The weldpath side of the intake protocol: one TCP connection to weldctl, frames out with
// consecutive sequence numbers, frames in with a timeout. Host code: errors are exceptions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "arcsym/firmware/protocol_auth.hpp"
#include "arcsym/firmware/protocol_messages.hpp"

namespace weldpath {

struct Frame {
  arcsym::firmware::protocol::MsgType type = arcsym::firmware::protocol::MsgType::error;
  std::uint32_t sequence = 0;
  std::vector<std::uint8_t> payload;

  /// Decodes the payload as M; throws when it does not fit M.
  template <class M>
  M as() const;
};

class IntakeClient {
 public:
  /// "HOST:PORT" (HOST a name or IPv4 address). Throws std::runtime_error when it cannot connect.
  /// With a key file (`--key`), the key handshake runs at once (protocol_auth.hpp): the server
  /// must prove the key too, and every frame after it is sealed and checked.
  explicit IntakeClient(const std::string& host_port, int timeout_ms = 5000,
                        const std::string& key_file = "");
  ~IntakeClient();
  IntakeClient(const IntakeClient&) = delete;
  IntakeClient& operator=(const IntakeClient&) = delete;

  /// HELLO, and the server's HELLO_ACK (its cycle, ring, limits); throws on an ERROR.
  arcsym::firmware::protocol::HelloAck hello(const std::string& name = "weldpath");

  template <class M>
  void send(arcsym::firmware::protocol::MsgType type, const M& m) {
    std::uint8_t payload[arcsym::firmware::protocol::kMaxPayload];
    send_payload(type, payload, arcsym::firmware::protocol::encode(m, payload, sizeof payload));
  }
  void send_u32(arcsym::firmware::protocol::MsgType type, std::uint32_t v);
  void send_payload(arcsym::firmware::protocol::MsgType type, const std::uint8_t* p, std::size_t n);

  /// The next frame; false on timeout. Throws when the connection closes or the server's
  /// bytes are not frames.
  bool receive(Frame& f, int timeout_ms);

  /// The next frame that is not TELEMETRY, within timeout_ms; throws on timeout.
  Frame reply(int timeout_ms);

 private:
  int fd_ = -1;
  std::uint32_t seq_ = 1;
  std::vector<std::uint8_t> buf_;
  std::string peer_;
  bool sealed_ = false;  ///< past the key handshake: frames carry tags
  arcsym::firmware::protocol::HmacKey session_;
  std::uint32_t peer_seq_ = 0;  ///< the server's next sequence number once sealed

  void authenticate(const std::string& key_file);
  void send_frame(const std::uint8_t* frame, std::size_t len);
};

/// "HOST:PORT" -> host, port; throws naming `what` on a bad value.
void split_host_port(const std::string& text, std::string& host, std::uint16_t& port);

/// An ERROR as one line: "path rejected: sample 12: ...".
std::string describe(const arcsym::firmware::protocol::Error& e);

}  // namespace weldpath
