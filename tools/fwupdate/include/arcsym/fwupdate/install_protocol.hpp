#pragma once
// Installing on a running target: the host's `arcsym-fw deploy BUNDLE.raucb --to HOST:PORT`
// talks to `arcsym-bootctl serve-install` in the target, through qemu's 127.0.0.1 forward. One
// request per TCP connection, a text line then raw bytes:
//
//   STATUS   client: "arcsym-install 2 STATUS\n"
//            server: "OK <record bytes> <keyring bytes>\n" <record text> <keyring PEM>
//   INSTALL  client: "arcsym-install 2 INSTALL <size> <sha256> <tries> <force 0|1>\n"
//            server: "GO\n" or "REFUSED <why>\n"; after GO the client sends <size> bytes
//            server: any number of "LOG <line>\n" (RAUC's progress and messages), then one of
//                    "OK <what>\n"       installed, the slot on trial for the next boot
//                    "REFUSED <why>\n"   RAUC or the project's policy refused the bundle;
//                                        nothing was written
//                    "ERROR <why>\n"     the install failed after it began writing
//
// The bundle is RAUC's (.raucb): the target checks it, not the host. The SHA-256 guards the
// transfer only; RAUC verifies the signature against the image's keyring, and its handlers
// (rauc_install.hpp) the slot image's seal and the disk's policy.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "arcsym/fwupdate/boot_record.hpp"

namespace arcsym::fwupdate {

struct InstallRequest {
  std::uint64_t size = 0;
  std::string sha256;  ///< of the bundle as sent, hex
  int tries = 3;
  bool force = false;
};

inline constexpr std::string_view kStatusRequest = "arcsym-install 2 STATUS";

std::string format_install_request(const InstallRequest& r);
/// Parses an INSTALL line (without its newline); nullopt and `why` when malformed.
std::optional<InstallRequest> parse_install_request(std::string_view line, std::string* why);

/// Why `record`'s disk must not take a bundle of this target, version and size ("" if it may):
/// the policy a deploy to a disk applies on the host, and RAUC's pre-install handler on the
/// target.
std::string install_refusal(const BootRecord& record, std::string_view compatible,
                            std::string_view version, std::uint64_t size, bool force);

/// Socket helpers: whole writes, one line (at most `max` bytes), exact reads. False on error,
/// end of stream or timeout.
bool send_all(int fd, std::string_view data);
bool read_line(int fd, std::string& line, std::size_t max = 4096);
bool read_exact(int fd, char* buf, std::size_t n);

}  // namespace arcsym::fwupdate
