/// \file
/// What the CANopen master is configured with: the axes and their node ids, the cycle, the
/// heartbeats in both directions, the SDO client's patience, and per drive the DriveSetup that
/// bring-up writes into it (PDO layout, limits, quick-stop reaction, expected identity).
/// The defaults are the emulated Puma's: six drives, nodes 1..6, 4 ms, predefined PDO layout.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "arcsym/hal/bus_load.hpp"
#include "arcsym/hal/canopen/drive_setup.hpp"
#include "arcsym/hal/joint_encoder.hpp"

namespace arcsym::hal::canopen {

/// Everything the CANopen master needs to know about the bus and its drives. Plain data; times in
/// the unit their names say.
struct MasterConfig {
  /// encoder scaling of each axis (rad <-> counts)
  std::array<JointEncoder, kAxes> joints = puma560_encoders();
  /// CANopen node id of each axis's drive
  std::array<std::uint8_t, kAxes> node_ids = {1, 2, 3, 4, 5, 6};
  std::uint8_t axis_mask = 0x3F;  ///< bit i set: axis i is on this bus
  /// The control cycle = the SYNC period (written to each drive's 0x1006 in microseconds and
  /// as its interpolation period 0x60C2).
  std::int64_t cycle_ns = 4'000'000;
  std::uint16_t producer_heartbeat_ms = 20;  ///< written to each drive's 0x1017
  std::uint16_t consumer_heartbeat_ms = 60;  ///< loss declared after this much silence
  /// The master's own node id: it sends its heartbeat on 0x700 + this id, and each drive's
  /// heartbeat consumer 0x1016:1 watches it. Not one of the drives' ids.
  std::uint8_t master_node_id = 0x7F;
  /// Period of the master's heartbeat [ms]; 0: the master sends none and writes 0 (off) into
  /// the drives' 0x1016:1.
  std::uint16_t master_heartbeat_ms = 20;
  /// The drives' consumer time for the master's heartbeat [ms], 0x1016:1 bits 0..15: a drive
  /// that hears nothing from the master for this long faults (EMCY 0x8130) and stops. Must
  /// exceed master_heartbeat_ms.
  std::uint16_t drive_consumer_heartbeat_ms = 60;
  std::int64_t sdo_timeout_ns = 100'000'000;         ///< SDO answer timeout per attempt [ns]
  std::uint8_t sdo_attempts = 3;                     ///< SDO attempts before a transfer times out
  std::int64_t boot_wait_ns = 200'000'000;           ///< how long to wait for boot-up after reset
  std::int64_t bring_up_timeout_ns = 5'000'000'000;  ///< bound on the whole bring-up [ns]
  std::int64_t bring_up_poll_ns = 1'000'000;         ///< bring_up(): sleep between steps [ns]
  /// Following-error window 0x6065 [counts] for drives whose DriveSetup leaves it 0; 0 here
  /// too keeps the drive's own.
  std::uint32_t following_error_window = 0;
  bool quick_stop_on_fault = true;        ///< quick-stop every drive in the cycle a fault is seen
  std::uint32_t bitrate_bps = 1'000'000;  ///< bit rate of the real bus [bit/s], for the bus load
  BusKind bus_kind = BusKind::Classical;  ///< classical CAN (load enforced) or vcan (reported only)
  std::size_t max_rx_per_call = 64;       ///< frames cycle() drains at most per call
  /// Per axis: what bring-up writes into the drive and what the cycle's PDOs carry.
  std::array<DriveSetup, kAxes> drives{};
  /// Node id of the welding power source (power_source.hpp), 0: none on this bus. Brought up
  /// and cycled with the drives (its heartbeat, SYNC and PDOs configured the same way); its
  /// faults are reported in CycleFeedback::arc, not queued as drive faults.
  std::uint8_t power_source_node = 0;
};

/// Checks everything but the bus load: node ids, encoders, heartbeat times, each drive's PDO
/// mappings, the SDO client's parameters. False with the reason ("configuration: ...") in why.
bool check_master_config(const MasterConfig& cfg, char* why, std::size_t cap);

/// Frame classes master_traffic() gives at most, whatever the configuration.
inline constexpr std::size_t kMaxTrafficClasses = 8;

/// The bus traffic of this configuration: RPDO1 and TPDO1 per axis at the longest configured
/// mapping, SYNC, the drives' heartbeats and the master's own, and the power source's PDOs and
/// heartbeat when there is one. Writes at most out.size() classes (kMaxTrafficClasses cover
/// every configuration) and returns how many.
std::size_t master_traffic(const MasterConfig& cfg, std::span<FrameClass> out);

/// The bus load configuration of cfg (bit rate, cycle, kind, the 70 % limit).
BusLoadConfig bus_load_config(const MasterConfig& cfg);

}  // namespace arcsym::hal::canopen
