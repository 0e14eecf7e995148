#include "arcsym/fwupdate/install_protocol.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>

#include "arcsym/fwupdate/manifest.hpp"
#include "arcsym/fwupdate/progress.hpp"

namespace arcsym::fwupdate {

namespace {

constexpr std::string_view kInstall = "arcsym-install 2 INSTALL ";

}  // namespace

std::string format_install_request(const InstallRequest& r) {
  return std::string(kInstall) + std::to_string(r.size) + " " + r.sha256 + " " +
         std::to_string(r.tries) + " " + (r.force ? "1" : "0") + "\n";
}

std::optional<InstallRequest> parse_install_request(std::string_view line, std::string* why) {
  auto bad = [why](const char* what) {
    if (why) *why = what;
    return std::nullopt;
  };
  if (line.substr(0, kInstall.size()) != kInstall) return bad("not an install request");
  std::string_view rest = line.substr(kInstall.size());
  std::string_view f[4];
  for (int i = 0; i < 4; ++i) {
    const auto sp = rest.find(' ');
    f[i] = rest.substr(0, sp);
    rest = sp == std::string_view::npos ? std::string_view{} : rest.substr(sp + 1);
    if (f[i].empty()) return bad("install request lacks a field");
  }
  if (!rest.empty()) return bad("install request has extra fields");
  InstallRequest r;
  auto num = [](std::string_view s, auto& out) {
    const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
    return res.ec == std::errc() && res.ptr == s.data() + s.size();
  };
  if (!num(f[0], r.size) || r.size == 0) return bad("bad size");
  if (f[1].size() != 64 || f[1].find_first_not_of("0123456789abcdef") != std::string_view::npos)
    return bad("bad sha256");
  r.sha256 = f[1];
  if (!num(f[2], r.tries) || r.tries < 1 || r.tries > 9) return bad("tries must be 1..9");
  if (f[3] != "0" && f[3] != "1") return bad("bad force flag");
  r.force = f[3] == "1";
  return r;
}

std::string install_refusal(const BootRecord& record, std::string_view compatible,
                            std::string_view version, std::uint64_t size, bool force) {
  if (compatible != record.compatible)
    return "bundle is for target '" + std::string(compatible) + "'; this disk is '" +
           record.compatible + "'";
  if (size > record.slot_size)
    return "bundle of " + mib_text(size) + " does not fit a slot of " + mib_text(record.slot_size);
  if (record.good_slot >= 0) {
    const std::string& running = record.slot[static_cast<std::size_t>(record.good_slot)].version;
    if (valid_version(running) && compare_versions(version, running) < 0 && !force)
      return "bundle " + std::string(version) + " is older than the good slot's " + running +
             " (--force to downgrade)";
  }
  return "";
}

bool send_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::send(fd, data.data(), data.size(), MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

bool read_line(int fd, std::string& line, std::size_t max) {
  line.clear();
  char c;
  while (line.size() < max) {
    const ssize_t n = ::recv(fd, &c, 1, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    if (c == '\n') return true;
    line += c;
  }
  return false;
}

bool read_exact(int fd, char* buf, std::size_t n) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t r = ::recv(fd, buf + done, n - done, 0);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    done += static_cast<std::size_t>(r);
  }
  return true;
}

}  // namespace arcsym::fwupdate
