// The robot chain of a URDF file, read with urdfdom: the joints from base_link down to tip_link,
// in the form the cell needs (cell::UrdfChain). Host-only: urdfdom ships only shared
// libraries, so the static target programs never link this; they are given no UrdfReader.
#pragma once

#include <string>

#include "arcsym/cell/urdf_reader.hpp"

namespace arcsym::urdf {

/// Reads the chain from `base_link` to `tip_link` of the URDF file at `path`: it walks from the
/// tip up through each link's parent joint to the base, so branches elsewhere in the tree (a
/// second arm, a camera) do not matter. Fixed joints are folded into the origin of the next
/// revolute joint, those after the last one into `out.flange`. Revolute joints give their limits;
/// continuous joints are taken with has_limits = false (the cell must then give the limits).
///
/// Exactly six revolute/continuous joints are accepted. Refused, with `error` = "PATH: reason"
/// naming the joint or link, and `out` left unspecified: an unreadable or malformed file, a
/// missing base or tip link, a tip not below the base, a prismatic, planar, floating or mimic
/// joint in the chain, a zero or non-finite axis or origin, a revolute joint without a motion
/// range (lower >= upper), and fewer or more than six moving joints. Meshes, inertials,
/// <transmission>, <ros2_control>, <gazebo> and other tags are ignored.
///
/// The signature is cell::UrdfReader's, so the cell reader can be handed this function.
bool read_urdf_chain(const std::string& path, const std::string& base_link,
                     const std::string& tip_link, cell::UrdfChain& out, std::string& error);

}  // namespace arcsym::urdf
