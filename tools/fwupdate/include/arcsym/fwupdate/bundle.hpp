#pragma once
// The release bundle: one POSIX tar (ustar) file, as Mender's artifacts are, so that `tar tvf`
// lists it. Members, in this order and no others:
//
//   manifest       the text of manifest.hpp (what is signed)
//   manifest.sig   Ed25519 signature of the manifest's bytes (64 bytes)
//   <part>...      every part the manifest lists, in its order (kernel, rootfs)
//
// A deploy copies the bundle byte for byte into a slot; the boot loader reads it back from there
// with the same reader, so a slot is verified exactly as the bundle was.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "arcsym/fwupdate/manifest.hpp"

namespace arcsym::fwupdate {

/// Bytes to read a bundle from: a whole file, or a slot's range of a disk.
struct BundleSource {
  int fd = -1;
  std::uint64_t offset = 0;
  std::uint64_t size = 0;
};

struct PartFile {
  std::string name;
  std::string path;
};

/// Writes a bundle reproducibly (fixed owner, mode and `mtime`; members in the given order).
/// Written to OUT.tmp and renamed, so an interrupted write leaves no half bundle behind.
bool write_bundle(const std::string& out_path, const std::string& manifest_text,
                  const std::string& signature, const std::vector<PartFile>& parts,
                  std::uint64_t mtime, std::string* why);

struct BundleContents {
  Manifest manifest;
  std::string manifest_text;
  bool signature_checked = false;
};

/// Reads a bundle in one pass. With `pub_pem` the signature is checked before anything else in
/// the bundle is believed; without it (inspection only) it is not. Every part is hashed and
/// sized against the manifest; a missing, extra, reordered or altered member is an error.
/// With `extract_dir`, the parts are written there as files named after the parts.
std::optional<BundleContents> read_bundle(const BundleSource& src, std::string_view pub_pem,
                                          const std::string& extract_dir, std::string* why);

}  // namespace arcsym::fwupdate
