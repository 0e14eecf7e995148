// arcsym-bootctl: the target's side of the boot-selection record (it runs in the target image,
// statically linked, no cryptography). The health check calls it to mark the booted slot:
//   arcsym-bootctl [--disk DEV] status
//   arcsym-bootctl [--disk DEV] mark-good SLOT
//   arcsym-bootctl [--disk DEV] mark-bad SLOT REASON...
#include <cstdio>
#include <cstring>
#include <string>

#include "arcsym/fwupdate/boot_policy.hpp"
#include "arcsym/fwupdate/disk.hpp"

namespace fw = arcsym::fwupdate;

namespace {

int usage() {
  std::fprintf(
      stderr,
      "usage: arcsym-bootctl [--disk DEV] status | mark-good SLOT | mark-bad SLOT REASON...\n"
      "  DEV defaults to /dev/vda; SLOT is A or B (the kernel's arcsym.slot=)\n");
  return 2;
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
  fw::Disk disk;
  if (!disk.open(dev, cmd != "status")) {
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
  if ((cmd != "mark-good" && cmd != "mark-bad") || i >= argc) return usage();
  const int slot = fw::slot_from_name(argv[i++]);
  if (slot < 0) return usage();
  std::string why, reason;
  for (; i < argc; ++i) {
    if (!reason.empty()) reason += ' ';
    reason.append(argv[i]);
  }
  const bool ok = cmd == "mark-good"
                      ? fw::mark_good(*r, slot, &why)
                      : fw::mark_bad(*r, slot, reason.empty() ? "unspecified" : reason, &why);
  if (!ok) {
    std::fprintf(stderr, "arcsym-bootctl %s: %s\n", cmd.c_str(), why.c_str());
    return 3;
  }
  if (!disk.write_record(*r)) {
    std::fprintf(stderr, "arcsym-bootctl: %s\n", disk.error().c_str());
    return 4;
  }
  std::printf("arcsym-bootctl: slot %s marked %s\n", fw::slot_name(slot),
              cmd == "mark-good" ? "good" : "bad");
  return 0;
}
