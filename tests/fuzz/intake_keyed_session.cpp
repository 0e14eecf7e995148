// Fuzz harness: an authenticated client session against the real intake (IntakeServer with a
// key, as the target's weldctl runs it) over a socketpair, with the stand-in cycle stepped in
// between. The harness plays a client that holds the key: it does the real handshake (its nonce
// from the input; its proof right, or wrong when the input says so), then runs a script of
// sealed frames with fuzzed payloads, cycle ticks, and attacks: a sealed frame with one bit
// flipped past its header, a frame replayed, a frame sent without a tag.
// Checks, beyond no crash and no sanitizer report:
//   - the server proves the key (its AUTH_CHALLENGE proof is right for the nonces);
//   - every frame the server sends after the handshake carries its tag under this connection's
//     key, with consecutive sequence numbers;
//   - a wrong proof, a tampered, replayed or unsealed frame ends the connection, counted under
//     its reason, and nothing after it is answered;
//   - the ring never holds more than its capacity.
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <vector>

#include "intake_fuzz_support.hpp"

using namespace arcsym::fuzz;

namespace {

IntakeKey test_key() {
  IntakeKey k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i) k.bytes[i] = static_cast<std::uint8_t>(0x5a ^ i);
  k.set = true;
  return k;
}

// The client's view of the server's frames: the challenge first, then sealed frames only.
struct ServerFrames {
  std::vector<std::uint8_t> buf;
  bool challenged = false;
  AuthChallenge challenge;
  const HmacKey* session = nullptr;
  bool have_seq = false;
  std::uint32_t next_seq = 0;

  // Reads what arrived; false when the server closed the connection.
  bool read(int fd) {
    return drain_replies(fd, buf, [this](const Decoded& d) { check(d); });
  }

  void check(const Decoded& d) {
    if (!challenged) {
      if (d.header.type != MsgType::auth_challenge) return;  // an error reply before it
      if (!decode(d.payload, d.header.length, challenge)) std::abort();
      challenged = true;
      have_seq = true;
      next_seq = d.header.sequence + 1;
      return;
    }
    if (!session) return;  // an error reply to a wrong proof: unsealed, the client cannot check it
    std::size_t n = 0;
    if (!open_frame(*session, Role::server, d, n)) std::abort();  // unsealed or mis-sealed
    if (have_seq && d.header.sequence != next_seq) std::abort();  // not consecutive
    next_seq = d.header.sequence + 1;
  }
};

std::uint32_t total(const IntakeRefusals& r) {
  return r.unauthenticated + r.bad_proof + r.bad_tag + r.bad_sequence + r.oversize +
         r.handshake_timeout + r.idle + r.trickle + r.not_reading + r.too_many;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Script in{data, size};
  WeldctlConfig config;
  config.controller.dt = 0.04;  // a coarse cycle, as the unit tests use: short dry runs
  config.intake_key = test_key();
  IntakeRig rig(config);
  WeldPathRing* ring = rig.ring;
  SteppedCycle& cycle = rig.cycle;
  IntakeServer* server = rig.server;
  const int client = rig.client;
  ServerFrames from_server;
  static std::uint8_t frame[kMaxFrame];
  static std::uint8_t last[kMaxFrame];
  std::size_t last_len = 0;
  const IntakeKey key = test_key();

  // The handshake: mode bit 0 makes the proof wrong.
  const std::uint8_t mode = in.u8();
  AuthHello hello;
  for (auto& b : hello.nonce) b = in.u8();
  std::uint8_t payload[kMaxPayload];
  std::uint32_t seq = in.u32();
  std::size_t k = encode_frame(MsgType::auth_hello, seq++, payload,
                               encode(hello, payload, sizeof payload), frame, sizeof frame);
  [[maybe_unused]] ssize_t sent = ::send(client, frame, k, MSG_NOSIGNAL);
  server->poll_once(0);
  from_server.read(client);
  if (!from_server.challenged) std::abort();  // a well-formed AUTH_HELLO is always answered
  const AuthChallenge ch = from_server.challenge;
  const Digest server_proof = auth_proof(key, Role::server, hello.nonce.data(), ch.nonce.data());
  if (std::memcmp(server_proof.data(), ch.proof.data(), server_proof.size()) != 0) std::abort();
  AuthProof proof{auth_proof(key, Role::client, hello.nonce.data(), ch.nonce.data())};
  const bool wrong_proof = mode & 1;
  if (wrong_proof)
    proof.proof[mode % proof.proof.size()] ^= static_cast<std::uint8_t>(1u << (mode % 8));
  k = encode_frame(MsgType::auth_proof, seq++, payload, encode(proof, payload, sizeof payload),
                   frame, sizeof frame);
  sent = ::send(client, frame, k, MSG_NOSIGNAL);
  server->poll_once(0);
  if (wrong_proof) {
    const bool open = from_server.read(client);
    if (open || server->refusals().bad_proof != 1) std::abort();  // a wrong key is turned away
  } else {
    const HmacKey session = session_key(key, hello.nonce.data(), ch.nonce.data());
    from_server.session = &session;
    // Steps: op u8 % 5, then
    //   0 sealed: type u8 (index into kClientTypes), length u16, payload
    //   1 tampered: as 0, then u16: the bit to flip past the header (payload, tag or CRC)
    //   2 replay: the last sealed frame again
    //   3 unsealed: as 0, without a tag
    //   4 ticks: u8, cycle ticks (each followed by a poll of the server)
    bool attacked = false;
    for (int step = 0; step < 256 && in.n > 0 && !attacked; ++step) {
      const std::uint8_t op = in.u8() % 5;
      if (op == 4) {
        const int ticks = in.u8() % 64 + 1;
        for (int t = 0; t < ticks; ++t) {
          cycle.tick();
          server->poll_once(0);
        }
      } else if (op == 2) {
        if (last_len == 0) continue;
        sent = ::send(client, last, last_len, MSG_NOSIGNAL);
        attacked = true;
      } else {
        const MsgType t = kClientTypes[in.u8() % std::size(kClientTypes)];
        const std::uint16_t want = in.u16();
        const std::uint8_t* p = in.p;
        const std::size_t len = in.take(want < kMaxSealedPayload ? want : kMaxSealedPayload);
        k = op == 3 ? encode_frame(t, seq, p, len, frame, sizeof frame)
                    : seal_frame(session, Role::client, t, seq, p, len, frame, sizeof frame);
        ++seq;
        if (op == 0) {
          std::memcpy(last, frame, k);
          last_len = k;
        }
        if (op == 1) {
          const std::size_t bit = in.u16() % ((k - kHeaderSize) * 8);
          frame[kHeaderSize + bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
        }
        sent = ::send(client, frame, k, MSG_NOSIGNAL);
        attacked = op != 0;
      }
      const std::uint32_t refused_before = total(server->refusals());
      server->poll_once(0);
      const bool open = from_server.read(client);
      if (attacked) {
        // The attack ends the connection, counted as a tag or sequence failure.
        const IntakeRefusals& r = server->refusals();
        if (open || total(r) != refused_before + 1 || r.bad_tag + r.bad_sequence != 1) std::abort();
      } else if (!open) {
        break;  // the server ended it for a reason of its own (a limit); it counted it
      }
      if (ring->size() > WeldPathRing::capacity()) std::abort();
    }
  }
  return 0;
}
