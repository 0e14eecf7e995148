#pragma once
// The booted system's check of its own slot: the bundle the slot holds, read back from the disk
// and verified as a deploy verified it (the signature of the manifest against the disk's
// keyring, then every part's size and SHA-256, the members in the bundle's fixed order and
// nothing else). GRUB cannot check an Ed25519 signature; init runs this before the health
// check, so a slot that rotted or was altered on the disk is given up before it is called good.
//
// It reads the tar itself (ustar headers: name, size, type) instead of through libarchive, since
// arcsym-bootctl is linked statically into the image; the reading is bounded by the slot's size
// and by the members the bundle may hold.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "arcsym/fwupdate/manifest.hpp"

namespace arcsym::fwupdate {

/// A slot's bundle on an open disk: `size` bytes at `offset` of `fd`.
struct SlotBytes {
  int fd = -1;
  std::uint64_t offset = 0;
  std::uint64_t size = 0;
};

/// The manifest of a bundle whose signature (under `pub_pem`) and parts all hold; nullopt and
/// `why` at the first thing that does not.
std::optional<Manifest> check_slot_bundle(const SlotBytes& slot, std::string_view pub_pem,
                                          std::string* why);

}  // namespace arcsym::fwupdate
