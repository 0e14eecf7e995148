// Fuzz harness: the boot record (tools/fwupdate/src/boot_record.cpp), the block the boot loader
// and arcsym-bootctl read from the disk. The first byte picks how the rest is read: even, as
// the raw bytes of the record's two copies; odd, as record text that the harness seals with a
// correct CRC line (so the fields behind the CRC get fuzzed too). Each copy is decoded alone and
// both are picked from. A record that decodes must encode again and decode to the same
// sequence and slots.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string_view>

#include <zlib.h>

#include "arcsym/fwupdate/boot_record.hpp"

using namespace arcsym::fwupdate;

namespace {

void round_trip(const BootRecord& r) {
  RecordBlock b{};
  if (!encode_record(r, b)) return;  // too long to fit: encode refuses, never truncates
  const auto again = decode_record(b);
  if (!again || again->sequence != r.sequence || again->try_slot != r.try_slot ||
      again->good_slot != r.good_slot || again->slot[0].version != r.slot[0].version ||
      again->slot[1].version != r.slot[1].version)
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static RecordBlock copy[2];
  copy[0].fill(0);
  copy[1].fill(0);
  if (size == 0) return 0;
  const bool seal = data[0] & 1;
  const char* text = reinterpret_cast<const char*>(data + 1);
  --size;
  std::size_t n0 = std::min<std::size_t>(size, kRecordBytes);
  if (seal) {  // text + "crc32 XXXXXXXX\n", as encode_record ends a record
    n0 = std::min<std::size_t>(size, kRecordBytes - 16);
    std::copy_n(text, n0, copy[0].begin());
    const auto crc = crc32(0L, reinterpret_cast<const Bytef*>(text), static_cast<uInt>(n0));
    std::snprintf(copy[0].data() + n0, 16, "crc32 %08lx\n", crc);
    n0 += 15;
  } else {
    std::copy_n(text, n0, copy[0].begin());
    std::copy_n(text + n0, std::min<std::size_t>(size - n0, kRecordBytes), copy[1].begin());
  }
  for (const RecordBlock& b : copy) {
    std::string why;
    const auto r = decode_record(std::span<const char>(b.data(), b.size()), &why);
    if (r)
      round_trip(*r);
    else if (why.empty())
      std::abort();
  }
  // A short block (a truncated read) as well.
  decode_record(std::span<const char>(copy[0].data(), n0));
  int winner = -1;
  std::string why;
  const auto w = pick_record(copy[0], copy[1], &winner, &why);
  if (w && winner != 0 && winner != 1) std::abort();
  return 0;
}
