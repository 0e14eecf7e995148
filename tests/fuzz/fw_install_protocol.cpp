// Fuzz harness: arcsym-bootctl's install protocol (tools/fwupdate/src/install_protocol.cpp):
// the request line a host sends, parsed, re-formatted and parsed again; the options file the
// install service leaves for RAUC's handler (rauc_install.cpp), parsed and re-formatted; the
// refusal policy against a record, with the line's words as target and version; then the same
// bytes read as a stream through read_line and read_exact over a socketpair, as the server
// reads a connection.
#include <sys/socket.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "arcsym/fwupdate/install_protocol.hpp"
#include "arcsym/fwupdate/rauc_install.hpp"

using namespace arcsym::fwupdate;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  std::string why;
  const auto r = parse_install_request(line, &why);
  if (r) {
    const std::string text = format_install_request(*r);
    const std::string_view again_line(text.data(), text.size() - (text.ends_with('\n') ? 1 : 0));
    const auto again = parse_install_request(again_line, &why);
    if (!again || again->size != r->size || again->sha256 != r->sha256 ||
        again->tries != r->tries || again->force != r->force)
      std::abort();
  } else if (why.empty()) {
    std::abort();
  }
  // The options file: whatever it holds, what parse makes of it survives a round trip.
  const InstallOptions o = parse_install_options(line);
  const InstallOptions o2 = parse_install_options(format_install_options(o));
  if (o.tries < 1 || o.tries > 9 || o2.tries != o.tries || o2.force != o.force) std::abort();
  // The policy, with the line's first two words as the bundle's target and version.
  BootRecord record;
  record.compatible = "arcsym-puma560-qemu-x86_64";
  record.slot_size = 64u << 20;
  record.good_slot = 0;
  record.slot[0].state = SlotState::good;
  record.slot[0].version = "1.0.0";
  const auto sp = line.find(' ');
  const std::string_view target = line.substr(0, sp);
  const std::string_view version = sp == std::string_view::npos ? "" : line.substr(sp + 1, 16);
  const std::string refusal = install_refusal(record, target, version, size, size % 2 == 1);
  if (target != record.compatible && refusal.empty()) std::abort();
  // The stream side: a line of at most 64 bytes, then 16 raw bytes.
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) std::abort();
  if (size > 0) send_all(sv[1], std::string_view(line.data(), size < 65536 ? size : 65536));
  ::shutdown(sv[1], SHUT_WR);
  std::string got;
  if (read_line(sv[0], got, 64) && got.size() > 64) std::abort();
  char raw[16];
  read_exact(sv[0], raw, sizeof raw);
  ::close(sv[0]);
  ::close(sv[1]);
  return 0;
}
