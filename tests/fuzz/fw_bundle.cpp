// Fuzz harness: the release bundle reader (tools/fwupdate/src/bundle.cpp: a ustar through
// libarchive, its manifest, every part sized and hashed), in inspection mode (no key: nothing
// can forge the signature, and everything before the signature check is what this reaches),
// from a memfd holding the input as the boot loader reads a slot's range of a disk.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "arcsym/fwupdate/bundle.hpp"

using namespace arcsym::fwupdate;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const int fd = ::memfd_create("bundle", MFD_CLOEXEC);
  if (fd < 0 || ::ftruncate(fd, 0) != 0) std::abort();
  if (size > 0 && ::pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) std::abort();
  std::string why;
  const auto b = read_bundle({fd, 0, size}, "", "", &why);
  if (!b && why.empty()) std::abort();
  if (b && b->signature_checked) std::abort();  // no key was given
  return 0;
}
