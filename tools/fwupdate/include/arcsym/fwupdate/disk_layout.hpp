#pragma once
// Where things are on a target disk. The record says where the slots are; only the record's own
// place and the keyring's are fixed, so that every reader (the boot loader, the deploy tool, the
// target's health check) finds them without being told.
//
//   0       protective MBR and the primary GPT (up to 17 KiB; tools/target/bootloader.sh)
//   32 KiB  boot-selection record, copy 0 (4 KiB), in the gap the GPT leaves before its first
//           partition, where U-Boot boards keep their environment
//   36 KiB  boot-selection record, copy 1 (4 KiB): a write goes to the older copy, so a power
//           cut during it leaves the newer one intact
//   40 KiB  keyring: the public key bundles must be signed with (PEM, provisioned once)
//   1 MiB   slot A, then slot B (GPT partitions 1 and 2): each holds one bundle, byte for byte
//           as it was signed; GRUB reads the kernel and the rootfs out of it (a tar)
//   then    the EFI system partition (GRUB, its environment block) and the backup GPT

#include <cstdint>

namespace arcsym::fwupdate {

inline constexpr std::uint64_t kRecordBytes = 4096;
inline constexpr std::uint64_t kRecordOffset[2] = {32768, 36864};
inline constexpr std::uint64_t kKeyringOffset = 40960;
inline constexpr std::uint64_t kKeyringBytes = 4096;
inline constexpr std::uint64_t kFirstSlotOffset = 1024 * 1024;
inline constexpr int kSlots = 2;

/// "A" or "B" for 0 or 1; "none" otherwise.
inline const char* slot_name(int slot) {
  return slot == 0 ? "A" : slot == 1 ? "B" : "none";
}

/// 0 for "A"/"a", 1 for "B"/"b", -1 for anything else.
inline int slot_from_name(const char* s) {
  if (!s || !s[0] || s[1]) return -1;
  return (s[0] == 'A' || s[0] == 'a') ? 0 : (s[0] == 'B' || s[0] == 'b') ? 1 : -1;
}

}  // namespace arcsym::fwupdate
