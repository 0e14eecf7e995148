#include "arcsym/cell/cell_file.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "arcsym/cell/cell_configs.hpp"
#include "arcsym/cell/toml_reader.hpp"

namespace arcsym::cell {

namespace {

using Reader = detail::TomlReader;
using detail::join_path;
constexpr double kAngleBound = 100.0;  // rad: any joint value a file may name, limits included

Mat3 rpy_rotation(const Vec3& rpy) {
  // URDF's convention: fixed-axis roll about x, then pitch about y, then yaw about z.
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

/// A frame from `xyz` and one of `rpy`/`rpy_deg`, `quaternion` ([x, y, z, w]) or, where
/// `allow_axis`, `axis` (its z axis; x completed from the parent's x). Identity rotation when
/// none is given.
Pose read_frame(Reader& r, const toml::table& t, const std::string& name, bool allow_axis) {
  Pose T;
  Vec3 xyz = Vec3::Zero();
  r.numbers<3>(&t, name, "xyz", xyz, -100.0, 100.0);
  T.p = xyz;
  const bool has_rpy = Reader::has_angle(&t, "rpy");
  const bool has_q = t.get("quaternion") != nullptr;
  const bool has_axis = allow_axis && t.get("axis") != nullptr;
  if (int(has_rpy) + int(has_q) + int(has_axis) > 1)
    r.fail(&t, name + ": give one rotation: rpy (or rpy_deg), quaternion" +
                   (allow_axis ? std::string(" or axis") : std::string()));
  if (has_rpy) {
    Vec3 rpy = Vec3::Zero();
    r.angles<3>(&t, name, "rpy", rpy, -10.0, 10.0);
    T.R = rpy_rotation(rpy);
  } else if (has_q) {
    Eigen::Matrix<double, 4, 1> q = Eigen::Matrix<double, 4, 1>::Zero();
    r.numbers<4>(&t, name, "quaternion", q, -2.0, 2.0);
    const double n = q.norm();
    if (!r.failed() && std::abs(n - 1.0) > 1e-6)
      r.fail(t.get("quaternion"),
             name + ".quaternion [x, y, z, w] must have length 1 (it has " + Reader::num(n) + ")");
    if (!r.failed())
      T.R = Eigen::Quaterniond(q(3), q(0), q(1), q(2)).normalized().toRotationMatrix();
  } else if (has_axis) {
    Vec3 a = Vec3::Zero();
    r.numbers<3>(&t, name, "axis", a, -100.0, 100.0);
    if (!r.failed() && a.norm() < 1e-9)
      r.fail(t.get("axis"), name + ".axis (the electrode axis) has zero length");
    if (!r.failed()) {
      const Vec3 z = a.normalized();
      Vec3 x = Vec3::UnitX() - z * z.x();
      if (x.norm() < 1e-6) x = Vec3::UnitY() - z * z.y();
      x.normalize();
      T.R.col(0) = x;
      T.R.col(1) = z.cross(x);
      T.R.col(2) = z;
    }
  }
  return T;
}

/// "6040:00:16" -> {0x6040, 0, 16}.
bool parse_pdo_entry(const std::string& s, hal::canopen::PdoMapEntry& e) {
  unsigned index = 0, sub = 0, bits = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%x:%x:%u%c", &index, &sub, &bits, &tail) != 3) return false;
  if (index == 0 || index > 0xFFFF || sub > 0xFF || (bits != 8 && bits != 16 && bits != 32))
    return false;
  e = {static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub),
       static_cast<std::uint8_t>(bits)};
  return true;
}

bool maps(const hal::canopen::PdoMapping& m, std::uint16_t index) {
  for (std::size_t i = 0; i < m.count; ++i)
    if (m.entries[i].index == index && m.entries[i].subindex == 0) return true;
  return false;
}

void read_pdo(Reader& r, const toml::table& t, const std::string& name, const char* key,
              hal::canopen::PdoMapping& out, std::uint16_t need_a, std::uint16_t need_b) {
  const toml::node* n = t.get(key);
  if (!n) return;
  const std::string where = name + "." + key;
  const toml::array* a = n->as_array();
  if (!a || a->empty() || a->size() > hal::canopen::PdoMapping::kMaxEntries)
    return r.fail(n, where + " must be an array of 1.." +
                         std::to_string(hal::canopen::PdoMapping::kMaxEntries) +
                         " mapping entries \"IIII:SS:BITS\" (hex index, hex sub-index, 8/16/32)");
  hal::canopen::PdoMapping m;
  unsigned total = 0;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto s = (*a)[i].value<std::string>();
    hal::canopen::PdoMapEntry e;
    if (!s || !parse_pdo_entry(*s, e))
      return r.fail(n, where + "[" + std::to_string(i) + "] must be \"IIII:SS:BITS\", e.g. " +
                           "\"607A:00:32\" (got " + (s ? "\"" + *s + "\"" : "no string") + ")");
    m.entries[i] = e;
    total += e.bits;
  }
  m.count = static_cast<std::uint8_t>(a->size());
  if (total > 64)
    return r.fail(
        n, where + " maps " + std::to_string(total) + " bits; a classical CAN frame carries 64");
  char text[96];
  std::snprintf(text, sizeof text, " must map 0x%04X:00 and 0x%04X:00 (the cycle needs both)",
                need_a, need_b);
  if (!maps(m, need_a) || !maps(m, need_b)) return r.fail(n, where + text);
  out = m;
}

void read_drive(Reader& r, const toml::table& t, const std::string& name, CellDrive& d) {
  r.only_keys(
      t, name,
      {"node_id", "counts_per_motor_rev", "gear_ratio", "direction", "zero_offset_counts",
       "max_velocity", "max_velocity_deg", "max_acceleration", "max_acceleration_deg", "rpdo1",
       "tpdo1", "quick_stop_option", "following_error_window", "vendor_id", "product_code"});
  if (!t.get("node_id")) r.fail(&t, name + ".node_id is missing");
  r.integer(&t, name, "node_id", d.node_id, 1, 127);
  r.number(&t, name, "counts_per_motor_rev", d.encoder.counts_per_motor_rev, 1.0, 1e9);
  if (const toml::node* g = t.get("gear_ratio");
      g && g->value<double>() && *g->value<double>() <= 0.0)
    r.fail(g, name + ".gear_ratio must be positive (motor turns per joint turn; got " +
                  Reader::num(*g->value<double>()) + ")");
  r.number(&t, name, "gear_ratio", d.encoder.gear_ratio, 1e-6, 1e6);
  r.integer(&t, name, "direction", d.encoder.direction, -1, 1);
  if (d.encoder.direction == 0) r.fail(t.get("direction"), name + ".direction must be 1 or -1");
  r.integer(&t, name, "zero_offset_counts", d.encoder.offset_counts, -2147483647L, 2147483647L);
  r.angle(&t, name, "max_velocity", d.max_velocity, 1e-6, 100.0);
  r.angle(&t, name, "max_acceleration", d.max_acceleration, 1e-6, 1e5);
  read_pdo(r, t, name, "rpdo1", d.setup.rpdo1, hal::canopen::kControlword,
           hal::canopen::kTargetPosition);
  read_pdo(r, t, name, "tpdo1", d.setup.tpdo1, hal::canopen::kStatusword,
           hal::canopen::kPositionActual);
  r.integer(&t, name, "quick_stop_option", d.setup.quick_stop_option, -32768, 32767);
  r.integer(&t, name, "following_error_window", d.setup.following_error_window, 0, 4294967295L);
  r.integer(&t, name, "vendor_id", d.setup.vendor_id, 0, 4294967295L);
  r.integer(&t, name, "product_code", d.setup.product_code, 0, 4294967295L);
}

/// Six DH rows of `rows`: a, d, alpha (or alpha_deg), offset (or offset_deg).
bool read_dh_rows(Reader& r, const toml::table& robot, DhRows6& rows) {
  const toml::node* n = robot.get("rows");
  if (!n) {
    r.fail(&robot, "robot.dh needs robot.rows, six rows { a = .., d = .., alpha = .. }");
    return false;
  }
  const toml::array* a = n->as_array();
  if (!a || a->size() != 6) {
    r.fail(n, "robot.rows must hold exactly six rows, one per robot joint (it has " +
                  std::to_string(a ? a->size() : 0) +
                  "); the virtual seventh joint is added from [tool]");
    return false;
  }
  for (std::size_t i = 0; i < 6; ++i) {
    const toml::table* row = (*a)[i].as_table();
    const std::string name = "robot.rows[" + std::to_string(i) + "]";
    if (!row) {
      r.fail(n, name + " must be a table { a = .., d = .., alpha = .., offset = .. }");
      return false;
    }
    r.only_keys(*row, name, {"a", "d", "alpha", "alpha_deg", "offset", "offset_deg"});
    DhRow& d = rows[i];
    r.number(row, name, "a", d.a, -100.0, 100.0);
    r.number(row, name, "d", d.b, -100.0, 100.0);
    r.angle(row, name, "alpha", d.alpha, -10.0, 10.0);
    r.angle(row, name, "offset", d.theta_offset, -10.0, 10.0);
  }
  return !r.failed();
}

/// [[robot.joint]] x6 and [robot.flange]: the form `resolved_cell_text` writes.
bool read_joint_list(Reader& r, const toml::table& robot, UrdfChain& chain) {
  const toml::node* n = robot.get("joint");
  const toml::array* a = n ? n->as_array() : nullptr;
  if (!a || a->size() != 6) {
    r.fail(n ? n : &robot, "robot.joint must list exactly six joints ([[robot.joint]] tables; " +
                               std::string("it has ") + std::to_string(a ? a->size() : 0) +
                               "); the virtual seventh joint is added from [tool]");
    return false;
  }
  for (std::size_t i = 0; i < 6; ++i) {
    const toml::table* j = (*a)[i].as_table();
    const std::string name = "robot.joint[" + std::to_string(i) + "]";
    if (!j) {
      r.fail(n, name + " must be a table");
      return false;
    }
    r.only_keys(*j, name,
                {"name", "xyz", "rpy", "rpy_deg", "quaternion", "axis", "offset", "offset_deg"});
    r.text(j, name, "name", chain.names[i]);
    chain.joints[i].origin = read_frame(r, *j, name, false);
    Vec3 axis = Vec3::UnitZ();
    r.numbers<3>(j, name, "axis", axis, -100.0, 100.0);
    if (!r.failed() && axis.norm() < 1e-9) r.fail(j->get("axis"), name + ".axis has zero length");
    if (!r.failed()) chain.joints[i].axis = axis.normalized();
    r.angle(j, name, "offset", chain.joints[i].offset, -10.0, 10.0);
  }
  if (const toml::node* f = robot.get("flange")) {
    const toml::table* ft = f->as_table();
    if (!ft) {
      r.fail(f, "robot.flange must be a table { xyz = .., rpy = .. }");
      return false;
    }
    r.only_keys(*ft, "robot.flange", {"xyz", "rpy", "rpy_deg", "quaternion"});
    chain.flange = read_frame(r, *ft, "robot.flange", false);
  }
  return !r.failed();
}

/// The robot as the cell gives it, before the chain is made: a URDF's or the written-out
/// joints' chain, or the DH rows.
struct RobotForm {
  UrdfChain chain;                ///< URDF or written-out joints
  DhRows6 rows{};                 ///< standard or modified DH
  bool limits_from_urdf = false;  ///< the URDF gives limits and velocity ratings
};

/// [robot], checked for its form: exactly one of a DH table, a URDF, or the joints written out,
/// with no key of another form (it would be ignored silently). nullptr after a failure.
const toml::table* robot_section(Reader& r) {
  const toml::table* robot =
      r.section("robot", {"dh", "rows", "urdf", "base_link", "tip_link", "joint", "flange"});
  if (!robot) {
    r.fail(nullptr,
           "the cell has no [robot] (dh = \"standard\" with rows, urdf = \"FILE\", or "
           "[[robot.joint]] tables)");
    return nullptr;
  }
  const int forms = int(robot->get("dh") != nullptr) + int(robot->get("urdf") != nullptr) +
                    int(robot->get("joint") != nullptr);
  if (forms != 1) {
    r.fail(robot, "[robot] must give exactly one of dh (with rows), urdf, or [[robot.joint]]");
    return nullptr;
  }
  const auto foreign = [&](std::initializer_list<const char*> keys, const char* form) {
    for (const char* k : keys)
      if (const toml::node* n = robot->get(k))
        r.fail(n, std::string("robot.") + k + " does not belong to a robot given by " + form);
  };
  if (robot->get("dh")) foreign({"urdf", "base_link", "tip_link", "joint", "flange"}, "dh rows");
  if (robot->get("urdf")) foreign({"rows", "joint", "flange"}, "a URDF");
  if (robot->get("joint")) foreign({"rows", "base_link", "tip_link"}, "[[robot.joint]] tables");
  if (r.failed()) return nullptr;
  return robot;
}

/// The robot of [robot] in its form: DH rows, a URDF (relative to base_dir, read by
/// urdf_reader) or the joints written out. Fills f, c.source and c.joint_names (and c.urdf,
/// c.base_link, c.tip_link for a URDF). False after a failure.
bool read_robot(Reader& r, const toml::table& robot, const std::string& base_dir,
                UrdfReader urdf_reader, Cell& c, RobotForm& f) {
  std::string dh_kind;
  if (robot.get("dh")) {
    r.text(&robot, "robot", "dh", dh_kind);
    if (dh_kind != "standard" && dh_kind != "modified")
      r.fail(robot.get("dh"),
             "robot.dh must be \"standard\" (Rz(theta) Tz(d) Tx(a) Rx(alpha)) "
             "or \"modified\" (Rx(alpha) Tx(a) Rz(theta) Tz(d), Craig)");
    if (r.failed() || !read_dh_rows(r, robot, f.rows)) return false;
    c.source = dh_kind == "standard" ? ChainSource::dh : ChainSource::modified_dh;
    for (int i = 0; i < 6; ++i) c.joint_names[i] = "joint " + std::to_string(i + 1);
  } else if (robot.get("urdf")) {
    std::string file;
    r.text(&robot, "robot", "urdf", file);
    r.text(&robot, "robot", "base_link", c.base_link);
    r.text(&robot, "robot", "tip_link", c.tip_link);
    if (c.base_link.empty() || c.tip_link.empty())
      r.fail(robot.get("urdf"),
             "robot.urdf needs robot.base_link and robot.tip_link (the "
             "chain runs from the base link to the flange link)");
    if (r.failed()) return false;
    c.urdf = join_path(base_dir, file);
    if (!urdf_reader) {
      r.fail(robot.get("urdf"),
             "robot.urdf: this program reads no URDF (weldctl and puma-drives are static "
             "programs for the target, built without urdfdom); give it the cell with its joints "
             "written out, made on a host by: weldpath cell resolve --cell " +
                 r.source() + " --out RESOLVED.toml");
      return false;
    }
    std::string why;
    if (!urdf_reader(c.urdf, c.base_link, c.tip_link, f.chain, why)) {
      r.fail(robot.get("urdf"), "robot.urdf: " + why);
      return false;
    }
    c.source = ChainSource::urdf;
    c.joint_names = f.chain.names;
    f.limits_from_urdf = true;
  } else {
    if (!read_joint_list(r, robot, f.chain)) return false;
    c.source = ChainSource::joints;
    c.joint_names = f.chain.names;
    for (int i = 0; i < 6; ++i)
      if (c.joint_names[i].empty()) c.joint_names[i] = "joint " + std::to_string(i + 1);
  }
  return true;
}

/// [tool], the electrode frame in the flange frame (electrode along its z axis), and the
/// augmented chain of f's robot with it. Reads c.source; fills c.model.tool and c.model.chain.
/// False after a failure.
bool read_tool(Reader& r, const RobotForm& f, Cell& c) {
  const toml::table* tool = r.section("tool", {"xyz", "rpy", "rpy_deg", "quaternion", "axis"});
  if (!tool) {
    r.fail(nullptr,
           "the cell has no [tool] (the electrode frame on the flange: xyz and rpy, "
           "quaternion or axis)");
    return false;
  }
  if (!tool->get("xyz")) r.fail(tool, "tool.xyz (the electrode tip on the flange) is missing");
  c.model.tool = read_frame(r, *tool, "tool", true);
  if (r.failed()) return false;
  if (c.source == ChainSource::dh)
    c.model.chain = augmented_dh_chain(f.rows, c.model.tool);
  else if (c.source == ChainSource::modified_dh)
    c.model.chain = augmented_modified_dh_chain(f.rows, c.model.tool);
  else
    c.model.chain = augmented_joint_chain(f.chain.joints, f.chain.flange, c.model.tool);
  return true;
}

/// [limits]: the URDF's where it has them, or the file's (which override a URDF's), every joint
/// limited and not inverted; theta_R (default the middle) inside them. robot is where a missing
/// [limits] is reported. Reads f and c.joint_names; fills c.model.limits and c.model.theta_R.
/// False after a failure that ends the reading (a bad theta_R does not).
bool read_limits(Reader& r, const toml::table* robot, const RobotForm& f, Cell& c) {
  const toml::table* lim =
      r.section("limits", {"min", "min_deg", "max", "max_deg", "theta_R", "theta_R_deg"});
  JointLimits limits;
  std::array<bool, 6> have{};
  if (f.limits_from_urdf) {
    limits = f.chain.limits;
    have = f.chain.has_limits;
  }
  const bool file_min = Reader::has_angle(lim, "min"), file_max = Reader::has_angle(lim, "max");
  if (file_min != file_max) r.fail(lim, "limits: give both min and max (or min_deg and max_deg)");
  if (file_min && file_max) {
    r.angles<6>(lim, "limits", "min", limits.min, -kAngleBound, kAngleBound);
    r.angles<6>(lim, "limits", "max", limits.max, -kAngleBound, kAngleBound);
    have.fill(true);
  }
  if (r.failed()) return false;
  for (int i = 0; i < 6; ++i) {
    if (!have[i]) {
      r.fail(lim ? static_cast<const toml::node*>(lim) : robot,
             "joint " + std::to_string(i + 1) + " (" + c.joint_names[i] + ") has no limits" +
                 (f.limits_from_urdf ? " in the URDF (a continuous joint)" : "") +
                 ": give [limits] min and max (radians, or min_deg/max_deg)");
      return false;
    }
    if (!(limits.min(i) < limits.max(i))) {
      r.fail(lim ? static_cast<const toml::node*>(lim) : robot,
             "joint " + std::to_string(i + 1) + " (" + c.joint_names[i] +
                 "): the limits are inverted or empty (min " + Reader::num(limits.min(i)) +
                 " >= max " + Reader::num(limits.max(i)) + " rad)");
      return false;
    }
  }
  c.model.limits = limits;
  c.model.theta_R = 0.5 * (limits.min + limits.max);
  r.angles<6>(lim, "limits", "theta_R", c.model.theta_R, -kAngleBound, kAngleBound);
  for (int i = 0; i < 6 && !r.failed(); ++i)
    if (c.model.theta_R(i) < limits.min(i) || c.model.theta_R(i) > limits.max(i))
      r.fail(lim->get("theta_R") ? lim->get("theta_R") : Reader::node(lim, "theta_R_deg"),
             "limits.theta_R: joint " + std::to_string(i + 1) + " lies outside its limits");
  return true;
}

/// [home]: the home pose (default theta_R), inside the limits. Reads c.model; fills c.home.
void read_home(Reader& r, Cell& c) {
  const JointLimits& limits = c.model.limits;
  c.home = c.model.theta_R;
  const toml::table* home = r.section("home", {"theta", "theta_deg"});
  r.angles<6>(home, "home", "theta", c.home, -kAngleBound, kAngleBound);
  for (int i = 0; i < 6 && !r.failed(); ++i)
    if (c.home(i) < limits.min(i) || c.home(i) > limits.max(i))
      r.fail(home, "home: joint " + std::to_string(i + 1) + " (" + c.joint_names[i] +
                       ") lies outside its limits");
}

/// Six [[drive]] tables, one per joint in joint order, each node id once; each drive's software
/// limits (0x607D) are its joint's limits through its encoder. Reads f (a URDF's velocity
/// ratings) and c.model.limits; fills c.drives.
void read_drives(Reader& r, const RobotForm& f, Cell& c) {
  const JointLimits& limits = c.model.limits;
  const toml::node* dn = r.root().get("drive");
  const toml::array* drives = dn ? dn->as_array() : nullptr;
  if (!drives || drives->size() != 6) {
    r.fail(dn, "the cell must describe six drives ([[drive]] tables, in joint order; it has " +
                   std::to_string(drives ? drives->size() : 0) + ")");
    return;
  }
  std::set<int> ids;
  for (std::size_t i = 0; i < 6 && !r.failed(); ++i) {
    const toml::table* t = (*drives)[i].as_table();
    const std::string name = "drive[" + std::to_string(i) + "]";
    if (!t) {
      r.fail(dn, name + " must be a table");
      return;
    }
    CellDrive& d = c.drives[i];
    d.node_id = static_cast<std::uint8_t>(i + 1);
    // A URDF's <limit velocity> is the joint's rating unless the drive says otherwise.
    if (f.limits_from_urdf && f.chain.max_velocity(static_cast<int>(i)) > 0.0)
      d.max_velocity = f.chain.max_velocity(static_cast<int>(i));
    read_drive(r, *t, name, d);
    if (!r.failed() && !ids.insert(d.node_id).second)
      r.fail(t->get("node_id"), name + ".node_id " + std::to_string(d.node_id) +
                                    " is already the node of another drive");
    if (r.failed()) return;
    // The drive's own software limits (0x607D) are the joint limits through its encoder.
    const CountLimits counts = joint_limit_counts(d.encoder, limits.min(static_cast<int>(i)),
                                                  limits.max(static_cast<int>(i)));
    if (!counts.in_range) {
      r.fail(t, name +
                    ": the joint limits do not fit the drive's 32-bit position range with "
                    "this encoder scaling");
      return;
    }
    d.setup.min_position_counts = counts.min_counts;
    d.setup.max_position_counts = counts.max_counts;
  }
}

/// The whole cell file: [cell]'s name, the robot, the tool and chain, the limits, home and the
/// drives, each in turn (each later one checked against the earlier ones). Fills c; the first
/// problem fails r.
void read(Reader& r, const std::string& base_dir, UrdfReader urdf_reader, Cell& c) {
  r.only_sections({"cell", "robot", "limits", "home", "tool", "drive"});
  if (const toml::table* t = r.section("cell", {"name", "description"})) {
    r.text(t, "cell", "name", c.name);
    r.text(t, "cell", "description", c.description);
  }
  const toml::table* robot = robot_section(r);
  if (!robot) return;
  RobotForm f;
  if (!read_robot(r, *robot, base_dir, urdf_reader, c, f)) return;
  if (!read_tool(r, f, c)) return;
  if (!read_limits(r, robot, f, c)) return;
  read_home(r, c);
  read_drives(r, f, c);
}

/// A TOML basic string: quotes, backslashes and control characters escaped.
std::string quoted(const std::string& v) {
  std::string s = "\"";
  for (const char ch : v) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      s += '\\';
      s += ch;
    } else if (c < 0x20 || c == 0x7F) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04X", c);
      s += b;
    } else {
      s += ch;
    }
  }
  return s + "\"";
}

