#include "arcsym/fwupdate/manifest.hpp"

#include <array>
#include <cctype>
#include <charconv>

namespace arcsym::fwupdate {

namespace {

constexpr std::string_view kMagic = "arcsym-bundle 1";

bool parse_u64(std::string_view s, std::uint64_t& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool version_numbers(std::string_view v, std::array<std::uint64_t, 3>& n) {
  for (std::size_t i = 0; i < 3; ++i) {
    const auto dot = v.find('.');
    if ((i < 2) == (dot == std::string_view::npos)) return false;
    const std::string_view field = v.substr(0, dot);
    if (field.empty() || field.size() > 9 || !parse_u64(field, n[i])) return false;
    if (field.size() > 1 && field[0] == '0') return false;  // 1.02.0 would compare oddly
    v = dot == std::string_view::npos ? std::string_view{} : v.substr(dot + 1);
  }
  return true;
}

bool plain_word(std::string_view s) {
  if (s.empty() || s.size() > 128) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
      return false;
  return true;
}

bool sha256_hex(std::string_view s) {
  if (s.size() != 64) return false;
  for (char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

bool fail(std::string* why, std::string text) {
  if (why) *why = std::move(text);
  return false;
}

}  // namespace

const ManifestPart* Manifest::part(std::string_view name) const {
  for (const ManifestPart& p : parts)
    if (p.name == name) return &p;
  return nullptr;
}

std::string format_manifest(const Manifest& m) {
  std::string t(kMagic);
  t += "\ncompatible " + m.compatible + "\nversion " + m.version + "\nbuild-id " + m.build_id +
       "\ncreated " + std::to_string(m.created) + "\n";
  for (const ManifestPart& p : m.parts)
    t += "part " + p.name + " " + std::to_string(p.size) + " " + p.sha256 + "\n";
  return t;
}

bool valid_version(std::string_view v) {
  std::array<std::uint64_t, 3> n{};
  return version_numbers(v, n);
}

int compare_versions(std::string_view a, std::string_view b) {
  std::array<std::uint64_t, 3> x{}, y{};
  version_numbers(a, x);
  version_numbers(b, y);
  for (std::size_t i = 0; i < 3; ++i)
    if (x[i] != y[i]) return x[i] < y[i] ? -1 : 1;
  return 0;
}

std::optional<Manifest> parse_manifest(std::string_view text, std::string* why) {
  Manifest m;
  if (text.substr(0, kMagic.size()) != kMagic || text.size() <= kMagic.size() ||
      text[kMagic.size()] != '\n' || text.back() != '\n') {
    fail(why, "not an arcsym bundle manifest (format 1)");
    return std::nullopt;
  }
  bool seen_compatible = false, seen_version = false, seen_build = false, seen_created = false;
  std::string_view body = text.substr(kMagic.size() + 1);
  while (!body.empty()) {
    const auto nl = body.find('\n');
    const std::string_view ln = body.substr(0, nl);
    body = body.substr(nl + 1);
    const auto sp = ln.find(' ');
    const std::string_view key = ln.substr(0, sp);
    const std::string_view value = sp == std::string_view::npos ? "" : ln.substr(sp + 1);
    auto once = [&](bool& seen) {
      if (seen) return fail(why, "manifest names '" + std::string(key) + "' twice");
      seen = true;
      return true;
    };
    if (key == "compatible") {
      if (!once(seen_compatible)) return std::nullopt;
      if (!plain_word(value)) {
        fail(why, "compatible '" + std::string(value) + "' is not a plain word");
        return std::nullopt;
      }
      m.compatible = value;
    } else if (key == "version") {
      if (!once(seen_version)) return std::nullopt;
      if (!valid_version(value)) {
        fail(why, "version '" + std::string(value) + "' is not MAJOR.MINOR.PATCH");
        return std::nullopt;
      }
      m.version = value;
    } else if (key == "build-id") {
      if (!once(seen_build)) return std::nullopt;
      if (!plain_word(value)) {
        fail(why, "build-id '" + std::string(value) + "' is not a plain word");
        return std::nullopt;
      }
      m.build_id = value;
    } else if (key == "created") {
      if (!once(seen_created)) return std::nullopt;
      if (!parse_u64(value, m.created)) {
        fail(why, "created '" + std::string(value) + "' is not a number of seconds");
        return std::nullopt;
      }
    } else if (key == "part") {
      ManifestPart p;
      const auto s1 = value.find(' ');
      const auto s2 = s1 == std::string_view::npos ? s1 : value.find(' ', s1 + 1);
      if (s2 == std::string_view::npos || !plain_word(value.substr(0, s1)) ||
          !parse_u64(value.substr(s1 + 1, s2 - s1 - 1), p.size) ||
          !sha256_hex(value.substr(s2 + 1))) {
        fail(why, "bad part line '" + std::string(ln) + "'");
        return std::nullopt;
      }
      p.name = value.substr(0, s1);
      p.sha256 = value.substr(s2 + 1);
      if (m.part(p.name)) {
        fail(why, "part '" + p.name + "' listed twice");
        return std::nullopt;
      }
      m.parts.push_back(std::move(p));
    } else {
      fail(why, "unknown manifest line '" + std::string(ln) + "'");
      return std::nullopt;
    }
  }
  if (!seen_compatible || !seen_version || !seen_build || !seen_created) {
    fail(why, "manifest lacks compatible, version, build-id or created");
    return std::nullopt;
  }
  if (!m.part("kernel") || !m.part("rootfs")) {
    fail(why, "manifest lacks the kernel or the rootfs part");
    return std::nullopt;
  }
  return m;
}

}  // namespace arcsym::fwupdate
