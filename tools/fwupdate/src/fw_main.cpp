// arcsym-fw: the host side of flash-style updates. `tools/arcsym keygen|release|target-disk|
// deploy|target-boot` call it; it can be used directly as well (arcsym-fw --help).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "arcsym/fwupdate/bundle.hpp"
#include "arcsym/fwupdate/crypto.hpp"
#include "arcsym/fwupdate/deploy.hpp"
#include "arcsym/fwupdate/install_client.hpp"

namespace fw = arcsym::fwupdate;

namespace {

int report(const fw::Result& r, const char* what) {
  if (r.outcome == fw::Outcome::ok) {
    std::printf("%s\n", r.message.c_str());
    return 0;
  }
  std::fprintf(stderr, "arcsym-fw %s: %s\n", what, r.message.c_str());
  return static_cast<int>(r.outcome);
}

int cmd_keygen(const std::string& prefix) {
  std::string why;
  const std::filesystem::path dir = std::filesystem::path(prefix).parent_path();
  std::error_code ec;
  if (!dir.empty()) std::filesystem::create_directories(dir, ec);
  if (!fw::generate_keypair(prefix + ".key", prefix + ".pub", &why)) {
    std::fprintf(stderr, "arcsym-fw keygen: %s\n", why.c_str());
    return 3;
  }
  std::printf(
      "wrote %s.key (private, mode 0600: keep it off the target and out of git) and %s.pub\n",
      prefix.c_str(), prefix.c_str());
  return 0;
}

struct BundleArgs {
  std::string kernel, rootfs, version, compatible, build_id, key, out;
  std::uint64_t created = 0;
};

int cmd_bundle(const BundleArgs& a) {
  fw::Manifest m;
  m.compatible = a.compatible;
  m.version = a.version;
  m.build_id = a.build_id;
  m.created = a.created;
  std::string why;
  for (const auto& [name, path] :
       {std::pair{std::string("kernel"), a.kernel}, std::pair{std::string("rootfs"), a.rootfs}}) {
    auto sha = fw::sha256_file(path, &why);
    if (!sha) {
      std::fprintf(stderr, "arcsym-fw bundle: %s\n", why.c_str());
      return 4;
    }
    m.parts.push_back({name, std::filesystem::file_size(path), *sha});
  }
  const std::string text = fw::format_manifest(m);
  // Refuse what a deploy would refuse, at the source.
  if (!fw::parse_manifest(text, &why)) {
    std::fprintf(stderr, "arcsym-fw bundle: %s\n", why.c_str());
    return 2;
  }
  auto sig = fw::sign(a.key, text, &why);
  if (!sig) {
    std::fprintf(stderr, "arcsym-fw bundle: %s\n", why.c_str());
    return 3;
  }
  if (!fw::write_bundle(a.out, text, *sig, {{"kernel", a.kernel}, {"rootfs", a.rootfs}}, a.created,
                        &why)) {
    std::fprintf(stderr, "arcsym-fw bundle: %s\n", why.c_str());
    return 4;
  }
  auto sha = fw::sha256_file(a.out, &why);
  std::printf("%s: version %s, build %s, %ju bytes, sha256 %s\n", a.out.c_str(), a.version.c_str(),
              a.build_id.c_str(), static_cast<std::uintmax_t>(std::filesystem::file_size(a.out)),
              sha ? sha->c_str() : "?");
  return 0;
}

int cmd_inspect(const std::string& path, const std::string& pubkey) {
  std::string pem, why;
  if (!pubkey.empty()) {
    FILE* f = std::fopen(pubkey.c_str(), "r");
    if (!f) {
      std::fprintf(stderr, "arcsym-fw inspect: %s: cannot read\n", pubkey.c_str());
      return 2;
    }
    char buf[4096];
    pem.assign(buf, std::fread(buf, 1, sizeof buf, f));
    std::fclose(f);
  }
  FILE* b = std::fopen(path.c_str(), "rb");
  if (!b) {
    std::fprintf(stderr, "arcsym-fw inspect: %s: cannot open\n", path.c_str());
    return 4;
  }
  auto c = fw::read_bundle({fileno(b), 0, std::filesystem::file_size(path)}, pem, "", &why);
  std::fclose(b);
  if (!c) {
    std::fprintf(stderr, "arcsym-fw inspect: %s: %s\n", path.c_str(), why.c_str());
    return 3;
  }
  std::printf("%s", c->manifest_text.c_str());
  std::printf("# parts match their hashes; signature %s\n",
              c->signature_checked ? "verified" : "NOT checked (no --pubkey)");
  return 0;
}

fw::ProgressStyle progress_from(const std::string& s) {
  if (s == "bar") return fw::ProgressStyle::bar;
  if (s == "lines") return fw::ProgressStyle::lines;
  if (s == "none") return fw::ProgressStyle::none;
  return fw::ProgressStyle::automatic;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"arcsym-fw: signed bundles, A/B target disks, deploy"};
  app.require_subcommand(1);

