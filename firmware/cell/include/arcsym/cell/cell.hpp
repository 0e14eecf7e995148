/// \file
/// The cell: robot chain, joint limits, theta_R, home pose, torch and the six drives, read from one
/// TOML file (cell_file.hpp) before anything moves, and shared by weldctl, weldpath and the drive
/// emulator so that every program judges and drives the same robot. Plain values; reading may
/// allocate, using it does not.
/// Start-up data: it holds strings, so it allocates; the cycle uses only the numbers copied out of
/// it. Nothing throws.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "arcsym/hal/canopen/drive_setup.hpp"
#include "arcsym/hal/joint_encoder.hpp"
#include "arcsym/kinematics/robot_model.hpp"

namespace arcsym::cell {

/// One axis' drive: where it is on the bus, how its counts map to the joint, what it can do.
struct CellDrive {
  std::uint8_t node_id = 1;        ///< CANopen node id of the drive (1..127)
  hal::JointEncoder encoder;       ///< counts per motor revolution, gear ratio, zero offset, sign
  double max_velocity = 2.0;       ///< joint side [rad/s]; the supervisor's default bound
  double max_acceleration = 10;    ///< joint side [rad/s^2]
  hal::canopen::DriveSetup setup;  ///< PDO layout and drive-side settings written at bring-up
};

/// How the robot was described in the file (for `weldpath cell show` and messages).
enum class ChainSource : std::uint8_t { dh, modified_dh, joints, urdf };

/// A welding cell as one file describes it: the robot (chain, limits, theta_R, home), the torch and
/// the six drives. Read at start-up (it holds strings: it allocates); the cycle uses only what
/// derive_configs() (cell_configs.hpp) makes of it.
struct Cell {
  std::string name;         ///< the cell's name
  std::string description;  ///< one line about it
  std::string file;         ///< the file it was read from
  ChainSource source =
      ChainSource::dh;    ///< how the robot was given (DH, modified DH, joints, URDF)
  std::string urdf;       ///< the URDF file (resolved path) when source == urdf
  std::string base_link;  ///< URDF base and tip links
  std::string tip_link;   ///< URDF tip link
  std::array<std::string, kRobotJoints> joint_names;  ///< URDF joint names, or "joint 1".. for DH
  RobotModel model;          ///< chain with torch and virtual joint, limits, theta_R
  Vec6 home = Vec6::Zero();  ///< where the robot rests (drives start there in the emulator)
  std::array<CellDrive, kRobotJoints> drives{};  ///< the six drives, joint 1 first
};

/// The paper's cell: Table 1 (Puma 560 with the generic torch), its limits, theta_R and home, and
/// the emulated Puma drives (node ids 1-6, puma560_encoders(), the default PDO layout). The one
/// place the built-in cell's values are written (firmware/cells/puma560-torch.toml says the same).
Cell puma560_cell();

}  // namespace arcsym::cell
