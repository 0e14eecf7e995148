/// \file
/// The intake's authentication: a pre-shared key (a 0600 file, 32 random bytes as 64 hex digits),
/// an HMAC-SHA256 challenge-response per connection in which both sides prove the key over
/// fresh nonces from both, and then an HMAC-SHA256 tag on every frame, under a key derived for
/// that connection alone, over the sender, type, sequence, length and payload. Layered around the
/// plain framing of protocol.hpp (decode_frame and the message decoders are unchanged): an
/// authenticated frame is an ordinary frame whose payload ends with the 32-byte tag.
///
/// Handshake (the first three frames of a connection, before HELLO; plain frames):
///   client -> AUTH_HELLO      u8 auth version (kAuthVersion), u8[32] client nonce Nc
///   server -> AUTH_CHALLENGE  u8[32] server nonce Ns, u8[32] HMAC(K, "arcsym-intake server" Nc Ns)
///   client -> AUTH_PROOF      u8[32] HMAC(K, "arcsym-intake client" Nc Ns)
/// Then both sides use S = HMAC(K, "arcsym-intake session" Nc Ns), and every frame's payload is
///   message payload, u8[32] HMAC(S, role byte ('C' or 'S'), type, sequence u32, message length
///   u16, message payload)
/// with each side's sequence numbers consecutive from its AUTH frame on: a frame replayed from
/// this or another connection, reordered, tampered with or sent without a tag is refused, and
/// the server drops the connection.
/// Nothing here allocates or throws; every call is bounded.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "arcsym/firmware/protocol.hpp"
#include "arcsym/firmware/protocol_hmac.hpp"

namespace arcsym::firmware::protocol {

inline constexpr std::uint8_t kAuthVersion = 1;       ///< the handshake's version byte
inline constexpr std::size_t kKeySize = 32;           ///< bytes of the pre-shared key
inline constexpr std::size_t kNonceSize = 32;         ///< bytes of each side's nonce
inline constexpr std::size_t kMacSize = kSha256Size;  ///< bytes of a frame's tag
/// The largest message payload an authenticated frame carries (the tag takes the rest).
inline constexpr std::size_t kMaxSealedPayload = kMaxPayload - kMacSize;

/// The intake's pre-shared key, as read from its file.
struct IntakeKey {
  std::array<std::uint8_t, kKeySize> bytes{};  ///< the key
  bool set = false;                            ///< false: no key (authentication off)
};

/// "64 hex digits" (surrounding whitespace allowed) -> key; false for anything else.
bool parse_key_text(const char* text, std::size_t n, IntakeKey& key);

/// Reads a key file. Refuses (false, a one-line reason in `error`) a file that is missing, not a
/// regular file, readable or writable by group or others (the mode must be 0600 or 0400), or
/// that does not hold one key.
bool load_key_file(const char* path, IntakeKey& key, char* error, std::size_t n);

/// Fresh random bytes from the kernel (getrandom); false if it has none to give.
bool random_bytes(std::uint8_t* out, std::size_t n);

/// Which side sealed a frame (the tag covers it, so a frame cannot be reflected to its sender).
enum class Role : std::uint8_t {
  client = 'C',  ///< weldpath
  server = 'S'   ///< weldctl
};

/// AUTH_HELLO: the client opens the handshake.
struct AuthHello {
  std::uint8_t version = kAuthVersion;           ///< kAuthVersion
  std::array<std::uint8_t, kNonceSize> nonce{};  ///< the client's fresh nonce Nc
};
/// AUTH_CHALLENGE: the server's nonce and its proof of the key.
struct AuthChallenge {
  std::array<std::uint8_t, kNonceSize> nonce{};  ///< the server's fresh nonce Ns
  Digest proof{};                                ///< HMAC(K, "arcsym-intake server" Nc Ns)
};
/// AUTH_PROOF: the client's proof of the key.
struct AuthProof {
  Digest proof{};  ///< HMAC(K, "arcsym-intake client" Nc Ns)
};

/// Writes AuthHello's payload to `out`; its size, 0 if `cap` is too small.
std::size_t encode(const AuthHello& m, std::uint8_t* out, std::size_t cap);
/// Writes AuthChallenge's payload to `out`; its size, 0 if `cap` is too small.
std::size_t encode(const AuthChallenge& m, std::uint8_t* out, std::size_t cap);
/// Writes AuthProof's payload to `out`; its size, 0 if `cap` is too small.
std::size_t encode(const AuthProof& m, std::uint8_t* out, std::size_t cap);
/// Reads AuthHello from the `n`-byte payload `p`; false for a payload of the wrong size or version.
bool decode(const std::uint8_t* p, std::size_t n, AuthHello& m);
/// Reads AuthChallenge from the `n`-byte payload `p`; false for a payload of the wrong size or
/// version.
bool decode(const std::uint8_t* p, std::size_t n, AuthChallenge& m);
/// Reads AuthProof from the `n`-byte payload `p`; false for a payload of the wrong size or version.
bool decode(const std::uint8_t* p, std::size_t n, AuthProof& m);

/// What `who` sends to prove the key for the nonces Nc (client's) and Ns (server's).
Digest auth_proof(const IntakeKey& key, Role who, const std::uint8_t* nc, const std::uint8_t* ns);
/// The connection's frame key S.
HmacKey session_key(const IntakeKey& key, const std::uint8_t* nc, const std::uint8_t* ns);

/// One authenticated frame into `out` (the tag appended to the payload); its size, or 0 if the
/// payload exceeds kMaxSealedPayload or `cap` is too small.
std::size_t seal_frame(const HmacKey& session, Role sender, MsgType type, std::uint32_t sequence,
                       const std::uint8_t* payload, std::size_t length, std::uint8_t* out,
                       std::size_t cap);

/// Checks the tag of a frame decode_frame() returned ok; true and the message payload's length
/// in `length` (the payload stays at d.payload) when `sender` sealed it under `session`.
bool open_frame(const HmacKey& session, Role sender, const Decoded& d, std::size_t& length);

}  // namespace arcsym::firmware::protocol
