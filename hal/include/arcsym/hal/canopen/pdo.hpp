/// \file
/// PDO service (CiA 301 7.2.2): process data packed by a mapping, not at fixed offsets. A
/// mapping (drive_setup.hpp) lists objects in frame order; pdo_layout() checks it and computes
/// where each one sits, and the CiA 402 view finds the four objects the cycle exchanges
/// (controlword and target position out, statusword and position actual in). Other mapped
/// objects are sent as zero and ignored on reception. Pure functions on caller-owned values.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <cstdint>

#include "arcsym/hal/canopen/codec.hpp"
#include "arcsym/hal/canopen/drive_setup.hpp"

namespace arcsym::hal::canopen {

/// A mapping entry as the mapping object stores it: 0xIIIISSLL (index, sub-index, bits).
constexpr std::uint32_t pdo_map_value(const PdoMapEntry& e) {
  return (std::uint32_t{e.index} << 16) | (std::uint32_t{e.subindex} << 8) | e.bits;
}
/// The mapping entry of a mapping object value 0xIIIISSLL.
constexpr PdoMapEntry pdo_map_entry(std::uint32_t v) {
  return {static_cast<std::uint16_t>(v >> 16), static_cast<std::uint8_t>(v >> 8),
          static_cast<std::uint8_t>(v)};
}

/// Why a PDO mapping cannot be laid out into a frame.
enum class PdoLayoutStatus : std::uint8_t {
  Ok,
  TooManyEntries,  // count above PdoMapping::kMaxEntries
  BadLength,       // an entry of other than 8, 16 or 32 bits
  TooLong,         // more than 64 bits in all: does not fit a classical CAN frame
};
/// The status's name, a static string.
const char* to_string(PdoLayoutStatus s);

/// Where each mapped object sits: byte offset and size, and the frame length.
struct PdoLayout {
  /// the mapped objects, in frame order
  std::array<PdoMapEntry, PdoMapping::kMaxEntries> entries{};
  /// byte offset of each entry in the frame
  std::array<std::uint8_t, PdoMapping::kMaxEntries> offset{};
  std::uint8_t count = 0;  ///< entries mapped
  std::uint8_t bytes = 0;  ///< the PDO's data length
};

/// Lays out mapping m into a frame: byte offsets and length; Ok or why not.
PdoLayoutStatus pdo_layout(const PdoMapping& m, PdoLayout& out);

/// Position of an object in a layout, -1 when it is not mapped.
int pdo_find(const PdoLayout& l, std::uint16_t index, std::uint8_t subindex);

/// Packs one value per mapped entry (the low `bits` of each, little-endian) into a frame.
Frame pdo_pack(std::uint32_t cob_id, const PdoLayout& l,
               const std::array<std::uint32_t, PdoMapping::kMaxEntries>& values);
/// Unpacks a frame into one value per entry (zero-extended). WrongLength unless the frame
/// carries exactly the mapped length; WrongId for another COB-ID.
DecodeStatus pdo_unpack(const Frame& f, std::uint32_t cob_id, const PdoLayout& l,
                        std::array<std::uint32_t, PdoMapping::kMaxEntries>& values);

/// The cycle's view of one drive's RPDO1 and TPDO1.
struct Cia402Pdos {
  PdoLayout rpdo;                ///< layout of the master's RPDO1 to this drive
  PdoLayout tpdo;                ///< layout of the drive's TPDO1
  std::int8_t controlword = -1;  ///< entry of 0x6040 in the RPDO
  std::int8_t target = -1;       ///< 0x607A in the RPDO
  std::int8_t statusword = -1;   ///< 0x6041 in the TPDO
  std::int8_t actual = -1;       ///< 0x6064 in the TPDO
};

/// Checks a drive's mappings and finds the cycle's objects. False, with a static reason in
/// why, for a layout error, a missing object, or one mapped with a size other than its own
/// (16 bits for the control/status words, 32 for the positions).
bool cia402_pdos(const DriveSetup& d, Cia402Pdos& out, const char*& why);

/// The RPDO1 frame to `node` carrying the controlword and target position [counts].
Frame encode_cia402_rpdo(const Cia402Pdos& p, std::uint8_t node, std::uint16_t controlword,
                         std::int32_t target);
/// Decodes the TPDO1 of `node` into statusword and actual position [counts].
DecodeStatus decode_cia402_tpdo(const Cia402Pdos& p, const Frame& f, std::uint8_t node,
                                std::uint16_t& statusword, std::int32_t& actual);

}  // namespace arcsym::hal::canopen
