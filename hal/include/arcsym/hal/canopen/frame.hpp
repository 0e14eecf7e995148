/// \file
/// The classical CAN frame the whole bus layer speaks: Linux's struct can_frame, used on the
/// host as well (the header is plain C, no socket needed), so that the codec, the in-process
/// bus and the SocketCAN backend all pass the same bytes around without conversion.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <linux/can.h>
#include <linux/can/error.h>

#include <cstdint>

namespace arcsym::hal::canopen {

/// A classical CAN frame, the Linux SocketCAN struct can_frame (11-bit id, up to 8 data bytes).
using Frame = ::can_frame;

/// A zeroed standard (11-bit) data frame with the given identifier and length.
inline Frame make_frame(std::uint32_t cob_id, std::uint8_t len) {
  Frame f{};
  f.can_id = cob_id & CAN_SFF_MASK;
  f.len = len <= CAN_MAX_DLEN ? len : CAN_MAX_DLEN;
  return f;
}

/// CANopen is little-endian on the wire (CiA 301 7.1.2): explicit byte packing, never memcpy,
/// so the code does not depend on the host's byte order.
inline void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
/// Writes v as four little-endian bytes at p.
inline void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
/// Reads two little-endian bytes at p.
inline std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
/// Reads four little-endian bytes at p.
inline std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

/// True for an 11-bit data frame: no extended id, no remote request, no error flag.
inline bool is_standard_data_frame(const Frame& f) {
  return (f.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) == 0;
}

}  // namespace arcsym::hal::canopen
