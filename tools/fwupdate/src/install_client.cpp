#include "arcsym/fwupdate/install_client.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "arcsym/fwupdate/crypto.hpp"
#include "arcsym/fwupdate/install_protocol.hpp"
#include "arcsym/fwupdate/slot_writer.hpp"
#include "arcsym/fwupdate/unique_fd.hpp"

namespace arcsym::fwupdate {

namespace {

/// A connected socket to "ADDRESS:PORT" (numeric IPv4), or -1 and `why`.
int connect_to(const std::string& host_port, std::string& why) {
  const auto colon = host_port.rfind(':');
  sockaddr_in a{};
  a.sin_family = AF_INET;
  const int port = colon == std::string::npos ? 0 : std::atoi(host_port.c_str() + colon + 1);
  if (port <= 0 || port > 65535 ||
      ::inet_pton(AF_INET, host_port.substr(0, colon).c_str(), &a.sin_addr) != 1) {
    why = "--to wants ADDRESS:PORT (IPv4), not '" + host_port + "'";
    return -1;
  }
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0 || ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    why = "cannot reach the target's install service at " + host_port + ": " +
          std::strerror(errno) + " (is `arcsym-bootctl serve-install` running there?)";
    if (fd >= 0) ::close(fd);
    return -1;
  }
  timeval tv{60, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  return fd;
}

/// Asks the target for its record and keyring (the STATUS request).
bool fetch_status(const std::string& host_port, BootRecord& record, std::string& keyring,
                  std::string& why) {
  UniqueFd c{connect_to(host_port, why)};
  if (c.fd < 0) return false;
  std::string line;
  if (!send_all(c.fd, std::string(kStatusRequest) + "\n") || !read_line(c.fd, line)) {
    why = host_port + ": no answer to STATUS";
    return false;
  }
  unsigned long long rec_len = 0, key_len = 0;
  if (std::sscanf(line.c_str(), "OK %llu %llu", &rec_len, &key_len) != 2 || rec_len > 65536 ||
      key_len > 65536) {
    why = host_port + ": " + line;
    return false;
  }
  std::string text(rec_len, '\0');
  keyring.assign(key_len, '\0');
  if (!read_exact(c.fd, text.data(), text.size()) ||
      !read_exact(c.fd, keyring.data(), keyring.size())) {
    why = host_port + ": STATUS answer cut short";
    return false;
  }
  auto r = decode_record(text, &why);
  if (!r) {
    why = host_port + ": the target's record: " + why;
    return false;
  }
  record = *r;
  return true;
}

}  // namespace

Result remote_status(const std::string& host_port) {
  BootRecord record;
  std::string keyring, why;
  if (!fetch_status(host_port, record, keyring, why)) return {Outcome::io_error, why};
  RecordBlock b{};
  encode_record(record, b);
  std::string text(b.data());
  if (!text.empty() && text.back() == '\n') text.pop_back();
  return {Outcome::ok, text};
}

Result deploy_remote(const std::string& bundle_path, const std::string& host_port,
                     const DeployOptions& o) {
  std::string why;
  UniqueFd bundle{::open(bundle_path.c_str(), O_RDONLY | O_CLOEXEC)};
  struct stat st {};
  if (bundle.fd < 0 || ::fstat(bundle.fd, &st) != 0)
    return {Outcome::io_error, bundle_path + ": " + std::strerror(errno)};
  const auto size = static_cast<std::uint64_t>(st.st_size);
  // RAUC's bundles are squashfs images: anything else (the slot image, a .bundle) is refused
  // before it is sent.
  char magic[4] = {};
  if (size < 4096 || ::pread(bundle.fd, magic, 4, 0) != 4 || std::memcmp(magic, "hsqs", 4) != 0)
    return {Outcome::refused, "refused " + bundle_path +
                                  ": not a RAUC bundle (.raucb, made by tools/arcsym release); "
                                  "nothing sent"};
  const auto sha = sha256_file(bundle_path, &why);
  if (!sha) return {Outcome::io_error, why};

  UniqueFd c{connect_to(host_port, why)};
  if (c.fd < 0) return {Outcome::io_error, why};
  const InstallRequest req{size, *sha, o.tries, o.force};
  std::string line;
  if (!send_all(c.fd, format_install_request(req)) || !read_line(c.fd, line))
    return {Outcome::io_error, host_port + ": no answer to INSTALL"};
  if (line.rfind("REFUSED ", 0) == 0)
    return {Outcome::refused, "the target refused: " + line.substr(8) + "; nothing sent"};
  if (line != "GO") return {Outcome::io_error, host_port + ": " + line};
  std::fprintf(stderr, "deploy: sending %s to the target at %s\n", bundle_path.c_str(),
               host_port.c_str());
  Progress progress(o.progress, "sent", size);
  std::vector<char> buf(kWriteChunk);
  for (std::uint64_t pos = 0; pos < size;) {
    const ssize_t n = ::pread(bundle.fd, buf.data(), buf.size(), static_cast<off_t>(pos));
    if (n <= 0) return {Outcome::io_error, bundle_path + ": read error"};
    if (!send_all(c.fd, std::string_view(buf.data(), static_cast<std::size_t>(n))))
      return {Outcome::io_error, host_port + ": connection lost while sending"};
    pos += static_cast<std::uint64_t>(n);
    progress.update(pos);
  }
  progress.finish();
  // RAUC's messages while it checks and writes; each line within 300 s.
  timeval tv{300, 0};
  ::setsockopt(c.fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  for (int lines = 0; lines < 100000; ++lines) {
    if (!read_line(c.fd, line))
      return {Outcome::io_error, host_port + ": the target went silent during the install"};
    if (line.rfind("LOG ", 0) == 0) {
      if (o.progress != ProgressStyle::none) std::fprintf(stderr, "target: %s\n", line.c_str() + 4);
      continue;
    }
    if (line.rfind("OK ", 0) == 0) return {Outcome::ok, "target: " + line.substr(3)};
    if (line.rfind("REFUSED ", 0) == 0)
      return {Outcome::refused,
              "the target refused the bundle: " + line.substr(8) + "; nothing written"};
    return {Outcome::io_error, "target: " + line};
  }
  return {Outcome::io_error, host_port + ": the target's install never ended"};
}

}  // namespace arcsym::fwupdate
