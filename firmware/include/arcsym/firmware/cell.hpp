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
#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/robot_model.hpp"

namespace arcsym::firmware {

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
/// apply_cell() copies out of it.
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

/// The six revolute joints of a URDF chain from base_link to tip_link, as the cell reader needs
/// them: fixed joints between them folded into the next joint's origin, the fixed part after the
/// last one into `flange`. Filled by a UrdfReader (urdfdom, on hosts only).
struct UrdfChain {
  std::array<ChainJoint, kRobotJoints> joints{};  ///< the six revolute joints, base first
  Pose flange;                                    ///< joint 6's frame to tip_link
  std::array<std::string, kRobotJoints> names;    ///< the URDF joint names
  std::array<bool, kRobotJoints> has_limits{};    ///< false for a continuous joint
  JointLimits limits;                             ///< lower/upper where has_limits
  Vec6 max_velocity = Vec6::Zero();               ///< URDF `<limit velocity>`; 0 when absent
};

/// Reads the chain from base_link to tip_link of a URDF file; false and `error` ("FILE: reason",
/// naming the joint or link) when the file cannot be read or the chain is not six revolute
/// joints. A plain function pointer so that programs without urdfdom (the static target
/// programs) simply pass none.
using UrdfReader = bool (*)(const std::string& path, const std::string& base_link,
                            const std::string& tip_link, UrdfChain& out, std::string& error);

/// The controller's robot from the cell: model (chain, torch, limits, theta_R), the weights
/// W_ii = 1 / half range^2 (the allowable deviations of eq. 6), and theta-bar = theta_R.
void apply_cell(const Cell& cell, ControllerConfig& c);

/// The paper's cell: Table 1 (Puma 560 with the generic torch), its limits, theta_R and home, and
/// the emulated Puma drives (node ids 1-6, puma560_encoders(), the default PDO layout).
Cell puma560_cell();

}  // namespace arcsym::firmware
