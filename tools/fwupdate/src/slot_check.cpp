#include "arcsym/fwupdate/slot_check.hpp"

#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "arcsym/fwupdate/crypto.hpp"

namespace arcsym::fwupdate {

namespace {

constexpr std::uint64_t kBlock = 512;
// The signed manifest and its signature are small; anything bigger is not one of ours.
constexpr std::uint64_t kMaxManifestBytes = 64 * 1024;

struct Member {
  std::string name;
  std::uint64_t size = 0;
  std::uint64_t data = 0;  ///< offset of the data within the slot
};

bool fail(std::string* why, std::string what) {
  if (why) *why = std::move(what);
  return false;
}

bool read_at(const SlotBytes& s, std::uint64_t at, void* buf, std::size_t n, std::string* why) {
  if (at + n > s.size) return fail(why, "the bundle runs past its recorded size");
  auto* p = static_cast<char*>(buf);
  std::size_t done = 0;
  while (done < n) {
    const ssize_t r = ::pread(s.fd, p + done, n - done, static_cast<off_t>(s.offset + at + done));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return fail(why, std::string("cannot read the slot: ") + std::strerror(errno));
    done += static_cast<std::size_t>(r);
  }
  return true;
}

/// The ustar header at `at`: a regular file with a name and an octal size.
bool read_member(const SlotBytes& s, std::uint64_t at, Member& m, std::string* why) {
  std::array<char, kBlock> h{};
  if (!read_at(s, at, h.data(), h.size(), why)) return false;
  if (std::memcmp(h.data() + 257, "ustar", 5) != 0)
    return fail(why, "no tar member header at byte " + std::to_string(at));
  if (h[156] != '0' && h[156] != '\0')
    return fail(why, "member at byte " + std::to_string(at) + " is not a regular file");
  if (h[345] != '\0')
    return fail(why, "member at byte " + std::to_string(at) + " has a path prefix");
  m.name.assign(h.data(), strnlen(h.data(), 100));
  std::uint64_t size = 0;
  int digits = 0;
  for (int i = 124;
       i < 136 && h[static_cast<std::size_t>(i)] != '\0' && h[static_cast<std::size_t>(i)] != ' ';
       ++i, ++digits) {
    const char c = h[static_cast<std::size_t>(i)];
    if (c < '0' || c > '7') return fail(why, "member '" + m.name + "' has a malformed size");
    size = size * 8 + static_cast<std::uint64_t>(c - '0');
  }
  if (digits == 0) return fail(why, "member '" + m.name + "' has no size");
  m.size = size;
  m.data = at + kBlock;
  if (m.data + size > s.size) return fail(why, "member '" + m.name + "' runs past the bundle");
  return true;
}

std::optional<Manifest> refuse(std::string* why, std::string what) {
  fail(why, std::move(what));
  return std::nullopt;
}

std::uint64_t padded(std::uint64_t n) {
  return (n + kBlock - 1) / kBlock * kBlock;
}

bool read_small(const SlotBytes& s, const Member& m, std::string& out, std::string* why) {
  if (m.size > kMaxManifestBytes) return fail(why, "member '" + m.name + "' is too big");
  out.resize(m.size);
  return read_at(s, m.data, out.data(), out.size(), why);
}

}  // namespace

std::optional<Manifest> check_slot_bundle(const SlotBytes& slot, std::string_view pub_pem,
                                          std::string* why) {
  Member manifest, sig;
  std::string text, signature;
  if (slot.size == 0) return refuse(why, "the slot holds no bundle");
  if (!read_member(slot, 0, manifest, why)) return std::nullopt;
  if (manifest.name != "manifest")
    return refuse(why, "the first member is '" + manifest.name + "', not the manifest");
  if (!read_small(slot, manifest, text, why)) return std::nullopt;
  if (!read_member(slot, manifest.data + padded(manifest.size), sig, why)) return std::nullopt;
  if (sig.name != "manifest.sig")
    return refuse(why, "the second member is '" + sig.name + "', not the signature");
  if (!read_small(slot, sig, signature, why)) return std::nullopt;
  std::string v;
  if (!verify(pub_pem, text, signature, &v)) return refuse(why, "signature check failed: " + v);
  auto m = parse_manifest(text, &v);
  if (!m) return refuse(why, "manifest: " + v);

  std::uint64_t at = sig.data + padded(sig.size);
  std::array<char, 64 * 1024> buf{};
  for (const ManifestPart& p : m->parts) {
    Member part;
    if (!read_member(slot, at, part, why)) return std::nullopt;
    if (part.name != p.name)
      return refuse(why, "member '" + part.name + "' where the manifest lists '" + p.name + "'");
    if (part.size != p.size)
      return refuse(why, "part '" + p.name + "' is " + std::to_string(part.size) +
                             " bytes; the manifest says " + std::to_string(p.size));
    Sha256 h;
    for (std::uint64_t done = 0; done < part.size;) {
      const std::size_t n =
          static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), part.size - done));
      if (!read_at(slot, part.data + done, buf.data(), n, why)) return std::nullopt;
      h.update(buf.data(), n);
      done += n;
    }
    if (h.hex() != p.sha256)
      return refuse(why, "part '" + p.name + "' does not match its SHA-256 in the manifest");
    at = part.data + padded(part.size);
  }
  // After the last part, the tar's end: a zero block, not another member.
  std::array<char, kBlock> end{};
  if (!read_at(slot, at, end.data(), end.size(), why)) return std::nullopt;
  for (const char c : end)
    if (c != '\0') return refuse(why, "a member the manifest does not list follows the parts");
  return m;
}

}  // namespace arcsym::fwupdate
