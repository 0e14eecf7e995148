/// \file
/// COB-IDs of the CiA 301 predefined connection set (DESIGN.md, "The drive bus"): the function
/// code is the top four bits of the 11-bit identifier, the node id the low seven.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <cstdint>

namespace arcsym::hal::canopen {

inline constexpr std::uint32_t kNmtCobId = 0x000;   ///< NMT commands (from the master)
inline constexpr std::uint32_t kSyncCobId = 0x080;  ///< SYNC
inline constexpr std::uint32_t kEmcyBase = 0x080;   ///< EMCY base: 0x080 + node
inline constexpr std::uint32_t kTpdo1Base = 0x180;  ///< TPDO1 base (drive to master): 0x180 + node
inline constexpr std::uint32_t kRpdo1Base = 0x200;  ///< RPDO1 base (master to drive): 0x200 + node
inline constexpr std::uint32_t kSdoTxBase = 0x580;  ///< server -> client (drive answers)
inline constexpr std::uint32_t kSdoRxBase = 0x600;  ///< client -> server (master asks)
inline constexpr std::uint32_t kHeartbeatBase = 0x700;  ///< heartbeat / boot-up base: 0x700 + node

inline constexpr std::uint8_t kMaxNodeId = 127;  ///< largest CANopen node id

/// True for a node id a device may have (1..127).
constexpr bool valid_node_id(unsigned node) {
  return node >= 1 && node <= kMaxNodeId;
}

/// EMCY identifier of a node.
constexpr std::uint32_t emcy_cob_id(std::uint8_t node) {
  return kEmcyBase + node;
}
/// TPDO1 identifier of a node (the drive's statusword and position).
constexpr std::uint32_t tpdo1_cob_id(std::uint8_t node) {
  return kTpdo1Base + node;
}
/// RPDO1 identifier of a node (the master's controlword and target).
constexpr std::uint32_t rpdo1_cob_id(std::uint8_t node) {
  return kRpdo1Base + node;
}
/// SDO response identifier of a node (server to client).
constexpr std::uint32_t sdo_tx_cob_id(std::uint8_t node) {
  return kSdoTxBase + node;
}
/// SDO request identifier of a node (client to server).
constexpr std::uint32_t sdo_rx_cob_id(std::uint8_t node) {
  return kSdoRxBase + node;
}
/// Heartbeat identifier of a node.
constexpr std::uint32_t heartbeat_cob_id(std::uint8_t node) {
  return kHeartbeatBase + node;
}

/// The service of an identifier in the predefined connection set.
enum class CobFunction : std::uint8_t {
  Nmt,
  Sync,
  Emcy,
  Tpdo1,
  Rpdo1,
  SdoTx,
  SdoRx,
  Heartbeat,
  Other,
};

/// An identifier's service and node (classify_cob_id()).
struct CobInfo {
  CobFunction function = CobFunction::Other;  ///< the service
  std::uint8_t node = 0;                      ///< 0 for NMT and SYNC
};

/// Which service an 11-bit identifier belongs to in the predefined connection set.
constexpr CobInfo classify_cob_id(std::uint32_t id) {
  if (id == kNmtCobId) return {CobFunction::Nmt, 0};
  if (id == kSyncCobId) return {CobFunction::Sync, 0};
  if (id > 0x7FF) return {};
  const std::uint32_t base = id & 0x780;
  const auto node = static_cast<std::uint8_t>(id & 0x7F);
  if (node == 0) return {};
  switch (base) {
    case kEmcyBase:
      return {CobFunction::Emcy, node};
    case kTpdo1Base:
      return {CobFunction::Tpdo1, node};
    case kRpdo1Base:
      return {CobFunction::Rpdo1, node};
    case kSdoTxBase:
      return {CobFunction::SdoTx, node};
    case kSdoRxBase:
      return {CobFunction::SdoRx, node};
    case kHeartbeatBase:
      return {CobFunction::Heartbeat, node};
    default:
      return {};
  }
}

}  // namespace arcsym::hal::canopen
