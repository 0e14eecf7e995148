// arcsym-bootctl: the target's side of the boot-selection record (it runs in the target image,
// statically linked). The health check calls it to mark the booted slot, RAUC as its handler:
//   arcsym-bootctl [--disk DEV] status
//   arcsym-bootctl [--disk DEV] mark-good SLOT
//   arcsym-bootctl [--disk DEV] mark-bad SLOT REASON...
//   arcsym-bootctl [--disk DEV] verify-slot SLOT
//   arcsym-bootctl [--disk DEV] grubenv
//   arcsym-bootctl [--disk DEV] grub-booted SLOT < `grub-editenv ENV list`
//   arcsym-bootctl [--disk DEV] serve-install [--address A] [--port P] [--seconds S]
//   arcsym-bootctl [--disk DEV] rauc-handler pre-install|post-install   (RAUC's environment)
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "arcsym/fwupdate/boot_policy.hpp"
#include "arcsym/fwupdate/disk.hpp"
#include "arcsym/fwupdate/grub_env.hpp"
#include "arcsym/fwupdate/rauc_install.hpp"
#include "arcsym/fwupdate/slot_check.hpp"
#include "install_server.hpp"

namespace fw = arcsym::fwupdate;

namespace {

int usage() {
  std::fprintf(
      stderr,
      "usage: arcsym-bootctl [--disk DEV] status | mark-good SLOT | mark-bad SLOT REASON...\n"
      "       arcsym-bootctl [--disk DEV] verify-slot SLOT | grubenv | grub-booted SLOT < ENV\n"
      "       arcsym-bootctl [--disk DEV] serve-install [--address A] [--port P] [--seconds S]\n"
      "       arcsym-bootctl [--disk DEV] rauc-handler pre-install|post-install\n"
      "  DEV defaults to /dev/vda; SLOT is A or B (the kernel's arcsym.slot=)\n"
      "  serve-install: receive one RAUC bundle from `arcsym-fw deploy --to` (default\n"
      "  0.0.0.0:5556, 600 s) and have RAUC install it into the inactive slot\n"
      "  rauc-handler: RAUC's pre-/post-install handler (firmware/target/rauc/system.conf)\n"
      "  verify-slot: the slot's bundle against the disk's keyring (signature, every part)\n"
      "  grubenv: what GRUB's environment must say for the record (grub-editenv set ...)\n"
      "  grub-booted: GRUB booted SLOT and left the environment listed on stdin; the record\n"
      "  takes it in (slots GRUB gave up become bad) and grubenv's lines are printed\n");
  return 2;
}

/// serve-install [--address A] [--port P] [--seconds S], its options from argv[i]: receives one
/// RAUC bundle and has RAUC install it into the inactive slot of dev. Returns the exit status.
int serve_install_command(const std::string& dev, int argc, char** argv, int i) {
  std::string address = "0.0.0.0";
  int port = 5556, seconds = 600;
  for (; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--address"))
      address = argv[i + 1];
    else if (!std::strcmp(argv[i], "--port"))
      port = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seconds"))
      seconds = std::atoi(argv[i + 1]);
    else
      return usage();
  }
  if (i != argc || port <= 0 || port > 65535 || seconds <= 0) return usage();
  return fw::serve_install(dev, address, port, seconds);
}

/// verify-slot SLOT (argv[i]): the slot's bundle in record r against the disk's keyring.
/// Returns the exit status: 0 verified, 3 not, 2 usage.
int verify_slot_command(fw::Disk& disk, const fw::BootRecord& r, int argc, char** argv, int i) {
  const int slot = i + 1 == argc ? fw::slot_from_name(argv[i]) : -1;
  if (slot < 0) return usage();
  const fw::SlotInfo& s = r.slot[static_cast<std::size_t>(slot)];
  const auto key = disk.read_keyring();
  std::string why = key ? "" : disk.error();
  const auto m =
      key ? fw::check_slot_bundle({disk.fd(), s.offset, s.bundle_size}, *key, &why) : std::nullopt;
  if (!m || m->version != s.version) {
    if (m) why = "it holds " + m->version + "; the record says " + s.version;
    std::printf("slot %s does not verify: %s\n", fw::slot_name(slot), why.c_str());
    return 3;
  }
  std::printf("slot %s verifies: %s, signed, every part intact\n", fw::slot_name(slot),
              m->version.c_str());
  return 0;
}

/// grub-booted SLOT (argv[i]) with `grub-editenv ENV list` on stdin: record r takes in what
/// GRUB did (slots GRUB gave up become bad), is written back, and grubenv's lines are printed.
/// Returns the exit status: 0 done, 2 usage, 3 refused, 4 the disk failed.
int grub_booted_command(fw::Disk& disk, fw::BootRecord& r, int argc, char** argv, int i) {
  if (i + 1 != argc) return usage();
  const int slot = fw::slot_from_name(argv[i]);
  if (slot < 0) return usage();
  std::string listing, why;
  char buf[1024];
  // GRUB's environment block is 1 KiB; a longer listing is not one.
  for (std::size_t n; listing.size() <= 4096 && (n = std::fread(buf, 1, sizeof buf, stdin)) > 0;)
    listing.append(buf, n);
  const auto env = fw::parse_grub_env(listing, &why);
  if (!env || !fw::take_grub_boot(r, slot, *env, &why)) {
    std::fprintf(stderr, "arcsym-bootctl grub-booted: %s\n", why.c_str());
    return 3;
  }
  if (!disk.write_record(r)) {
    std::fprintf(stderr, "arcsym-bootctl: %s\n", disk.error().c_str());
    return 4;
  }
  std::fputs(fw::grub_env_lines(r).c_str(), stdout);
  return 0;
}

/// mark-good SLOT or mark-bad SLOT REASON... (cmd, its words from argv[i]): marks the slot in
/// record r and writes it back. Returns the exit status: 0 done, 2 usage, 3 refused, 4 the
/// disk failed.
int mark_command(fw::Disk& disk, fw::BootRecord& r, const std::string& cmd, int argc, char** argv,
                 int i) {
  const int slot = fw::slot_from_name(argv[i++]);
  if (slot < 0) return usage();
  std::string why, reason;
  for (; i < argc; ++i) {
    if (!reason.empty()) reason += ' ';
    reason.append(argv[i]);
  }
  const bool ok = cmd == "mark-good"
                      ? fw::mark_good(r, slot, &why)
                      : fw::mark_bad(r, slot, reason.empty() ? "unspecified" : reason, &why);
  if (!ok) {
    std::fprintf(stderr, "arcsym-bootctl %s: %s\n", cmd.c_str(), why.c_str());
    return 3;
  }
  if (!disk.write_record(r)) {
    std::fprintf(stderr, "arcsym-bootctl: %s\n", disk.error().c_str());
    return 4;
  }
  std::printf("arcsym-bootctl: slot %s marked %s\n", fw::slot_name(slot),
              cmd == "mark-good" ? "good" : "bad");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dev = "/dev/vda";
  int i = 1;
  if (i + 1 < argc && !std::strcmp(argv[i], "--disk")) {
    dev = argv[i + 1];
    i += 2;
  }
  if (i >= argc) return usage();
  const std::string cmd = argv[i++];
  if (cmd == "serve-install") return serve_install_command(dev, argc, argv, i);
  if (cmd == "rauc-handler") {
    if (i + 1 != argc) return usage();
    return fw::rauc_handler(dev, argv[i], [](const char* name) { return std::getenv(name); });
  }
  fw::Disk disk;
  if (!disk.open(dev, cmd != "status" && cmd != "grubenv" && cmd != "verify-slot")) {
    std::fprintf(stderr, "arcsym-bootctl: %s\n", disk.error().c_str());
    return 4;
  }
  auto r = disk.read_record();
  if (!r) {
    std::fprintf(stderr, "arcsym-bootctl: %s\n", disk.error().c_str());
    return 4;
  }
  if (cmd == "status") {
    fw::RecordBlock b{};
    fw::encode_record(*r, b);
    std::fputs(b.data(), stdout);
    return 0;
  }
  if (cmd == "verify-slot") return verify_slot_command(disk, *r, argc, argv, i);
  if (cmd == "grubenv") {
    if (i != argc) return usage();
    std::fputs(fw::grub_env_lines(*r).c_str(), stdout);
    return 0;
  }
  if (cmd == "grub-booted") return grub_booted_command(disk, *r, argc, argv, i);
  if ((cmd != "mark-good" && cmd != "mark-bad") || i >= argc) return usage();
  return mark_command(disk, *r, cmd, argc, argv, i);
}
