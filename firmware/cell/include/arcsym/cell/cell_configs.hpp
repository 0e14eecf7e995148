/// \file
/// The one place a cell becomes the other modules' configurations: the controller's (the core's
/// ControllerConfig), the CANopen master's (MasterConfig) and the simulated drives'
/// (SimConfig), together with the one conversion of joint limits into drive counts. Everything
/// these take that is not the cell (the strategy and gains, the cycle, the heartbeats) comes in
/// as ControllerSettings and BusSettings, which weldctl.toml or a command line fill.
/// Start-up only: reads the cell, fills plain values; nothing allocates or throws.
#pragma once

#include <cstdint>

#include "arcsym/cell/cell.hpp"
#include "arcsym/hal/bus_load.hpp"
#include "arcsym/hal/canopen/master_config.hpp"
#include "arcsym/hal/joint_encoder.hpp"
#include "arcsym/hal/sim/sim_drive_bus.hpp"
#include "arcsym/kinematics/controller.hpp"

namespace arcsym::cell {

/// A joint's range [lo, hi] as a drive's software position limits (0x607D) through its encoder,
/// smaller count first whatever the encoder's direction. in_range is false when either end does
/// not fit the drive's 32-bit position.
struct CountLimits {
  std::int32_t min_counts = 0;  ///< 0x607D:1 [counts]
  std::int32_t max_counts = 0;  ///< 0x607D:2 [counts]
  bool in_range = false;        ///< both ends fit int32
};

/// Reads the encoder and the joint range; fills nothing else.
CountLimits joint_limit_counts(const hal::JointEncoder& e, double lo_rad, double hi_rad);

/// The controller's settings that are not the robot: the strategy and its gains, the cycle.
/// theta_bar is used only when theta_bar_given (mean needs it); otherwise theta_bar = theta_R.
struct ControllerSettings {
  Strategy strategy = Strategy::mid;  ///< how the redundancy is spent
  bool theta_bar_given = false;       ///< theta_bar below replaces the cell's theta_R
  Vec6 theta_bar = Vec6::Zero();      ///< theta_Lambda (mean) or a chosen theta-bar [rad]
  /// allowable deviations of eq. 6, W_ii = 1 / dev_i^2 [rad]; an entry of 0 takes the joint's
  /// half range from the cell's limits
  Vec6 allowable_deviation = Vec6::Zero();
  double k_null = 1.0;         ///< h = -k grad z [rad^2/s]
  double feedback_gain = 0.0;  ///< K of t = t_d + K e [1/s]; 0: 1/dt (dead-beat)
  double dt = 0.004;           ///< cycle period [s]
  double pivot_floor = 1e-6;   ///< LQ pivot floor (singularity guard), units of J
  double min_rcond = 1e-3;     ///< below this conditioning the cycle is near_singular
};

/// The timing of the bus the cell's drives are on.
struct BusTiming {
  std::uint32_t bitrate = 1'000'000;        ///< of the real bus this stands for [bit/s]
  std::uint16_t heartbeat_ms = 20;          ///< drive producer heartbeat (and the master's)
  std::uint16_t heartbeat_timeout_ms = 60;  ///< silence after which a node is lost [ms]
};

/// The bus around the cell's drives: its timing, its kind and the power source beside them.
struct BusSettings {
  BusTiming timing;                             ///< bit rate and heartbeats
  hal::BusKind kind = hal::BusKind::Classical;  ///< classical CAN (load enforced) or vcan
  std::uint8_t power_source_node = 0;           ///< CANopen node of the power source; 0: none
};

/// What derive_configs() makes of a cell.
struct CellConfigs {
  ControllerConfig controller;        ///< the robot, W from its half ranges, theta-bar, gains, dt
  hal::canopen::MasterConfig master;  ///< nodes, encoders, drive setup, cycle, heartbeats
  hal::sim::SimConfig sim;            ///< the same drives simulated, at the cell's home and speeds
};

/// The robot part of the controller's configuration: model (chain, torch, limits, theta_R), the
/// weights W_ii = 1 / half range^2 (the allowable deviations of eq. 6), and theta-bar = theta_R.
/// Reads the cell; fills only those three members of c.
void apply_cell(const Cell& cell, ControllerConfig& c);

/// The settings part of a controller configuration (theta_bar and allowable deviations given),
/// for a caller that holds a whole ControllerConfig; reads c only.
ControllerSettings controller_settings(const ControllerConfig& c);

/// Reads the cell, the controller's settings and the bus's; returns the three configurations.
/// The simulated drives start at the cell's home and follow at most each drive's max_velocity.
CellConfigs derive_configs(const Cell& cell, const ControllerSettings& controller,
                           const BusSettings& bus);

}  // namespace arcsym::cell
