#include "arcsym/urdf/urdf_chain.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "urdfdom_parse.hpp"

namespace arcsym::urdf {

namespace {

using JointPtr = ::urdf::JointConstSharedPtr;

std::string in_quotes(const std::string& s) {
  return "\"" + s + "\"";
}

/// A number as a URDF would write it (shortest of %g's forms, 9 significant digits).
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

bool finite(const ::urdf::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

/// The joint's <origin>: translation xyz, then the rotation urdfdom built from rpy as URDF
/// defines it, R = Rz(yaw) Ry(pitch) Rx(roll) (kept by urdfdom as a unit quaternion).
bool to_pose(const ::urdf::Pose& u, Pose& out) {
  const ::urdf::Rotation& q = u.rotation;
  if (!finite(u.position) || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) ||
      !std::isfinite(q.w))
    return false;
  const Eigen::Quaterniond e(q.w, q.x, q.y, q.z);
  if (!(e.norm() > 0.5)) return false;
  out.R = e.normalized().toRotationMatrix();
  out.p = Vec3(u.position.x, u.position.y, u.position.z);
  return true;
}

Pose compose(const Pose& a, const Pose& b) {
  Pose c;
  c.R = a.R * b.R;
  c.p = a.p + a.R * b.p;
  return c;
}

const char* type_name(int type) {
  switch (type) {
    case ::urdf::Joint::REVOLUTE:
      return "revolute";
    case ::urdf::Joint::CONTINUOUS:
      return "continuous";
    case ::urdf::Joint::PRISMATIC:
      return "prismatic";
    case ::urdf::Joint::FLOATING:
      return "floating";
    case ::urdf::Joint::PLANAR:
      return "planar";
    case ::urdf::Joint::FIXED:
      return "fixed";
    default:
      return "of unknown type";
  }
}

bool read_text(const std::string& path, std::string& text, std::string& error) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    error = path + ": cannot read the file (it is a directory)";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot read the file (" + std::strerror(errno) + ")";
    return false;
  }
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) {
    error = path + ": cannot read the file";
    return false;
  }
  text = s.str();
  return true;
}

/// The joints from base_link down to tip_link, in that order (walked up from the tip, so only
/// the one path matters). False with `reason` when a link is missing or the tip is not below.
bool chain_joints(const ::urdf::ModelInterface& model, const std::string& base_link,
                  const std::string& tip_link, std::vector<JointPtr>& joints, std::string& reason) {
  if (!model.getLink(base_link)) {
    reason =
        "no link " + in_quotes(base_link) + " (the base_link) in robot " + in_quotes(model.name_);
    return false;
  }
  ::urdf::LinkConstSharedPtr link = model.getLink(tip_link);
  if (!link) {
    reason =
        "no link " + in_quotes(tip_link) + " (the tip_link) in robot " + in_quotes(model.name_);
    return false;
  }
  // urdfdom has checked the links form a tree; the bound only guards the walk itself.
  const std::size_t max_steps = model.links_.size();
  joints.clear();
  while (link->name != base_link) {
    if (!link->parent_joint || joints.size() >= max_steps) {
      reason = "link " + in_quotes(tip_link) + " is not below link " + in_quotes(base_link) +
               ": going up from it ends at the root link " + in_quotes(link->name);
      return false;
    }
    joints.push_back(link->parent_joint);
    link = link->getParent();
    if (!link) {
      reason = "joint " + in_quotes(joints.back()->name) + " has no parent link";
      return false;
    }
  }
  std::reverse(joints.begin(), joints.end());
  return true;
}

