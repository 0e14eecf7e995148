#include "install_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "arcsym/fwupdate/crypto.hpp"
#include "arcsym/fwupdate/disk.hpp"
#include "arcsym/fwupdate/disk_layout.hpp"
#include "arcsym/fwupdate/install_protocol.hpp"
#include "arcsym/fwupdate/progress.hpp"
#include "arcsym/fwupdate/rauc_install.hpp"
#include "arcsym/fwupdate/slot_writer.hpp"
#include "arcsym/fwupdate/unique_fd.hpp"

namespace arcsym::fwupdate {

namespace {

constexpr int kSocketTimeoutS = 30;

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

/// Where the bundle waits for RAUC: the target's /tmp is RAM.
constexpr const char* kIncoming = "/tmp/arcsym-incoming.raucb";

bool file_exists(const char* path) {
  struct stat st {};
  return ::stat(path, &st) == 0;
}

std::string first_line_of(const char* path) {
  std::FILE* f = std::fopen(path, "r");
  if (!f) return "";
  char buf[1024] = {};
  const bool got = std::fgets(buf, sizeof buf, f) != nullptr;
  std::fclose(f);
  std::string line = got ? buf : "";
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  return line;
}

/// Receives `size` bytes into kIncoming; "" or why not.
std::string receive_bundle(int fd, const InstallRequest& req) {
  UniqueFd out{::open(kIncoming, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600)};
  if (out.fd < 0) return std::string(kIncoming) + ": " + std::strerror(errno);
  std::vector<char> buf(kWriteChunk);
  Sha256 h;
  for (std::uint64_t got = 0; got < req.size;) {
    const std::size_t want =
        static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), req.size - got));
    const ssize_t n = ::recv(fd, buf.data(), want, 0);
    if (n <= 0) return n == 0 ? "the sender closed the connection early" : std::strerror(errno);
    if (::write(out.fd, buf.data(), static_cast<std::size_t>(n)) != n)
      return std::string(kIncoming) + ": " + std::strerror(errno);
    h.update(buf.data(), static_cast<std::size_t>(n));
    got += static_cast<std::uint64_t>(n);
  }
  if (h.hex() != req.sha256) return "the bundle arrived damaged (its SHA-256 differs)";
  return "";
}

/// Runs `rauc install kIncoming`, sending each line it prints to the client as "LOG ...";
/// returns its exit status (-1: it did not run) and its last line that says what failed.
int run_rauc_install(int fd, std::string& last_error) {
  int pipefd[2];
  if (::pipe2(pipefd, O_CLOEXEC) != 0) return -1;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], 1);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], 2);
  char rauc[] = "rauc", install[] = "install";
  std::string path = kIncoming;
  char* argv[] = {rauc, install, path.data(), nullptr};
  pid_t pid = -1;
  const int spawned = ::posix_spawnp(&pid, "rauc", &fa, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(pipefd[1]);
  if (spawned != 0) {
    ::close(pipefd[0]);
    last_error = std::string("cannot run rauc: ") + std::strerror(spawned);
    return -1;
  }
  std::string line;
  char c;
  for (ssize_t n; (n = ::read(pipefd[0], &c, 1)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (c != '\n' && line.size() < 2048) {
      line += c;
      continue;
    }
    if (c != '\n') continue;
    std::printf("serve-install: rauc: %s\n", line.c_str());
    std::fflush(stdout);
    send_all(fd, "LOG " + line + "\n");
    // RAUC's own verdict: its LastError, or a "failed" line with the reason after a colon.
    if (line.rfind("LastError: ", 0) == 0)
      last_error = line.substr(11);
    else if (last_error.empty() && line.find("failed") != std::string::npos)
      last_error = line;
    line.clear();
  }
  ::close(pipefd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

/// One INSTALL request; true when RAUC installed the bundle and the slot is on trial.
bool answer_install(int fd, const std::string& line, const std::string& device) {
  std::string why;
  const auto req = parse_install_request(line, &why);
  if (!req) return send_all(fd, "REFUSED " + why + "\n") && false;
  struct statvfs vfs {};
  if (::statvfs("/tmp", &vfs) == 0) {
    const std::uint64_t room = static_cast<std::uint64_t>(vfs.f_bavail) * vfs.f_frsize;
    if (req->size + (8u << 20) > room)
      return send_all(fd, "REFUSED a bundle of " + mib_text(req->size) +
                              " does not fit the target's RAM (" + mib_text(room) + " free)\n") &&
             false;
  }
  ::mkdir("/run/arcsym", 0755);
  ::unlink(kInstallStartedFile);
  ::unlink(kInstallRefusalFile);
  if (std::FILE* f = std::fopen(kInstallOptionsFile, "w")) {
    std::fputs(format_install_options({req->tries, req->force}).c_str(), f);
    std::fclose(f);
  }
  if (!send_all(fd, "GO\n")) return false;
  std::printf("serve-install: receiving a RAUC bundle (%llu bytes)\n",
              static_cast<unsigned long long>(req->size));
  std::fflush(stdout);
  why = receive_bundle(fd, *req);
  if (!why.empty()) {
    ::unlink(kIncoming);
    std::printf("serve-install: %s\n", why.c_str());
    return send_all(fd, "REFUSED " + why + "\n") && false;
  }
  std::string rauc_error;
  const int rc = run_rauc_install(fd, rauc_error);
  ::unlink(kIncoming);
  ::unlink(kInstallOptionsFile);
  std::string verdict;
  if (rc == 0) {
    Disk disk;
    std::optional<BootRecord> r;
    if (disk.open(device, false) && (r = disk.read_record()) && r->try_slot >= 0) {
      const SlotInfo& s = r->slot[static_cast<std::size_t>(r->try_slot)];
      verdict = std::string("OK RAUC installed ") + s.version + " into slot " +
                slot_name(r->try_slot) + ", read back and verified; the next boot tries it (" +
                std::to_string(s.tries_left) + (s.tries_left == 1 ? " attempt" : " attempts") +
                "); its health check makes it the good slot";
    } else {
      verdict = "ERROR RAUC reports success, but the record names no slot on trial";
    }
  } else {
    // Refused when RAUC stopped before the pre-install handler passed: nothing was written.
    const std::string handler_why = first_line_of(kInstallRefusalFile);
    const std::string reason = !handler_why.empty()  ? handler_why
                               : !rauc_error.empty() ? rauc_error
                                                     : "rauc install exit " + std::to_string(rc);
    verdict = (file_exists(kInstallStartedFile) ? "ERROR " : "REFUSED ") + reason;
  }
  std::printf("serve-install: %s\n", verdict.c_str());
  std::fflush(stdout);
  send_all(fd, verdict + "\n");
  return rc == 0 && verdict.rfind("OK ", 0) == 0;
}

}  // namespace

int serve_install(const std::string& device, const std::string& address, int port,
                  int max_seconds) {
  UniqueFd listener{::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0)};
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
    UniqueFd conn{::accept4(listener.fd, nullptr, nullptr, SOCK_CLOEXEC)};
    if (conn.fd < 0) continue;
    set_timeouts(conn.fd);
    std::string line;
    if (!read_line(conn.fd, line)) continue;
    if (line == kStatusRequest)
      answer_status(conn.fd, device);
    else if (answer_install(conn.fd, line, device))
      return 0;
    else if (line.rfind("arcsym-install 2 INSTALL ", 0) != 0)
      send_all(conn.fd, "REFUSED unknown request\n");
  }
  std::printf("serve-install: no install within %d s\n", max_seconds);
  return 1;
}

}  // namespace arcsym::fwupdate
