/// \file
/// weldctl's configuration, as read from its TOML file at start-up (the only place that may
/// allocate). Everything the cycle, the supervisor and the intake need is here, by value.
/// Start-up data: it holds strings, so it allocates; the cycle uses only the numbers copied out of
/// it. Nothing throws.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "arcsym/cell/cell.hpp"
#include "arcsym/cell/cell_configs.hpp"
#include "arcsym/firmware/protocol_auth.hpp"
#include "arcsym/kinematics/controller.hpp"

namespace arcsym::firmware {

/// What the supervisor enforces on every command and feedback.
struct SupervisionLimits {
  double limit_margin_rad = 0.05;  ///< never command a joint closer than this to a limit
  Vec6 max_velocity = (Vec6() << 2.0, 2.0, 2.0, 4.0, 4.0, 4.0).finished();            ///< [rad/s]
  Vec6 max_acceleration = (Vec6() << 10.0, 10.0, 10.0, 20.0, 20.0, 20.0).finished();  ///< [rad/s^2]
  double max_following_error_rad = 0.02;  ///< |feedback - command| beyond this is a fault
  double stop_deceleration = 2.0;         ///< controlled-stop ramp [rad/s^2]
  double approach_speed = 0.5;            ///< joint speed of the move to a path's start [rad/s]
  double max_position_jump_m = 0.01;      ///< intake: largest tip step between samples
  double max_axis_jump_rad = 0.05;        ///< intake: largest tool-axis step between samples
};

/// The drive bus weldctl brings up: its interface and timing ([bus] in weldctl.toml). The drives
/// on it (node ids, encoders, PDO layout) are the cell's.
struct BusSettings {
  cell::BusTiming timing;           ///< bit rate and heartbeats
  std::string interface = "vcan0";  ///< CAN interface; "sim" runs the in-process drives
};

/// The welding power source on the bus ([power_source] in weldctl.toml) and the timing of the
/// arc around a seam: gas before the arc, the wait for it, the wire's burn-back and the gas after.
struct PowerSourceSettings {
  std::uint8_t node = 0;            ///< CANopen node id; 0: no power source (arcs are dry runs)
  double preflow_s = 0.3;           ///< gas on before the arc is struck [s]
  double ignition_timeout_s = 1.0;  ///< strike to "arc established", else a stop [s]
  double burnback_s = 0.08;         ///< wire stopped, arc still on, at every arc end [s]
  double postflow_s = 0.5;          ///< gas on after the arc [s]
  double wire_feed_m_min = 8.0;     ///< set point of an arc segment that names none [m/min]
};

/// Client slots the intake has (server.max_clients may use fewer).
inline constexpr std::uint32_t kMaxIntakeClients = 16;

/// What the path intake grants one connection ([server] in weldctl.toml): the bounds a hostile
/// client cannot exceed, whatever it sends or does not read.
struct IntakeLimits {
  std::uint32_t max_clients = 4;  ///< connections at once (further ones are refused)
  std::uint32_t max_frame_bytes = protocol::kMaxFrame;  ///< a longer frame drops the connection
  std::uint32_t handshake_timeout_ms = 5000;  ///< accept to key proof (or HELLO, without a key)
  std::uint32_t idle_timeout_ms = 60000;      ///< no whole frame (and no telemetry subscribed)
  std::uint32_t frame_timeout_ms = 5000;      ///< a frame begun must be whole within this
  std::uint32_t send_timeout_ms = 5000;       ///< replies the client does not take for this long
};

/// weldctl's whole configuration (weldctl.toml over the cell). Read once at start-up (its strings
/// allocate); the cycle reads only its numbers.
struct WeldctlConfig {
  /// the robot (chain, torch, limits, theta_R, home) and its drives; [home] in weldctl.toml moves
  /// its home, which is where a sim bus starts
  cell::Cell cell = cell::puma560_cell();
  cell::ControllerSettings controller;       ///< strategy, gains, dt (= cycle period)
  SupervisionLimits supervision;             ///< the supervisor's bounds
  BusSettings bus;                           ///< the drive bus
  PowerSourceSettings power_source;          ///< the arc's power source and timing
  std::string listen_address = "127.0.0.1";  ///< address the path intake listens on
  std::uint16_t listen_port = 5555;          ///< TCP port of the path intake
  std::string key_file;            ///< [server] key_file, resolved from weldctl.toml's directory
  protocol::IntakeKey intake_key;  ///< loaded from key_file at start-up (set: authentication on)
  IntakeLimits intake_limits;      ///< what one intake connection may take
  int cpu = 0;                     ///< CPU the cycle thread is pinned to (-1: no pinning)
  int priority = 80;               ///< SCHED_FIFO priority asked for
  Pose placement;                  ///< part frame in the robot base frame
};

/// The cell's configurations as this weldctl.toml uses them (cell::derive_configs with its
/// controller settings, bus timing and kind, and power source). Reads c; allocates nothing.
cell::CellConfigs cell_configs(const WeldctlConfig& c);

/// The core controller's configuration: the cell's robot with weldctl.toml's strategy and gains.
ControllerConfig controller_config(const WeldctlConfig& c);

}  // namespace arcsym::firmware
