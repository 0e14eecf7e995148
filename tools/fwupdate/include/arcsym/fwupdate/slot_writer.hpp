#pragma once
// Writing a bundle into the inactive slot, the part a deploy from the host and an install on
// the running target share: say on the disk that the slot is being overwritten, copy the bytes
// in synced chunks, read them back past the page cache and compare their SHA-256, and only then
// (activate_slot) offer the slot to the boot loader.

#include <cstdint>
#include <functional>
#include <string>

#include "arcsym/fwupdate/disk.hpp"
#include "arcsym/fwupdate/progress.hpp"
#include "arcsym/fwupdate/result.hpp"

namespace arcsym::fwupdate {

inline constexpr std::size_t kWriteChunk = 256 * 1024;

struct SlotImage {
  std::string version;
  std::uint64_t size = 0;
  std::string sha256;  ///< of the whole bundle, hex
};

/// Fills `buf` with up to `max` next bytes of the bundle; returns how many (0: the source
/// failed; `why` says how).
using ChunkSource = std::function<std::size_t(char* buf, std::size_t max, std::string& why)>;

/// Says on the disk that the inactive slot is being overwritten with `image` (state `writing`:
/// no boot loader is offered it from here on) and names it in `slot`. Refused when the image
/// does not fit. The first step of write_inactive_slot, and what the target does before RAUC
/// writes the slot.
Result mark_slot_writing(Disk& disk, const SlotImage& image, int& slot);

/// Writes the image into the inactive slot and reads it back. On success `slot` is the slot
/// written, in state `writing` still: nothing boots it until activate_slot().
Result write_inactive_slot(Disk& disk, const SlotImage& image, const ChunkSource& source,
                           Progress& progress, int& slot);

/// The written and verified slot goes on trial for `tries` boots.
Result activate_slot(Disk& disk, int slot, int tries);

/// Gives a written slot up (a later check failed): the record keeps booting the good slot.
void reject_slot(Disk& disk, int slot, const std::string& reason);

/// SHA-256 of `length` bytes of the disk from `offset`, read past the page cache.
std::optional<std::string> read_back_sha256(Disk& disk, std::uint64_t offset, std::uint64_t length);

}  // namespace arcsym::fwupdate
