#include "arcsym/fwupdate/deploy.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "arcsym/fwupdate/boot_policy.hpp"
#include "arcsym/fwupdate/bundle.hpp"
#include "arcsym/fwupdate/crypto.hpp"
#include "arcsym/fwupdate/disk.hpp"
#include "arcsym/fwupdate/install_protocol.hpp"
#include "arcsym/fwupdate/slot_writer.hpp"

namespace arcsym::fwupdate {

namespace {

Result refused(std::string m) {
  return {Outcome::refused, std::move(m)};
}
Result io_error(std::string m) {
  return {Outcome::io_error, std::move(m)};
}

/// An open bundle file and its size.
struct BundleFile {
  int fd = -1;
  std::uint64_t size = 0;
  ~BundleFile() {
    if (fd >= 0) ::close(fd);
  }
  bool open(const std::string& path, std::string& why) {
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    struct stat st {};
    if (fd < 0 || ::fstat(fd, &st) != 0) {
      why = path + ": " + std::strerror(errno);
      return false;
    }
    if (!S_ISREG(st.st_mode)) {
      why = path + ": not a regular file";
      return false;
    }
    size = static_cast<std::uint64_t>(st.st_size);
    return true;
  }
};

}  // namespace

Result create_disk(const DiskOptions& o) {
  std::ifstream pub(o.pubkey_path);
  if (!pub) return {Outcome::usage, o.pubkey_path + ": cannot read the public key"};
  std::stringstream pem;
  pem << pub.rdbuf();
  if (!key_fingerprint(pem.str()))
    return refused(o.pubkey_path +
                   ": not a public key in PEM (make one with `tools/arcsym keygen`)");
  if (o.slot_size < (1u << 20) || o.slot_size % 4096)
    return {Outcome::usage, "slot size must be a multiple of 4 KiB and at least 1 MiB"};
  const int flags = O_RDWR | O_CREAT | O_CLOEXEC | (o.force ? O_TRUNC : O_EXCL);
  const int fd = ::open(o.out_path.c_str(), flags, 0644);
  if (fd < 0)
    return io_error(o.out_path + ": " + std::strerror(errno) +
                    (errno == EEXIST ? " (--force to replace it)" : ""));
  const std::uint64_t total = kFirstSlotOffset + kSlots * o.slot_size;
  const bool sized = ::ftruncate(fd, static_cast<off_t>(total)) == 0;
  ::close(fd);
  if (!sized) return io_error(o.out_path + ": cannot size the disk: " + std::strerror(errno));

  {
    Disk disk;
    if (!disk.open(o.out_path, true)) return io_error(disk.error());
    BootRecord r;
    r.compatible = o.compatible;
    r.slot_size = o.slot_size;
    for (int i = 0; i < kSlots; ++i)
      r.slot[static_cast<std::size_t>(i)].offset =
          kFirstSlotOffset + static_cast<std::uint64_t>(i) * o.slot_size;
    if (!disk.write_keyring(pem.str()) || !disk.write_record(r)) return io_error(disk.error());
  }  // closed (and unlocked) before the first bundle is deployed through the normal path
  std::string done = "disk " + o.out_path + ": " + mib_text(total) + ", slots A and B of " +
                     mib_text(o.slot_size) + ", target '" + o.compatible + "'";
  if (o.initial_bundle.empty()) return {Outcome::ok, done + "; both slots empty"};

  DeployOptions d;
  d.tries = 0;
  d.progress = ProgressStyle::none;
  Result w = deploy(o.initial_bundle, o.out_path, d);
  if (w.outcome != Outcome::ok) return w;
  // Factory provisioning: the first image is good by decree, as a board leaves the factory.
  Disk disk;
  if (!disk.open(o.out_path, true)) return io_error(disk.error());
  auto rec = disk.read_record();
  if (!rec) return io_error(disk.error());
  SlotInfo& a = rec->slot[0];
  a.state = SlotState::good;
  a.tries_left = 0;
  a.reason = "provisioned by target-disk";
  rec->good_slot = 0;
  rec->try_slot = -1;
  if (!disk.write_record(*rec)) return io_error(disk.error());
  return {Outcome::ok, done + "; slot A holds " + a.version + " (good)"};
}

Result deploy(const std::string& bundle_path, const std::string& disk_path,
              const DeployOptions& o) {
  Disk disk;
  if (!disk.open(disk_path, true)) return io_error(disk.error());
  auto record = disk.read_record();
  if (!record) return io_error(disk.error());
  auto keyring = disk.read_keyring();
  if (!keyring) return io_error(disk.error());

  BundleFile bundle;
  std::string why;
  if (!bundle.open(bundle_path, why)) return io_error(why);
  // Everything is checked before the first byte is written.
  auto contents = read_bundle({bundle.fd, 0, bundle.size}, *keyring, "", &why);
  if (!contents) return refused("refused " + bundle_path + ": " + why + "; nothing written");
  const std::string policy = install_refusal(*record, contents->manifest.compatible,
                                             contents->manifest.version, bundle.size, o.force);
  if (!policy.empty())
    return refused("refused " + bundle_path + ": " + policy + "; nothing written");
  const auto whole = sha256_file(bundle_path, &why);
  if (!whole) return io_error(why);
  const std::string bundle_sha = *whole;
  const Manifest& m = contents->manifest;

  const int next = inactive_slot(*record);
  std::fprintf(stderr, "deploy: writing %s (%s, %s) to slot %s of %s\n", m.version.c_str(),
               m.build_id.c_str(), mib_text(bundle.size).c_str(), slot_name(next),
               disk_path.c_str());
  Progress progress(o.progress, std::string("slot ") + slot_name(next), bundle.size);
  std::uint64_t pos = 0;
  const ChunkSource source = [&](char* buf, std::size_t max, std::string& why) -> std::size_t {
    const ssize_t n = ::pread(bundle.fd, buf, max, static_cast<off_t>(pos));
    if (n <= 0) {
      why = bundle_path + ": read error";
      return 0;
    }
    pos += static_cast<std::uint64_t>(n);
    return static_cast<std::size_t>(n);
  };
  int target = -1;
  const Result w =
      write_inactive_slot(disk, {m.version, bundle.size, bundle_sha}, source, progress, target);
  if (w.outcome != Outcome::ok) return w;
  // The bytes read back are the bundle's; check them once more as the boot loader will.
  const auto written = disk.read_record();
  if (!written) return io_error(disk.error());
  std::string slot_why;
  if (!read_bundle({disk.fd(), written->slot[static_cast<std::size_t>(target)].offset, bundle.size},
                   *keyring, "", &slot_why)) {
    reject_slot(disk, target, "the written slot does not verify: " + slot_why);
    return io_error(std::string("slot ") + slot_name(target) +
                    ": the written slot does not verify: " + slot_why);
  }
  return activate_slot(disk, target, o.tries);
}

Result disk_status(const std::string& disk_path, bool raw) {
  Disk disk;
  if (!disk.open(disk_path, false)) return io_error(disk.error());
  auto r = disk.read_record();
  if (!r) return io_error(disk.error());
  RecordBlock block{};
  encode_record(*r, block);
  if (raw) return {Outcome::ok, std::string(block.data())};
  auto key = disk.read_keyring();
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line,
                "disk %s: target '%s', record #%llu, %llu boots; try %s, good %s, booted %s\n",
                disk_path.c_str(), r->compatible.c_str(),
                static_cast<unsigned long long>(r->sequence),
                static_cast<unsigned long long>(r->boot_count), slot_name(r->try_slot),
                slot_name(r->good_slot), slot_name(r->booted_slot));
  out += line;
  const auto fp = key ? key_fingerprint(*key) : std::nullopt;
  out += "  trusted key sha256:" + (fp ? fp->substr(0, 16) : std::string("(none)")) + "\n";
  out += "  slot  state      version   tries  bundle\n";
  for (int i = 0; i < kSlots; ++i) {
    const SlotInfo& s = r->slot[static_cast<std::size_t>(i)];
    std::snprintf(
        line, sizeof line, "  %-4s  %-9s  %-8s  %5d  %s%s%s\n", slot_name(i), to_string(s.state),
        s.version.empty() ? "-" : s.version.c_str(), s.tries_left,
        s.bundle_size ? mib_text(s.bundle_size).c_str() : "-",
        s.bundle_sha256.empty() ? "" : (" sha256:" + s.bundle_sha256.substr(0, 12)).c_str(),
        i == r->good_slot  ? "  <- good"
        : i == r->try_slot ? "  <- on trial"
                           : "");
    out += line;
    if (!s.reason.empty()) out += "        " + std::string(slot_name(i)) + ": " + s.reason + "\n";
  }
  if (!out.empty() && out.back() == '\n') out.pop_back();
  return {Outcome::ok, out};
}

}  // namespace arcsym::fwupdate
