/// \file
/// The welding power source on CANopen: a CiA 401 style I/O node (device profile 401 in 0x1000)
/// with the process data the cycle exchanges every SYNC, and the codec of that process data.
/// One mapping, fixed by the device (what CiA 401's predefined connection set would split over
/// PDO1 and PDO2 is packed into PDO1 here, so the cycle costs one frame each way):
///
///   RPDO1 0x200 + node, 3 bytes, transmission type 1 (applied at the next SYNC):
///     0x6200:01 u8   digital outputs: bit 0 gas valve, bit 1 arc on (torch trigger),
///                    bit 2 wire inch; the other bits 0
///     0x6411:01 i16  analog output: wire-feed speed set point [0.01 m/min], 0..3000
///   TPDO1 0x180 + node, 3 bytes, transmission type 1 (sent after every SYNC):
///     0x6000:01 u8   digital inputs: bit 0 arc established (current flows), bit 1 ready,
///                    bit 2 fault
///     0x6401:01 i16  analog input: welding current [A]
///
/// Also, as every node of the cell: 0x1000 device type (low 16 bits 0x0191), 0x1008 device
/// name, 0x1017 producer heartbeat, 0x1016:1 consumer of the master's heartbeat (its loss turns
/// every output off and raises EMCY 0x8130), 0x1005/0x1006 SYNC, EMCY 0x80 + node on a fault
/// (0x3110 mains over-voltage style codes of the source; 0x0000 when it clears).
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <cstdint>

#include "arcsym/hal/arc_io.hpp"
#include "arcsym/hal/canopen/codec.hpp"

namespace arcsym::hal::canopen {

/// device profile number in 0x1000 bits 0..15 of a CiA 401 I/O device
inline constexpr std::uint16_t kProfileCia401 = 0x0191;
/// 0x1000 of the power source: profile 401, digital inputs and outputs, analog inputs and outputs
inline constexpr std::uint32_t kPowerSourceDeviceType = 0x000F0000u | kProfileCia401;

inline constexpr std::uint16_t kDigitalInputs = 0x6000;   ///< read 8 inputs, sub 1
inline constexpr std::uint16_t kDigitalOutputs = 0x6200;  ///< write 8 outputs, sub 1
inline constexpr std::uint16_t kAnalogInputs = 0x6401;    ///< read analogue input 16 bit, sub 1
inline constexpr std::uint16_t kAnalogOutputs = 0x6411;   ///< write analogue output 16 bit, sub 1

/// Digital output bits (0x6200:01).
namespace arc_out {
inline constexpr std::uint8_t kGas = 0x01;       ///< gas valve
inline constexpr std::uint8_t kArcOn = 0x02;     ///< torch trigger
inline constexpr std::uint8_t kWireInch = 0x04;  ///< wire inch
}  // namespace arc_out

/// Digital input bits (0x6000:01).
namespace arc_in {
inline constexpr std::uint8_t kEstablished = 0x01;  ///< arc established
inline constexpr std::uint8_t kReady = 0x02;        ///< ready to weld
inline constexpr std::uint8_t kFault = 0x04;        ///< fault
}  // namespace arc_in

/// Length of both process-data frames [bytes]
inline constexpr std::uint8_t kPowerSourcePdoBytes = 3;
/// Highest wire-feed set point the analogue output carries [0.01 m/min]
inline constexpr std::int16_t kMaxWireFeedCentiMetresPerMinute = 3000;

/// The power source's inputs as its TPDO1 carries them.
struct PowerSourceInputs {
  std::uint8_t digital = 0;    ///< 0x6000:01
  std::int16_t current_a = 0;  ///< 0x6401:01 [A]
};

/// The power source's outputs as its RPDO1 carries them.
struct PowerSourceOutputs {
  std::uint8_t digital = 0;    ///< 0x6200:01
  std::int16_t wire_feed = 0;  ///< 0x6411:01 [0.01 m/min]
};

/// The outputs of a command: the bits, and the set point rounded to 0.01 m/min and clamped to
/// [0, 30] m/min (a NaN is 0).
PowerSourceOutputs power_source_outputs(const ArcCommand& c);

/// RPDO1 to the power source at `node`.
Frame encode_power_source_rpdo(std::uint8_t node, const PowerSourceOutputs& o);
/// RPDO1 from a frame: WrongId for another COB-ID, WrongLength unless 3 bytes.
DecodeStatus decode_power_source_rpdo(const Frame& f, std::uint8_t node, PowerSourceOutputs& o);
/// TPDO1 of the power source at `node`.
Frame encode_power_source_tpdo(std::uint8_t node, const PowerSourceInputs& in);
/// TPDO1 from a frame: WrongId for another COB-ID, WrongLength unless 3 bytes.
DecodeStatus decode_power_source_tpdo(const Frame& f, std::uint8_t node, PowerSourceInputs& in);

}  // namespace arcsym::hal::canopen