std::string g17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

template <int N>
std::string array_text(const Eigen::Matrix<double, N, 1>& v) {
  std::string s = "[";
  for (int i = 0; i < N; ++i) s += (i ? ", " : "") + g17(v(i));
  return s + "]";
}

/// Quaternion [x, y, z, w] of a rotation (exact for the identity).
std::string quaternion_text(const Mat3& R) {
  const Eigen::Quaterniond q(R);
  return array_text<4>((Eigen::Matrix<double, 4, 1>() << q.x(), q.y(), q.z(), q.w()).finished());
}

std::string pdo_text(const hal::canopen::PdoMapping& m) {
  std::string s = "[";
  for (std::size_t i = 0; i < m.count; ++i) {
    char b[24];
    std::snprintf(b, sizeof b, "%s\"%04X:%02X:%u\"", i ? ", " : "", m.entries[i].index,
                  m.entries[i].subindex, m.entries[i].bits);
    s += b;
  }
  return s + "]";
}

}  // namespace

CellResult parse_cell(const std::string& text, const std::string& source_name,
                      const std::string& base_dir, UrdfReader urdf) {
  CellResult out;
  toml::parse_result parsed;
  if (!detail::parse_toml_text(text, source_name, parsed, out.error)) return out;
  Reader r(parsed.table(), source_name);
  out.cell.file = source_name;
  read(r, base_dir, urdf, out.cell);
  if (r.failed()) {
    out.error = r.error();
    return out;
  }
  if (out.cell.name.empty()) {
    const auto slash = source_name.rfind('/');
    std::string stem = source_name.substr(slash == std::string::npos ? 0 : slash + 1);
    if (const auto dot = stem.rfind('.'); dot != std::string::npos) stem.resize(dot);
    out.cell.name = stem;
  }
  out.ok = true;
  return out;
}

