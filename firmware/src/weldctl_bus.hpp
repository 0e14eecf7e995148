/// \file
/// weldctl's drive bus at start-up: the CANopen master's configuration from the cell, the
/// bus-load check, and opening the bus (the in-process simulated drives or SocketCAN) without
/// bringing the drives up yet.
/// Part of the weldctl program: start-up code, it allocates; the cycle only uses the open bus.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "arcsym/firmware/weldctl_config.hpp"
#include "arcsym/hal/canopen/master.hpp"
#include "arcsym/hal/drive_bus.hpp"
#include "arcsym/hal/sim/sim_drive_bus.hpp"
#include "arcsym/hal/socketcan/socketcan_drive_bus.hpp"

namespace arcsym::firmware::app {

/// The bus weldctl opened: one of the two kinds, and the one it drives through.
struct WeldctlBus {
  std::unique_ptr<hal::sim::SimDriveBus> sim;              ///< simulated drives, or null
  std::unique_ptr<hal::socketcan::SocketCanDriveBus> can;  ///< CANopen over SocketCAN, or null
  hal::DriveBus* bus = nullptr;                            ///< whichever of the two is open
  hal::sim::SimConfig sim_config;  ///< the simulated drives' set-up (their start positions)
};

/// The CANopen master's configuration for cfg's cell: PDO layout, node ids, heartbeats, bitrate.
hal::canopen::MasterConfig master_config(const WeldctlConfig& c);

/// Prints the bus-load report; false when the configuration must be refused.
bool check_bus_load(const WeldctlConfig& c);

/// " (the CAN transport failed)" or " (CAN error frame: bus-off, class 0x...)" for a bus
/// error's code (the CAN error class; 0: the transport itself).
void describe_bus_error(char* out, std::size_t size, std::uint32_t error_class);

/// Opens cfg's bus into out ("sim": simulated drives at cfg.home; else the CAN interface),
/// without bringing the drives up. False, with the reason in error, when the CAN interface
/// cannot be opened.
bool open_drive_bus(const WeldctlConfig& cfg, WeldctlBus& out, char* error, std::size_t size);

}  // namespace arcsym::firmware::app
