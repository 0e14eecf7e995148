/// \file
/// SHA-256 (FIPS 180-4) and HMAC-SHA256 (RFC 2104) for the intake's authentication: fixed-size
/// state, no heap, no exceptions, so the intake thread stays allocation-free after start-up.
/// OpenSSL's libcrypto (which fwupdate links) allocates on every HMAC (13 mallocs for HMAC(),
/// 2 for an EVP_MAC re-init, counted with --wrap=malloc), which the intake's no-heap rule forbids.
/// The unit tests check these functions against libcrypto and RFC 4231's vectors.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace arcsym::firmware::protocol {

inline constexpr std::size_t kSha256Size = 32;         ///< bytes of a SHA-256 digest
using Digest = std::array<std::uint8_t, kSha256Size>;  ///< a SHA-256 digest or HMAC tag

/// An incremental SHA-256 hash (fixed-size state on the stack or in the object).
class Sha256 {
 public:
  Sha256();  ///< the initial hash state
  /// Feeds `n` bytes at `data`.
  void update(const std::uint8_t* data, std::size_t n);
  /// Pads and returns the digest of everything fed; the object is spent afterwards.
  Digest finish();

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buf_{};
  std::size_t buf_len_ = 0;
  std::uint64_t total_ = 0;
};

/// A key made ready for HMAC: the inner and outer hashes already fed their padded key block, so
/// each message costs only its own blocks plus two.
class HmacKey {
 public:
  HmacKey() = default;
  /// Prepares the `n`-byte key at `key` (hashed first if longer than a block, as RFC 2104 says).
  HmacKey(const std::uint8_t* key, std::size_t n);
  /// A copy of the inner hash, keyed: feed it the message, then hand it to finish().
  Sha256 inner() const { return inner_; }
  /// The HMAC of what `inner` was fed (`inner` is spent).
  Digest finish(Sha256& inner) const;

 private:
  Sha256 inner_, outer_;
};

/// HMAC-SHA256 of the concatenation of up to four parts (null parts are skipped).
Digest hmac_sha256(const HmacKey& key, const std::uint8_t* a, std::size_t an,
                   const std::uint8_t* b = nullptr, std::size_t bn = 0,
                   const std::uint8_t* c = nullptr, std::size_t cn = 0,
                   const std::uint8_t* d = nullptr, std::size_t dn = 0);

/// Equality in time independent of where the inputs differ.
bool equal_digests(const std::uint8_t* a, const std::uint8_t* b, std::size_t n);

}  // namespace arcsym::firmware::protocol
