#include "arcsym/firmware/protocol_auth.hpp"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "arcsym/firmware/protocol_wire.hpp"

namespace arcsym::firmware::protocol {

namespace {

constexpr char kServerLabel[] = "arcsym-intake server";
constexpr char kClientLabel[] = "arcsym-intake client";
constexpr char kSessionLabel[] = "arcsym-intake session";

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_space(char c) {
  return c == ' ' || c == '\n' || c == '\r' || c == '\t';
}

const std::uint8_t* bytes(const char* s) {
  return reinterpret_cast<const std::uint8_t*>(s);
}

/// The tag's input ahead of the payload: sender, type, sequence, message length.
std::array<std::uint8_t, 8> tag_header(Role sender, MsgType type, std::uint32_t seq,
                                       std::size_t length) {
  std::array<std::uint8_t, 8> h{};
  Writer w(h.data(), h.size());
  w.u8(static_cast<std::uint8_t>(sender));
  w.u8(static_cast<std::uint8_t>(type));
  w.u32(seq);
  w.u16(static_cast<std::uint16_t>(length));
  return h;
}

}  // namespace

bool parse_key_text(const char* text, std::size_t n, IntakeKey& key) {
  std::size_t b = 0, e = n;
  while (b < e && is_space(text[b])) ++b;
  while (e > b && is_space(text[e - 1])) --e;
  if (e - b != 2 * kKeySize) return false;
  for (std::size_t i = 0; i < kKeySize; ++i) {
    const int hi = hex_value(text[b + 2 * i]), lo = hex_value(text[b + 2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    key.bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  key.set = true;
  return true;
}

bool load_key_file(const char* path, IntakeKey& key, char* error, std::size_t n) {
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    std::snprintf(error, n, "intake key %s: %s", path, std::strerror(errno));
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    std::snprintf(error, n, "intake key %s: not a regular file", path);
    ::close(fd);
    return false;
  }
  if ((st.st_mode & 077) != 0) {
    std::snprintf(error, n,
                  "intake key %s: mode %04o lets group or others read it; it must be 0600 "
                  "(chmod 600 %s)",
                  path, static_cast<unsigned>(st.st_mode & 07777), path);
    ::close(fd);
    return false;
  }
  char text[256];
  std::size_t len = 0;
  for (int tries = 0; tries < 8 && len < sizeof text; ++tries) {
    const ssize_t got = ::read(fd, text + len, sizeof text - len);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    len += static_cast<std::size_t>(got);
  }
  ::close(fd);
  if (!parse_key_text(text, len, key)) {
    std::snprintf(error, n,
                  "intake key %s: expected one line of 64 hex digits (make one with tools/arcsym "
                  "intake-key)",
                  path);
    return false;
  }
  return true;
}

bool random_bytes(std::uint8_t* out, std::size_t n) {
  std::size_t got = 0;
  for (int tries = 0; tries < 16 && got < n; ++tries) {
    const ssize_t r = ::getrandom(out + got, n - got, 0);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    got += static_cast<std::size_t>(r);
  }
  return got == n;
}

std::size_t encode(const AuthHello& m, std::uint8_t* out, std::size_t cap) {
  if (cap < 1 + kNonceSize) return 0;
  out[0] = m.version;
  std::memcpy(out + 1, m.nonce.data(), kNonceSize);
  return 1 + kNonceSize;
}

std::size_t encode(const AuthChallenge& m, std::uint8_t* out, std::size_t cap) {
  if (cap < kNonceSize + kMacSize) return 0;
  std::memcpy(out, m.nonce.data(), kNonceSize);
  std::memcpy(out + kNonceSize, m.proof.data(), kMacSize);
  return kNonceSize + kMacSize;
}

std::size_t encode(const AuthProof& m, std::uint8_t* out, std::size_t cap) {
  if (cap < kMacSize) return 0;
  std::memcpy(out, m.proof.data(), kMacSize);
  return kMacSize;
}

bool decode(const std::uint8_t* p, std::size_t n, AuthHello& m) {
  if (n != 1 + kNonceSize) return false;
  m.version = p[0];
  std::memcpy(m.nonce.data(), p + 1, kNonceSize);
  return true;
}

bool decode(const std::uint8_t* p, std::size_t n, AuthChallenge& m) {
  if (n != kNonceSize + kMacSize) return false;
  std::memcpy(m.nonce.data(), p, kNonceSize);
  std::memcpy(m.proof.data(), p + kNonceSize, kMacSize);
  return true;
}

bool decode(const std::uint8_t* p, std::size_t n, AuthProof& m) {
  if (n != kMacSize) return false;
  std::memcpy(m.proof.data(), p, kMacSize);
  return true;
}

Digest auth_proof(const IntakeKey& key, Role who, const std::uint8_t* nc, const std::uint8_t* ns) {
  const HmacKey k(key.bytes.data(), key.bytes.size());
  const char* label = who == Role::server ? kServerLabel : kClientLabel;
  return hmac_sha256(k, bytes(label), std::strlen(label), nc, kNonceSize, ns, kNonceSize);
}

HmacKey session_key(const IntakeKey& key, const std::uint8_t* nc, const std::uint8_t* ns) {
  const HmacKey k(key.bytes.data(), key.bytes.size());
  const Digest s = hmac_sha256(k, bytes(kSessionLabel), sizeof kSessionLabel - 1, nc, kNonceSize,
                               ns, kNonceSize);
  return HmacKey(s.data(), s.size());
}

std::size_t seal_frame(const HmacKey& session, Role sender, MsgType type, std::uint32_t sequence,
                       const std::uint8_t* payload, std::size_t length, std::uint8_t* out,
                       std::size_t cap) {
  const std::size_t total = kHeaderSize + length + kMacSize + kCrcSize;
  if (length > kMaxSealedPayload || cap < total) return 0;
  const auto th = tag_header(sender, type, sequence, length);
  const Digest tag = hmac_sha256(session, th.data(), th.size(), payload, length);
  if (length > 0) std::memcpy(out + kHeaderSize, payload, length);
  std::memcpy(out + kHeaderSize + length, tag.data(), kMacSize);
  return finish_frame(type, sequence, length + kMacSize, out, cap);
}

bool open_frame(const HmacKey& session, Role sender, const Decoded& d, std::size_t& length) {
  if (d.status != DecodeStatus::ok || d.header.length < kMacSize) return false;
  const std::size_t n = d.header.length - kMacSize;
  const auto th = tag_header(sender, d.header.type, d.header.sequence, n);
  const Digest tag = hmac_sha256(session, th.data(), th.size(), d.payload, n);
  if (!equal_digests(tag.data(), d.payload + n, kMacSize)) return false;
  length = n;
  return true;
}

}  // namespace arcsym::firmware::protocol
