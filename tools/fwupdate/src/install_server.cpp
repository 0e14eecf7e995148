#include "install_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "arcsym/fwupdate/boot_policy.hpp"
#include "arcsym/fwupdate/disk.hpp"
#include "arcsym/fwupdate/grub_env.hpp"
#include "arcsym/fwupdate/install_protocol.hpp"
#include "arcsym/fwupdate/slot_writer.hpp"

namespace arcsym::fwupdate {

namespace {

constexpr int kSocketTimeoutS = 30;

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

void set_timeouts(int fd) {
  timeval tv{kSocketTimeoutS, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
}

void answer_status(int fd, const std::string& device) {
  Disk disk;
  std::optional<BootRecord> r;
  std::optional<std::string> key;
  if (!disk.open(device, false) || !(r = disk.read_record()) || !(key = disk.read_keyring())) {
    send_all(fd, "ERROR " + disk.error() + "\n");
    return;
  }
  RecordBlock b{};
  encode_record(*r, b);
  const std::string text(b.data());
  send_all(fd, "OK " + std::to_string(text.size()) + " " + std::to_string(key->size()) + "\n" +
                   text + *key);
}

/// Booted by GRUB, the boot loader's own block must follow the record: ARCSYM_BOOT_ENV names
/// the program that writes it (firmware/target/boot-env), run as `PROGRAM set NAME=VALUE...`
/// (the values are given: this process holds the disk). True when there is none, or it
/// succeeded.
bool boot_env_set(std::vector<std::string> values) {
  const char* program = std::getenv("ARCSYM_BOOT_ENV");
  if (!program || !*program) return true;
  values.insert(values.begin(), {program, "set"});
  std::vector<char*> argv;
  for (std::string& v : values) argv.push_back(v.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (::posix_spawn(&pid, program, nullptr, nullptr, argv.data(), environ) != 0) return false;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

/// What GRUB's block must say for the disk's record now, plus `extra`.
std::vector<std::string> env_for(Disk& disk, const std::string& extra) {
  std::vector<std::string> out;
  if (const auto r = disk.read_record()) {
    const std::string lines = grub_env_lines(*r);
    for (std::size_t at = 0, nl; (nl = lines.find('\n', at)) != std::string::npos; at = nl + 1)
      out.push_back(lines.substr(at, nl - at));
  }
  out.push_back(extra);
  return out;
}

/// One INSTALL request; true when the slot was written and put on trial.
bool answer_install(int fd, const std::string& line, const std::string& device) {
  std::string why;
  const auto req = parse_install_request(line, &why);
  if (!req) return send_all(fd, "REFUSED " + why + "\n") && false;
  Disk disk;
  if (!disk.open(device, true)) return send_all(fd, "ERROR " + disk.error() + "\n") && false;
  const auto record = disk.read_record();
  if (!record) return send_all(fd, "ERROR " + disk.error() + "\n") && false;
  // The host checked already; the target does not take its word for it.
  const std::string refusal =
      install_refusal(*record, req->compatible, req->version, req->size, req->force);
  if (!refusal.empty()) {
    std::printf("serve-install: refused %s: %s\n", req->version.c_str(), refusal.c_str());
    return send_all(fd, "REFUSED " + refusal + "\n") && false;
  }
  const char* target_slot = slot_name(inactive_slot(*record));
  // GRUB must not boot the slot while it is written (a slot still waiting for its trial is on
  // its list).
  if (!boot_env_set({std::string(target_slot) + "_OK=0"}))
    return send_all(fd, std::string("ERROR cannot take slot ") + target_slot +
                            " off GRUB's list; nothing written\n") &&
           false;
  if (!send_all(fd, "GO\n")) return false;
  std::printf("serve-install: receiving %s (%llu bytes) into slot %s\n", req->version.c_str(),
              static_cast<unsigned long long>(req->size), target_slot);
  std::fflush(stdout);
  const ChunkSource source = [fd](char* buf, std::size_t max, std::string& err) -> std::size_t {
    const ssize_t n = ::recv(fd, buf, max, 0);
    if (n <= 0) {
      err = n == 0 ? "the sender closed the connection early" : std::strerror(errno);
      return 0;
    }
    return static_cast<std::size_t>(n);
  };
  Progress quiet(ProgressStyle::none, "", req->size);
  int slot = -1;
  Result w = write_inactive_slot(disk, {req->version, req->size, req->sha256}, source, quiet, slot);
  if (w.outcome == Outcome::ok) w = activate_slot(disk, slot, req->tries);
  // GRUB's block follows the record whatever happened: the new slot first with a fresh count,
  // or (a failed write) the slot kept off the list.
  const bool env_ok = boot_env_set(env_for(disk, std::string(target_slot) + "_TRY=0"));
  if (w.outcome == Outcome::ok && !env_ok)
    w = {Outcome::io_error, std::string("slot ") + target_slot +
                                " is written, but GRUB's environment could not be updated"};
  std::printf("serve-install: %s\n", w.message.c_str());
  std::fflush(stdout);
  send_all(fd, (w.outcome == Outcome::ok ? "OK " : "ERROR ") + w.message + "\n");
  return w.outcome == Outcome::ok;
}

}  // namespace

int serve_install(const std::string& device, const std::string& address, int port,
                  int max_seconds) {
  Fd listener{::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0)};
  const int one = 1;
  ::setsockopt(listener.fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) {
    std::fprintf(stderr, "serve-install: bad address %s\n", address.c_str());
    return 2;
  }
  if (listener.fd < 0 || ::bind(listener.fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::listen(listener.fd, 4) != 0) {
    std::fprintf(stderr, "serve-install: cannot listen on %s:%d: %s\n", address.c_str(), port,
                 std::strerror(errno));
    return 4;
  }
  std::printf("serve-install: listening on %s:%d for a bundle (%d s)\n", address.c_str(), port,
              max_seconds);
  std::fflush(stdout);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(max_seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{listener.fd, POLLIN, 0};
    if (::poll(&p, 1, 1000) <= 0) continue;
    Fd conn{::accept4(listener.fd, nullptr, nullptr, SOCK_CLOEXEC)};
    if (conn.fd < 0) continue;
    set_timeouts(conn.fd);
    std::string line;
    if (!read_line(conn.fd, line)) continue;
    if (line == "arcsym-install 1 STATUS")
      answer_status(conn.fd, device);
    else if (answer_install(conn.fd, line, device))
      return 0;
    else if (line.rfind("arcsym-install 1 INSTALL ", 0) != 0)
      send_all(conn.fd, "REFUSED unknown request\n");
  }
  std::printf("serve-install: no install within %d s\n", max_seconds);
  return 1;
}

}  // namespace arcsym::fwupdate