CellResult load_cell_file(const std::string& path, UrdfReader urdf) {
  std::string text;
  if (!detail::read_text_file(path, text)) {
    CellResult out;
    out.error = path + ": cannot open the cell file";
    return out;
  }
  return parse_cell(text, path, detail::dir_of(path), urdf);
}

std::string cell_identity_text(const Cell& cell) {
  std::istringstream in(resolved_cell_text(cell));
  std::string out, line;
  while (std::getline(in, line)) {
    if (line.rfind('#', 0) == 0 || line.rfind("name = ", 0) == 0 ||
        line.rfind("description = ", 0) == 0)
      continue;
    out += line;
    out += '\n';
  }
  return out;
}

std::string resolved_cell_text(const Cell& c) {
  std::ostringstream o;
  o << "# Cell " << c.name << ", resolved from " << c.file;
  if (c.source == ChainSource::urdf)
    o << " (URDF " << c.urdf << ", " << c.base_link << " to " << c.tip_link << ")";
  o << ": every joint written out, so that a program without a URDF reader reads the same robot.\n"
    << "# Radians and metres. Joint i = origin (fixed transform), then rotation about axis.\n\n";
  o << "[cell]\nname = " << quoted(c.name) << "\n";
  if (!c.description.empty()) o << "description = " << quoted(c.description) << "\n";
  const JointChain j = c.model.chain.kind() == Chain::Kind::joints
                           ? c.model.chain.joints()
                           : to_joint_chain(c.model.chain.dh());
  // Joint 7's origin is (joint 6 to flange) * tool: the flange is that times the tool's inverse.
  const Pose& o7 = j.joints()[kRobotJoints].origin;
  Pose flange;
  flange.R = o7.R * c.model.tool.R.transpose();
  flange.p = o7.p - flange.R * c.model.tool.p;
  // A DH chain's joint 7 is Rz(theta_7) then row 7's Tz(b7): its origin is F_6 itself, and the
  // torch Tz(b7) commutes with the rotation about z.
  if (c.model.chain.kind() == Chain::Kind::dh) flange = o7;
  for (int i = 0; i < kRobotJoints; ++i) {
    const ChainJoint& k = j.joints()[i];
    o << "\n[[robot.joint]]\nname = " << quoted(c.joint_names[i])
      << "\nxyz = " << array_text<3>(k.origin.p) << "\nquaternion = " << quaternion_text(k.origin.R)
      << "\naxis = " << array_text<3>(k.axis) << "\noffset = " << g17(k.offset) << "\n";
  }
  o << "\n[robot.flange]\nxyz = " << array_text<3>(flange.p)
    << "\nquaternion = " << quaternion_text(flange.R) << "\n";
  o << "\n[limits]\nmin = " << array_text<6>(c.model.limits.min)
    << "\nmax = " << array_text<6>(c.model.limits.max)
    << "\ntheta_R = " << array_text<6>(c.model.theta_R) << "\n";
  o << "\n[home]\ntheta = " << array_text<6>(c.home) << "\n";
  o << "\n[tool]\nxyz = " << array_text<3>(c.model.tool.p)
    << "\nquaternion = " << quaternion_text(c.model.tool.R) << "\n";
  for (const CellDrive& d : c.drives) {
    o << "\n[[drive]]\nnode_id = " << int(d.node_id)
      << "\ncounts_per_motor_rev = " << g17(d.encoder.counts_per_motor_rev)
      << "\ngear_ratio = " << g17(d.encoder.gear_ratio)
      << "\ndirection = " << int(d.encoder.direction)
      << "\nzero_offset_counts = " << d.encoder.offset_counts
      << "\nmax_velocity = " << g17(d.max_velocity)
      << "\nmax_acceleration = " << g17(d.max_acceleration)
      << "\nrpdo1 = " << pdo_text(d.setup.rpdo1) << "\ntpdo1 = " << pdo_text(d.setup.tpdo1)
      << "\nquick_stop_option = " << d.setup.quick_stop_option
      << "\nfollowing_error_window = " << d.setup.following_error_window
      << "\nvendor_id = " << d.setup.vendor_id << "\nproduct_code = " << d.setup.product_code
      << "\n";
  }
  return o.str();
}

}  // namespace arcsym::cell
