#include "arcsym/fwupdate/slot_writer.hpp"

#include <vector>

#include "arcsym/fwupdate/boot_policy.hpp"
#include "arcsym/fwupdate/crypto.hpp"

namespace arcsym::fwupdate {

namespace {

Result io_error(std::string m) {
  return {Outcome::io_error, std::move(m)};
}

}  // namespace

std::optional<std::string> read_back_sha256(Disk& disk, std::uint64_t offset,
                                            std::uint64_t length) {
  disk.drop_cache(offset, length);
  std::vector<char> buf(kWriteChunk);
  Sha256 h;
  for (std::uint64_t pos = 0; pos < length;) {
    const std::size_t n =
        static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), length - pos));
    if (!disk.read_at(offset + pos, std::span<char>(buf.data(), n))) return std::nullopt;
    h.update(buf.data(), n);
    pos += n;
  }
  return h.hex();
}

Result mark_slot_writing(Disk& disk, const SlotImage& image, int& slot) {
  auto record = disk.read_record();
  if (!record) return io_error(disk.error());
  slot = inactive_slot(*record);
  SlotInfo& s = record->slot[static_cast<std::size_t>(slot)];
  if (image.size > record->slot_size) return {Outcome::refused, "the bundle does not fit the slot"};
  // A power cut from here on leaves a record that never offers the slot to the loader.
  s = SlotInfo{SlotState::writing,         image.version, s.offset, image.size, image.sha256, 0,
               "interrupted while writing"};
  if (record->try_slot == slot) record->try_slot = -1;
  if (!disk.write_record(*record)) return io_error(disk.error());
  return {Outcome::ok, ""};
}

Result write_inactive_slot(Disk& disk, const SlotImage& image, const ChunkSource& source,
                           Progress& progress, int& slot) {
  const Result marked = mark_slot_writing(disk, image, slot);
  if (marked.outcome != Outcome::ok) return marked;
  auto record = disk.read_record();
  if (!record) return io_error(disk.error());
  const std::uint64_t offset = record->slot[static_cast<std::size_t>(slot)].offset;

  std::vector<char> buf(kWriteChunk);
  for (std::uint64_t pos = 0; pos < image.size;) {
    const std::size_t want =
        static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), image.size - pos));
    std::string why;
    const std::size_t n = source(buf.data(), want, why);
    if (n == 0 || n > want) return io_error("reading the bundle: " + why);
    // Synced chunk by chunk: the progress counts bytes on the medium, not in the page cache.
    if (!disk.write_at(offset + pos, std::span<const char>(buf.data(), n)) || !disk.sync())
      return io_error(disk.error());
    pos += n;
    progress.update(pos);
  }
  progress.finish();

  const auto back = read_back_sha256(disk, offset, image.size);
  if (!back || *back != image.sha256) {
    const std::string reason = back ? "read-back differs from the bundle" : "read-back failed";
    reject_slot(disk, slot, reason);
    return io_error(std::string("slot ") + slot_name(slot) + ": " + reason +
                    "; the record still boots the good slot");
  }
  return {Outcome::ok, ""};
}

Result activate_slot(Disk& disk, int slot, int tries) {
  auto record = disk.read_record();
  if (!record) return io_error(disk.error());
  SlotInfo& s = record->slot[static_cast<std::size_t>(slot)];
  s.state = SlotState::installed;
  s.tries_left = tries;
  s.reason = "";
  record->try_slot = tries > 0 ? slot : -1;
  if (!disk.write_record(*record)) return io_error(disk.error());
  return {Outcome::ok, std::string("slot ") + slot_name(slot) + " holds " + s.version +
                           ", read back and verified; the next boot tries it (" +
                           std::to_string(tries) + (tries == 1 ? " attempt" : " attempts") +
                           "); its health check makes it the good slot"};
}

void reject_slot(Disk& disk, int slot, const std::string& reason) {
  auto record = disk.read_record();
  if (!record) return;
  SlotInfo& s = record->slot[static_cast<std::size_t>(slot)];
  s.state = SlotState::bad;
  s.tries_left = 0;
  s.reason = clean_reason(reason);
  if (record->try_slot == slot) record->try_slot = -1;
  disk.write_record(*record);
}

}  // namespace arcsym::fwupdate
