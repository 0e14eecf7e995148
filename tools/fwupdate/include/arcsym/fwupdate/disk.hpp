#pragma once
// A target disk (an image file, or a block device on the target): the record's two copies, the
// keyring, and the slots' bytes. Every write is followed by fdatasync before it returns, so that
// what a caller was told is written is on the disk when the power goes.

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "arcsym/fwupdate/boot_record.hpp"

namespace arcsym::fwupdate {

class Disk {
 public:
  Disk() = default;
  Disk(const Disk&) = delete;
  Disk& operator=(const Disk&) = delete;
  ~Disk();

  /// Opens `path`; false and `error()` when it cannot be opened.
  bool open(const std::string& path, bool writable);
  const std::string& error() const { return error_; }
  const std::string& path() const { return path_; }
  std::uint64_t size() const { return size_; }
  int fd() const { return fd_; }

  /// The newer valid record copy; nullopt and `error()` when neither is valid.
  std::optional<BootRecord> read_record();
  /// Writes `r` with the next sequence number over the older copy, then syncs. `r.sequence`
  /// is updated. The other copy is left as it was: a torn write loses only this update.
  bool write_record(BootRecord& r);

  /// The provisioned public key (PEM); nullopt and `error()` when there is none.
  std::optional<std::string> read_keyring();
  bool write_keyring(const std::string& pem);

  bool read_at(std::uint64_t offset, std::span<char> out);
  bool write_at(std::uint64_t offset, std::span<const char> data);
  bool sync();
  /// Asks the kernel to forget its cached pages of a range, so a read-back reads the medium.
  void drop_cache(std::uint64_t offset, std::uint64_t length);

 private:
  bool fail(std::string what);

  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::string path_;
  std::string error_;
  int last_copy_ = -1;  ///< which copy read_record() found newest
  std::uint64_t last_sequence_ = 0;
};

}  // namespace arcsym::fwupdate