/// One revolute or continuous joint as a chain joint (origin = the fixed transforms before it,
/// then its own origin; unit axis) with its limits; false with `reason` naming it.
bool moving_joint(const ::urdf::Joint& j, const Pose& before, ChainJoint& out, bool& has_limits,
                  double& lower, double& upper, double& velocity, std::string& reason) {
  const std::string name = "joint " + in_quotes(j.name);
  if (j.mimic) {
    reason = name + " mimics joint " + in_quotes(j.mimic->joint_name) +
             ": each joint of the chain must be driven on its own";
    return false;
  }
  Pose origin;
  if (!to_pose(j.parent_to_joint_origin_transform, origin)) {
    reason = name + " has a non-finite <origin>";
    return false;
  }
  const Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
  if (!finite(j.axis)) {
    reason = name + " has a non-finite <axis>";
    return false;
  }
  const double norm = axis.norm();
  if (!(norm > 1e-9)) {
    reason = name + " has a zero <axis> (xyz = " + num(axis.x()) + " " + num(axis.y()) + " " +
             num(axis.z()) + ")";
    return false;
  }
  out.origin = compose(before, origin);
  out.axis = axis / norm;
  out.offset = 0.0;

  has_limits = j.type == ::urdf::Joint::REVOLUTE;
  lower = upper = velocity = 0.0;
  if (j.limits) {
    velocity = j.limits->velocity;
    if (!std::isfinite(velocity) || velocity < 0) {
      reason = name + " has an invalid <limit velocity> (" + num(velocity) + ")";
      return false;
    }
  }
  if (has_limits) {
    // urdfdom refuses a revolute joint without <limit>; its lower/upper default to 0.
    lower = j.limits ? j.limits->lower : 0.0;
    upper = j.limits ? j.limits->upper : 0.0;
    if (!std::isfinite(lower) || !std::isfinite(upper) || !(lower < upper)) {
      reason = name + " is revolute with <limit lower=" + num(lower) + " upper=" + num(upper) +
               ">: no motion range (give lower < upper, or make it continuous)";
      return false;
    }
  }
  return true;
}

}  // namespace

bool read_urdf_chain(const std::string& path, const std::string& base_link,
                     const std::string& tip_link, cell::UrdfChain& out, std::string& error) {
  std::string text;
  if (!read_text(path, text, error)) return false;
  std::string reason;
  const ::urdf::ModelInterfaceSharedPtr model = parse_urdf_text(text, reason);
  if (!model) {
    error = path + ": not a valid URDF: " + reason;
    return false;
  }
  std::vector<JointPtr> joints;
  if (!chain_joints(*model, base_link, tip_link, joints, reason)) {
    error = path + ": " + reason;
    return false;
  }

  cell::UrdfChain chain;
  std::vector<std::string> moving;  // names of every revolute/continuous joint, for the count
  Pose fixed;                       // fixed transforms since the last moving joint
  for (const JointPtr& j : joints) {
    const std::string name = "joint " + in_quotes(j->name);
    switch (j->type) {
      case ::urdf::Joint::FIXED: {
        Pose origin;
        if (!to_pose(j->parent_to_joint_origin_transform, origin)) {
          error = path + ": " + name + " has a non-finite <origin>";
          return false;
        }
        fixed = compose(fixed, origin);
        break;
      }
      case ::urdf::Joint::REVOLUTE:
      case ::urdf::Joint::CONTINUOUS: {
        const std::size_t i = moving.size();
        moving.push_back(j->name);
        if (i >= kRobotJoints) break;  // counted; refused below with all the names
        double lower = 0, upper = 0, velocity = 0;
        bool has_limits = false;
        if (!moving_joint(*j, fixed, chain.joints[i], has_limits, lower, upper, velocity, reason)) {
          error = path + ": " + reason;
          return false;
        }
        chain.names[i] = j->name;
        chain.has_limits[i] = has_limits;
        chain.limits.min(i) = lower;
        chain.limits.max(i) = upper;
        chain.max_velocity(i) = velocity;
        fixed = Pose{};
        break;
      }
      default:
        error = path + ": " + name + " (parent link " + in_quotes(j->parent_link_name) +
                ", child link " + in_quotes(j->child_link_name) + ") is " + type_name(j->type) +
                ": the chain from " + in_quotes(base_link) + " to " + in_quotes(tip_link) +
                " may hold only revolute, continuous and fixed joints";
        return false;
    }
  }
  if (moving.size() != static_cast<std::size_t>(kRobotJoints)) {
    std::string names;
    for (const std::string& n : moving) names += (names.empty() ? "" : ", ") + in_quotes(n);
    error = path + ": the chain from " + in_quotes(base_link) + " to " + in_quotes(tip_link) +
            " has " + std::to_string(moving.size()) + " revolute/continuous joint" +
            (moving.size() == 1 ? "" : "s") + (names.empty() ? "" : " (" + names + ")") +
            ", not six";
    return false;
  }
  chain.flange = fixed;
  out = chain;
  return true;
}

}  // namespace arcsym::urdf
