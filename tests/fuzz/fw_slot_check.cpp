// Fuzz harness: the booted system's check of its own slot (tools/fwupdate/src/slot_check.cpp:
// its own bounded ustar reader, the signature, every part sized and hashed), on a memfd holding
// the input as the slot's range of the disk. The key is the public half of the pair that signed
// the seed corpus (the private half was thrown away): inputs that keep the seed's manifest and
// signature reach the part walk, everything else the header reading before the signature.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "arcsym/fwupdate/slot_check.hpp"

using namespace arcsym::fwupdate;

namespace {

constexpr const char* kSeedKey =
    "-----BEGIN PUBLIC KEY-----\n"
    "MCowBQYDK2VwAyEABJ6zDqU6sHNcTO5Y0gnjPol0b8SWvg4aKJ45gZB6JUg=\n"
    "-----END PUBLIC KEY-----\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const int fd = ::memfd_create("slot", MFD_CLOEXEC);
  if (fd < 0 || ::ftruncate(fd, 0) != 0) std::abort();
  if (size > 0 && ::pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) std::abort();
  std::string why;
  const auto m = check_slot_bundle({fd, 0, size}, kSeedKey, &why);
  if (!m && why.empty()) std::abort();                    // every refusal says why
  if (m && m->compatible != "arcsym-fuzz") std::abort();  // only the seed's manifest is signed
  return 0;
}
