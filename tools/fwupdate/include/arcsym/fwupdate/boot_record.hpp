#pragma once
// The boot-selection record: which slot to try, how many boots it has left, which slot is known
// good, and why a slot was given up. It plays the part of U-Boot's redundant environment with
// bootcount, or GRUB's grubenv: the boot loader reads it and decrements the try counter before
// booting; the booted system's health check marks its slot good or bad.
//
// On disk it is plain text (readable with `dd | strings` when something went wrong), NUL padded
// to 4 KiB, closed by a CRC-32 line over everything before it. Encoding and decoding are pure.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "arcsym/fwupdate/disk_layout.hpp"

namespace arcsym::fwupdate {

enum class SlotState {
  empty,      ///< nothing was ever written
  writing,    ///< a deploy started writing; the contents are not a bundle until it ends
  installed,  ///< a verified bundle, waiting for its trial boots
  good,       ///< booted and passed its health check
  bad,        ///< failed its health check, its read-back, or ran out of boot attempts
};

const char* to_string(SlotState s);
std::optional<SlotState> slot_state_from(std::string_view s);

struct SlotInfo {
  SlotState state = SlotState::empty;
  std::string version;       ///< of the bundle in the slot ("" when none)
  std::uint64_t offset = 0;  ///< byte offset of the slot on the disk
  std::uint64_t bundle_size = 0;
  std::string bundle_sha256;  ///< hex; what a read-back and the boot loader compare against
  int tries_left = 0;         ///< boots the loader still grants an installed slot
  std::string reason;         ///< why the slot is bad, or the last health verdict ("" none)
};

struct BootRecord {
  std::uint64_t sequence = 0;  ///< the newer of the two valid copies wins
  std::string compatible;      ///< bundles must name exactly this target
  std::uint64_t slot_size = 0;
  int try_slot = -1;     ///< slot on trial (-1 none)
  int good_slot = -1;    ///< last slot that passed its health check (-1 none)
  int booted_slot = -1;  ///< what the loader booted last (-1 none yet)
  std::uint64_t boot_count = 0;
  std::array<SlotInfo, kSlots> slot;
};

using RecordBlock = std::array<char, kRecordBytes>;

/// Encodes `r` into one record block. False (and `why`) when it does not fit.
bool encode_record(const BootRecord& r, RecordBlock& out, std::string* why = nullptr);

/// Decodes one copy. nullopt (and `why`) for a torn, blank or foreign block.
std::optional<BootRecord> decode_record(std::span<const char> block, std::string* why = nullptr);

/// The newer valid copy of the two (its index in `winner`), or nullopt with both reasons in `why`.
std::optional<BootRecord> pick_record(std::span<const char> copy0, std::span<const char> copy1,
                                      int* winner = nullptr, std::string* why = nullptr);

/// Text of a reason made fit for the record: one line, printable, at most 300 characters.
std::string clean_reason(std::string_view reason);

}  // namespace arcsym::fwupdate
