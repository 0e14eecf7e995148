#pragma once
// The bundle manifest: what the bundle is (target, version, build) and, for every part, its size
// and SHA-256. The signature covers exactly these bytes, so nothing in a bundle is trusted that
// the manifest does not pin. Text, one field per line:
//
//   arcsym-bundle 1
//   compatible arcsym-puma560-qemu-x86_64
//   version 2.0.0
//   build-id 5627e48...            (git commit, "-dirty" when the tree had changes)
//   created 1765598400             (seconds since the epoch: the commit's time)
//   part kernel 8123456 <sha256>
//   part rootfs 5735388 <sha256>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace arcsym::fwupdate {

struct ManifestPart {
  std::string name;
  std::uint64_t size = 0;
  std::string sha256;  ///< lower-case hex
};

struct Manifest {
  std::string compatible;
  std::string version;
  std::string build_id;
  std::uint64_t created = 0;
  std::vector<ManifestPart> parts;

  const ManifestPart* part(std::string_view name) const;
};

/// The manifest as text (what is signed).
std::string format_manifest(const Manifest& m);

/// Parses and checks a manifest: known format, every field present once, a version that
/// compare_versions understands, parts "kernel" and "rootfs", sane names and hashes.
std::optional<Manifest> parse_manifest(std::string_view text, std::string* why = nullptr);

/// True for MAJOR.MINOR.PATCH with decimal numbers.
bool valid_version(std::string_view v);

/// <0, 0, >0 as a is older than, equal to, newer than b (both valid_version).
int compare_versions(std::string_view a, std::string_view b);

}  // namespace arcsym::fwupdate