  std::string prefix;
  auto* keygen = app.add_subcommand("keygen", "make an Ed25519 signing key pair PREFIX.key/.pub");
  keygen->add_option("--out", prefix, "path prefix of the two files")->required();

  BundleArgs ba;
  auto* bundle = app.add_subcommand("bundle", "sign and write a release bundle");
  bundle->add_option("--kernel", ba.kernel, "kernel image")->required()->check(CLI::ExistingFile);
  bundle->add_option("--rootfs", ba.rootfs, "root file system (initramfs)")
      ->required()
      ->check(CLI::ExistingFile);
  bundle->add_option("--version", ba.version, "MAJOR.MINOR.PATCH")->required();
  bundle->add_option("--compatible", ba.compatible, "target compatibility string")->required();
  bundle->add_option("--build-id", ba.build_id, "build identity (git commit)")->required();
  bundle->add_option("--created", ba.created, "seconds since the epoch (the commit's time)")
      ->required();
  bundle->add_option("--key", ba.key, "Ed25519 private key (PEM)")->required();
  bundle->add_option("--out", ba.out, "bundle file")->required();

  std::string inspect_path, inspect_key;
  auto* inspect = app.add_subcommand("inspect", "print a bundle's manifest and check its parts");
  inspect->add_option("bundle", inspect_path)->required();
  inspect->add_option("--pubkey", inspect_key, "also check the signature against this key");

  fw::DiskOptions dopt;
  std::uint64_t slot_mib = 64;
  auto* disk = app.add_subcommand("disk-create", "make a target disk with two slots");
  disk->add_option("--out", dopt.out_path, "disk image file")->required();
  disk->add_option("--pubkey", dopt.pubkey_path, "the key bundles must be signed with")->required();
  disk->add_option("--compatible", dopt.compatible, "the target's compatibility string")
      ->required();
  disk->add_option("--slot-mib", slot_mib, "size of each slot in MiB (default 64)");
  disk->add_option("--bundle", dopt.initial_bundle, "first bundle, into slot A, marked good");
  disk->add_flag("--force", dopt.force, "replace an existing file");

  std::string bundle_path, disk_path;
  fw::DeployOptions deopt;
  std::string progress = "auto";
  auto* dep =
      app.add_subcommand("deploy", "verify a bundle, write it to the inactive slot, switch");
  dep->add_option("bundle", bundle_path)->required();
  std::string to;
  auto* disk_opt = dep->add_option("--disk", disk_path, "target disk image (the target is off)");
  auto* to_opt = dep->add_option("--to", to,
                                 "ADDRESS:PORT of a running target's `arcsym-bootctl "
                                 "serve-install` (through qemu's 127.0.0.1 forward); BUNDLE "
                                 "is then RAUC's .raucb, installed by RAUC on the target");
  disk_opt->excludes(to_opt);
  dep->add_flag("--force", deopt.force, "allow a downgrade");
  dep->add_option("--tries", deopt.tries, "trial boots before the new slot is given up (default 3)")
      ->check(CLI::Range(1, 9));  // GRUB's script counts a slot's boots up to 9
  dep->add_option("--progress", progress, "auto|bar|lines|none (default auto: a bar on a terminal)")
      ->check(CLI::IsMember({"auto", "bar", "lines", "none"}));

  bool raw = false;
  auto* status = app.add_subcommand("status", "print the boot-selection record");
  std::string status_to;
  auto* status_disk = status->add_option("--disk", disk_path, "target disk image");
  status->add_option("--to", status_to, "ADDRESS:PORT of a running target's serve-install")
      ->excludes(status_disk);
  status->add_flag("--raw", raw, "the record's own key-value text");

  CLI11_PARSE(app, argc, argv);
  if (*keygen) return cmd_keygen(prefix);
  if (*bundle) return cmd_bundle(ba);
  if (*inspect) return cmd_inspect(inspect_path, inspect_key);
  if (*disk) {
    dopt.slot_size = slot_mib << 20;
    return report(fw::create_disk(dopt), "disk-create");
  }
  if (*dep) {
    deopt.progress = progress_from(progress);
    if (!to.empty()) return report(fw::deploy_remote(bundle_path, to, deopt), "deploy");
    if (disk_path.empty()) {
      std::fprintf(stderr, "arcsym-fw deploy: give --disk DISK or --to ADDRESS:PORT\n");
      return 2;
    }
    return report(fw::deploy(bundle_path, disk_path, deopt), "deploy");
  }
  if (*status) {
    if (!status_to.empty()) return report(fw::remote_status(status_to), "status");
    if (disk_path.empty()) {
      std::fprintf(stderr, "arcsym-fw status: give --disk DISK or --to ADDRESS:PORT\n");
      return 2;
    }
    return report(fw::disk_status(disk_path, raw), "status");
  }
  return 2;
}
