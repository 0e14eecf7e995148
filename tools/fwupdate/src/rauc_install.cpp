#include "arcsym/fwupdate/rauc_install.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "arcsym/fwupdate/boot_policy.hpp"
#include "arcsym/fwupdate/crypto.hpp"
#include "arcsym/fwupdate/disk.hpp"
#include "arcsym/fwupdate/disk_layout.hpp"
#include "arcsym/fwupdate/install_protocol.hpp"
#include "arcsym/fwupdate/slot_check.hpp"
#include "arcsym/fwupdate/slot_writer.hpp"
#include "arcsym/fwupdate/unique_fd.hpp"

namespace arcsym::fwupdate {

namespace {

std::string read_small_file(const char* path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str().substr(0, 4096);
}

void write_small_file(const char* path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
}

int refuse(const std::string& why) {
  std::printf("arcsym-bootctl rauc-handler: refused: %s\n", why.c_str());
  write_small_file(kInstallRefusalFile, why + "\n");
  return 3;
}

int io_failure(const std::string& why) {
  std::printf("arcsym-bootctl rauc-handler: %s\n", why.c_str());
  return 4;
}

std::string env_or_empty(const EnvLookup& env, const char* name) {
  const char* v = env(name);
  return v ? v : "";
}

int pre_install(Disk& disk, int slot, const EnvLookup& env, const InstallOptions& options) {
  const auto record = disk.read_record();
  const auto key = disk.read_keyring();
  if (!record || !key) return io_failure(disk.error());
  if (slot != inactive_slot(*record))
    return refuse(std::string("RAUC would write slot ") + slot_name(slot) +
                  ", but the record's inactive slot is " + slot_name(inactive_slot(*record)) +
                  " (the running slot has not passed its health check)");
  const std::string image = env_or_empty(env, "RAUC_BUNDLE_MOUNT_POINT") + "/slot.img";
  UniqueFd fd{::open(image.c_str(), O_RDONLY | O_CLOEXEC)};
  struct stat st {};
  if (fd.fd < 0 || ::fstat(fd.fd, &st) != 0)
    return refuse("the bundle holds no slot image (" + image + ": " + std::strerror(errno) + ")");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  std::string why;
  // The seal the booted system checks before its health check: refused now rather than
  // written and given up at the next boot.
  const auto m = check_slot_bundle({fd.fd, 0, size}, *key, &why);
  if (!m) return refuse("the slot image is not sealed for this disk: " + why);
  // RAUC verified its manifest's signature; the image inside must tell the same.
  const std::string raucm = env_or_empty(env, "RAUC_BUNDLE_MOUNT_POINT") + "/manifest.raucm";
  const RaucUpdate u = parse_rauc_manifest(read_small_file(raucm.c_str()));
  if (m->version != u.version || m->compatible != u.compatible)
    return refuse("RAUC's manifest says '" + u.compatible + "' " + u.version +
                  ", the slot image inside says '" + m->compatible + "' " + m->version);
  const std::string policy =
      install_refusal(*record, m->compatible, m->version, size, options.force);
  if (!policy.empty()) return refuse(policy);
  const auto sha = sha256_file(image, &why);
  if (!sha) return io_failure(why);
  int marked = -1;
  const Result r = mark_slot_writing(disk, {m->version, size, *sha}, marked);
  if (r.outcome == Outcome::refused) return refuse(r.message);
  if (r.outcome != Outcome::ok) return io_failure(r.message);
  write_small_file(kInstallStartedFile, std::string(slot_name(marked)) + " " + m->version + "\n");
  std::printf("arcsym-bootctl rauc-handler: slot %s may take %s; marked writing\n",
              slot_name(marked), m->version.c_str());
  return 0;
}

int post_install(Disk& disk, int slot, const InstallOptions& options) {
  const auto record = disk.read_record();
  if (!record) return io_failure(disk.error());
  const SlotInfo& s = record->slot[static_cast<std::size_t>(slot)];
  if (s.state != SlotState::writing)
    return io_failure(std::string("slot ") + slot_name(slot) +
                      " was not marked writing before RAUC wrote it");
  const auto back = read_back_sha256(disk, s.offset, s.bundle_size);
  if (!back || *back != s.bundle_sha256) {
    const std::string reason =
        back ? "read-back differs from the image RAUC wrote" : "read-back failed";
    reject_slot(disk, slot, reason);
    return io_failure(std::string("slot ") + slot_name(slot) + ": " + reason);
  }
  const Result r = activate_slot(disk, slot, options.tries);
  std::printf("arcsym-bootctl rauc-handler: %s\n", r.message.c_str());
  return r.outcome == Outcome::ok ? 0 : 4;
}

}  // namespace

RaucUpdate parse_rauc_manifest(std::string_view text) {
  RaucUpdate u;
  bool in_update = false;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t nl = std::min(text.find('\n', at), text.size());
    std::string_view line = text.substr(at, nl - at);
    at = nl + 1;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
    if (line.starts_with('[')) {
      in_update = line == "[update]";
      continue;
    }
    if (!in_update) continue;
    const auto eq = line.find('=');
    if (eq == std::string_view::npos) continue;
    const std::string_view key = line.substr(0, eq), value = line.substr(eq + 1);
    if (key == "compatible") u.compatible = value;
    if (key == "version") u.version = value;
  }
  return u;
}

std::string format_install_options(const InstallOptions& o) {
  return "tries " + std::to_string(o.tries) + "\nforce " + (o.force ? "1" : "0") + "\n";
}

InstallOptions parse_install_options(std::string_view text) {
  InstallOptions o;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t nl = std::min(text.find('\n', at), text.size());
    const std::string_view line = text.substr(at, nl - at);
    at = nl + 1;
    int n = 0;
    const auto num = [&](std::string_view v) {
      const auto res = std::from_chars(v.data(), v.data() + v.size(), n);
      return res.ec == std::errc() && res.ptr == v.data() + v.size();
    };
    if (line.substr(0, 6) == "tries " && num(line.substr(6)) && n >= 1 && n <= 9)
      o.tries = n;
    else if (line == "force 1")
      o.force = true;
  }
  return o;
}

std::optional<int> rauc_target_slot(const EnvLookup& env, std::string* why) {
  const std::string targets = env_or_empty(env, "RAUC_TARGET_SLOTS");
  const std::string first = targets.substr(0, targets.find(' '));
  if (first.empty() || first.size() > 3 ||
      first.find_first_not_of("0123456789") != std::string::npos) {
    if (why) *why = "RAUC_TARGET_SLOTS names no slot ('" + targets.substr(0, 64) + "')";
    return std::nullopt;
  }
  const std::string var = "RAUC_SLOT_BOOTNAME_" + first;
  const int slot = slot_from_name(env_or_empty(env, var.c_str()).c_str());
  if (slot < 0) {
    if (why) *why = var + " is not A or B";
    return std::nullopt;
  }
  return slot;
}

int rauc_handler(const std::string& device, std::string_view stage, const EnvLookup& env) {
  std::string why;
  const auto slot = rauc_target_slot(env, &why);
  if (!slot) return refuse(why);
  const InstallOptions options = parse_install_options(read_small_file(kInstallOptionsFile));
  Disk disk;
  if (!disk.open(device, true)) return io_failure(disk.error());
  if (stage == "pre-install") return pre_install(disk, *slot, env, options);
  if (stage == "post-install") return post_install(disk, *slot, options);
  return io_failure("unknown handler stage '" + std::string(stage) + "'");
}

}  // namespace arcsym::fwupdate
