#include "arcsym/fwupdate/disk.hpp"

#include <fcntl.h>
#include <linux/fs.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>

namespace arcsym::fwupdate {

namespace {

constexpr std::string_view kKeyringMagic = "arcsym-keyring 1\n";

}  // namespace

Disk::~Disk() {
  if (fd_ >= 0) ::close(fd_);
}

bool Disk::fail(std::string what) {
  error_ = path_ + ": " + std::move(what);
  return false;
}

bool Disk::open(const std::string& path, bool writable) {
  path_ = path;
  fd_ = ::open(path.c_str(), (writable ? O_RDWR : O_RDONLY) | O_CLOEXEC);
  if (fd_ < 0) return fail(std::strerror(errno));
  // One writer at a time: two deploys, or a deploy and the boot loader's step, must not
  // interleave their record updates. (A running qemu holds its own locks on the image.)
  if (::flock(fd_, (writable ? LOCK_EX : LOCK_SH) | LOCK_NB) != 0)
    return fail(errno == EWOULDBLOCK ? "in use by another arcsym-fw or arcsym-bootctl"
                                     : std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) return fail(std::strerror(errno));
  if (S_ISBLK(st.st_mode)) {
    unsigned long long bytes = 0;
    if (::ioctl(fd_, BLKGETSIZE64, &bytes) != 0) return fail(std::strerror(errno));
    size_ = bytes;
  } else {
    size_ = static_cast<std::uint64_t>(st.st_size);
  }
  if (size_ < kFirstSlotOffset) return fail("too small to be an arcsym target disk");
  return true;
}

bool Disk::read_at(std::uint64_t offset, std::span<char> out) {
  if (offset + out.size() > size_) return fail("read beyond the end of the disk");
  std::size_t done = 0;
  while (done < out.size()) {
    const ssize_t n =
        ::pread(fd_, out.data() + done, out.size() - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return fail(n < 0 ? std::strerror(errno) : "unexpected end of disk");
    done += static_cast<std::size_t>(n);
  }
  return true;
}

bool Disk::write_at(std::uint64_t offset, std::span<const char> data) {
  if (offset + data.size() > size_) return fail("write beyond the end of the disk");
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n =
        ::pwrite(fd_, data.data() + done, data.size() - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return fail(n < 0 ? std::strerror(errno) : "short write");
    done += static_cast<std::size_t>(n);
  }
  return true;
}

bool Disk::sync() {
  if (::fdatasync(fd_) != 0) return fail(std::string("fdatasync: ") + std::strerror(errno));
  return true;
}

void Disk::drop_cache(std::uint64_t offset, std::uint64_t length) {
  ::posix_fadvise(fd_, static_cast<off_t>(offset), static_cast<off_t>(length), POSIX_FADV_DONTNEED);
}

std::optional<BootRecord> Disk::read_record() {
  RecordBlock c0{}, c1{};
  if (!read_at(kRecordOffset[0], c0) || !read_at(kRecordOffset[1], c1)) return std::nullopt;
  std::string why;
  int winner = -1;
  auto r = pick_record(c0, c1, &winner, &why);
  if (!r) {
    fail(why);
    return std::nullopt;
  }
  last_copy_ = winner;
  last_sequence_ = r->sequence;
  return r;
}

bool Disk::write_record(BootRecord& r) {
  // Always relative to what is on the disk now, not to what the caller once read.
  RecordBlock c0{}, c1{};
  if (!read_at(kRecordOffset[0], c0) || !read_at(kRecordOffset[1], c1)) return false;
  int winner = -1;
  const auto current = pick_record(c0, c1, &winner, nullptr);
  const int target = current ? 1 - winner : 0;
  r.sequence = current ? current->sequence + 1 : 1;
  RecordBlock block{};
  std::string why;
  if (!encode_record(r, block, &why)) return fail(why);
  if (!write_at(kRecordOffset[target], block) || !sync()) return false;
  last_copy_ = target;
  last_sequence_ = r.sequence;
  return true;
}

std::optional<std::string> Disk::read_keyring() {
  std::string block(kKeyringBytes, '\0');
  if (!read_at(kKeyringOffset, block)) return std::nullopt;
  // Layout: magic, then "<length> <crc32>\n", then the PEM.
  if (block.compare(0, kKeyringMagic.size(), kKeyringMagic) != 0) {
    fail("no keyring (was the disk made by `tools/arcsym target-disk`?)");
    return std::nullopt;
  }
  unsigned long len = 0, crc = 0;
  int used = 0;
  if (std::sscanf(block.c_str() + kKeyringMagic.size(), "%lu %lx\n%n", &len, &crc, &used) != 2 ||
      used == 0 || kKeyringMagic.size() + static_cast<std::size_t>(used) + len > block.size()) {
    fail("keyring header unreadable");
    return std::nullopt;
  }
  std::string pem = block.substr(kKeyringMagic.size() + static_cast<std::size_t>(used), len);
  if (crc32(0L, reinterpret_cast<const Bytef*>(pem.data()), static_cast<uInt>(pem.size())) != crc) {
    fail("keyring damaged (CRC mismatch)");
    return std::nullopt;
  }
  return pem;
}

bool Disk::write_keyring(const std::string& pem) {
  char header[64];
  const unsigned long crc =
      crc32(0L, reinterpret_cast<const Bytef*>(pem.data()), static_cast<uInt>(pem.size()));
  std::snprintf(header, sizeof header, "%zu %08lx\n", pem.size(), crc);
  std::string block = std::string(kKeyringMagic) + header + pem;
  if (block.size() > kKeyringBytes) return fail("public key too large for the keyring");
  block.resize(kKeyringBytes, '\0');
  return write_at(kKeyringOffset, block) && sync();
}

}  // namespace arcsym::fwupdate
