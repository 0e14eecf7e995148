#pragma once
// Installing on a running target: the host's `arcsym-fw deploy --to HOST:PORT` talks to
// `arcsym-bootctl serve-install` in the target, through qemu's 127.0.0.1 forward. One request
// per TCP connection, a text line then raw bytes:
//
//   STATUS   client: "arcsym-install 1 STATUS\n"
//            server: "OK <record bytes> <keyring bytes>\n" <record text> <keyring PEM>
//   INSTALL  client: "arcsym-install 1 INSTALL <size> <sha256> <version> <compatible> <tries>
//                     <force 0|1>\n"
//            server: "GO\n" or "REFUSED <why>\n"; after GO the client sends <size> bytes
//            server: "OK <what>\n" or "ERROR <why>\n" once the slot is written, read back and
//                    put on trial
//
// The host checks the bundle's signature against the target's keyring before it sends a byte;
// the target checks target, version and size against its own record again, writes and reads
// back; and the boot loader verifies the signature once more before it boots the slot.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "arcsym/fwupdate/boot_record.hpp"

namespace arcsym::fwupdate {

struct InstallRequest {
  std::uint64_t size = 0;
  std::string sha256;
  std::string version;
  std::string compatible;
  int tries = 3;
  bool force = false;
};

std::string format_install_request(const InstallRequest& r);
/// Parses an INSTALL line (without its newline); nullopt and `why` when malformed.
std::optional<InstallRequest> parse_install_request(std::string_view line, std::string* why);

/// Why `record`'s disk must not take a bundle of this target, version and size ("" if it may):
/// the policy a deploy applies on the host and an install applies again on the target.
std::string install_refusal(const BootRecord& record, std::string_view compatible,
                            std::string_view version, std::uint64_t size, bool force);

/// Socket helpers: whole writes, one line (at most `max` bytes), exact reads. False on error,
/// end of stream or timeout.
bool send_all(int fd, std::string_view data);
bool read_line(int fd, std::string& line, std::size_t max = 4096);
bool read_exact(int fd, char* buf, std::size_t n);

}  // namespace arcsym::fwupdate
