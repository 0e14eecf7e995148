/// \file
/// What the bring-up writes into one drive by SDO, from the cell description: the PDO layout the
/// cycle exchanges, the drive-side limits (a second line of defence behind the controller's
/// supervision), the quick-stop reaction and the identity the drive must report. Plain data,
/// filled by the cell reader (or left at the defaults, which are the predefined layout of the
/// emulated Puma drives) and read by the master and by the drive emulator alike.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <cstdint>

namespace arcsym::hal::canopen {

/// One mapped object of a PDO, as a CiA 301 mapping entry 0xIIIISSLL (index, sub-index, bits).
struct PdoMapEntry {
  std::uint16_t index = 0;    ///< object index
  std::uint8_t subindex = 0;  ///< object sub-index
  std::uint8_t bits = 0;      ///< 8, 16 or 32
};

/// The objects one PDO carries, in frame order; at most 64 bits in all (a classical CAN frame).
struct PdoMapping {
  static constexpr std::size_t kMaxEntries = 8;  ///< entries a mapping holds at most (CiA 301)
  /// the mapped objects; only the first count are used
  std::array<PdoMapEntry, kMaxEntries> entries{};
  std::uint8_t count = 0;  ///< entries mapped
};

/// CiA 402 objects the cycle needs in the PDOs.
inline constexpr std::uint16_t kControlword = 0x6040;
inline constexpr std::uint16_t kStatusword = 0x6041;      ///< statusword object
inline constexpr std::uint16_t kTargetPosition = 0x607A;  ///< target position object
inline constexpr std::uint16_t kPositionActual = 0x6064;  ///< position actual value object

/// RPDO1 = controlword (16) + target position (32); TPDO1 = statusword (16) + position actual (32).
constexpr PdoMapping default_rpdo1() {
  PdoMapping m;
  m.entries[0] = {kControlword, 0, 16};
  m.entries[1] = {kTargetPosition, 0, 32};
  m.count = 2;
  return m;
}
/// TPDO1 as the master expects it: statusword (16 bits), then position actual value (32 bits).
constexpr PdoMapping default_tpdo1() {
  PdoMapping m;
  m.entries[0] = {kStatusword, 0, 16};
  m.entries[1] = {kPositionActual, 0, 32};
  m.count = 2;
  return m;
}

/// What bring-up writes into one drive and what its PDOs carry: mappings, software position limits,
/// quick-stop option, following-error window, and the identity the drive must report.
struct DriveSetup {
  PdoMapping rpdo1 = default_rpdo1();  ///< what the master's RPDO1 carries, in frame order
  PdoMapping tpdo1 = default_tpdo1();  ///< what the drive's TPDO1 carries, in frame order
  /// Software position limits 0x607D:1 (min) / 0x607D:2 (max) in counts; written only when
  /// min < max (the cell's joint limits through the encoder scaling).
  std::int32_t min_position_counts = 0;
  std::int32_t max_position_counts = 0;  ///< 0x607D:2, maximum software position limit [counts]
  /// 0x605A: 6 = slow down on the quick-stop ramp and stay in Quick Stop Active, the power
  /// stage holding the arm where it stopped (2 would switch it off after the ramp and leave the
  /// arm to its brakes).
  std::int16_t quick_stop_option = 6;
  std::uint32_t following_error_window = 0;  ///< 0x6065 [counts]; 0 keeps the drive's own
  /// Identity 0x1018:1 / 0x1018:2 the drive must report; 0 accepts any.
  std::uint32_t vendor_id = 0;
  std::uint32_t product_code = 0;  ///< product code the drive must report (0x1018:2); 0 accepts any
};

}  // namespace arcsym::hal::canopen
