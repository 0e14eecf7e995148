/// \file
/// How the cell reader is handed a URDF reader: the chain a URDF describes, in the form the cell
/// needs, and the signature of the function that reads it. urdfdom ships only shared libraries,
/// so the static target programs pass no reader; the host programs pass
/// arcsym::urdf::read_urdf_chain.
/// Start-up data: it holds strings, so it allocates. Nothing throws.
#pragma once

#include <array>
#include <string>

#include "arcsym/kinematics/chain.hpp"
#include "arcsym/kinematics/robot_model.hpp"

namespace arcsym::cell {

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

}  // namespace arcsym::cell
