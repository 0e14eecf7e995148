#include "arcsym/firmware/config_file.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "arcsym/cell/cell_file.hpp"
#include "arcsym/cell/toml_reader.hpp"

namespace arcsym::firmware {

void apply_cell(const cell::Cell& cell, WeldctlConfig& c) {
  c.cell = cell;
  for (std::size_t i = 0; i < 6; ++i) {
    const cell::CellDrive& d = cell.drives[i];
    c.supervision.max_velocity(static_cast<int>(i)) = d.max_velocity;
    c.supervision.max_acceleration(static_cast<int>(i)) = d.max_acceleration;
  }
}

namespace {

using Reader = cell::detail::TomlReader;
namespace detail = cell::detail;
using cell::UrdfReader;

/// [cell] file = "..." (relative to weldctl.toml), or the built-in Puma cell.
void read_cell(Reader& r, const std::string& source, UrdfReader urdf, WeldctlConfig& c) {
  cell::Cell cell = cell::puma560_cell();
  if (const toml::table* t = r.section("cell", {"file"})) {
    std::string file;
    r.text(t, "cell", "file", file);
    if (file.empty() && t->get("file") && !r.failed())
      r.fail(t->get("file"), "cell.file must name a cell file");
    if (r.failed() || file.empty()) return apply_cell(cell, c);
    const std::string path = detail::join_path(detail::dir_of(source), file);
    cell::CellResult cr = cell::load_cell_file(path, urdf);
    if (!cr.ok) return r.fail(r.node(t, "file"), "cell.file: " + cr.error);
    cell = std::move(cr.cell);
  }
  apply_cell(cell, c);
}

/// [controller]: the cycle, the strategy and its theta_bar (needed by "mean"), the null-space
/// and feedback gains, the pivot floor. Fills c.controller.
void read_controller(Reader& r, WeldctlConfig& c) {
  const toml::table* t = r.section("controller", {"cycle_ms", "strategy", "theta_bar", "k_null",
                                                  "feedback_gain", "pivot_floor"});
  if (!t) return;
  double cycle_ms = c.controller.dt * 1e3;
  r.number(t, "controller", "cycle_ms", cycle_ms, 0.25, 100.0);
  c.controller.dt = cycle_ms * 1e-3;
  std::string s = "mid";
  r.text(t, "controller", "strategy", s);
  if (!parse_strategy(s, c.controller.strategy)) {
    r.fail(r.node(t, "strategy"), "controller.strategy must be none, mid or mean (got " + s + ")");
  }
  r.numbers<6>(t, "controller", "theta_bar", c.controller.theta_bar, -10.0, 10.0);
  if (c.controller.strategy == Strategy::mean && !r.node(t, "theta_bar"))
    r.fail(t,
           "controller.strategy = \"mean\" needs controller.theta_bar (theta_Lambda, from "
           "weldpath simulate --strategy mean)");
  c.controller.theta_bar_given = r.node(t, "theta_bar") != nullptr;
  r.number(t, "controller", "k_null", c.controller.k_null, 0.0, 1e3);
  r.number(t, "controller", "feedback_gain", c.controller.feedback_gain, 0.0, 1e5);
  r.number(t, "controller", "pivot_floor", c.controller.pivot_floor, 1e-300, 1.0);
}

/// [supervision]: the supervisor's margins and limits, never looser than the cell's drive
/// ratings (rated), with an approach speed every joint may take. Fills c.supervision and
/// c.controller.min_rcond.
void read_supervision(Reader& r, const SupervisionLimits& rated, WeldctlConfig& c) {
  const toml::table* t =
      r.section("supervision", {"limit_margin_rad", "max_velocity", "max_acceleration",
                                "max_following_error_rad", "min_rcond", "stop_deceleration",
                                "approach_speed", "max_position_jump_m", "max_axis_jump_rad"});
  if (!t) return;
  SupervisionLimits& s = c.supervision;
  r.number(t, "supervision", "limit_margin_rad", s.limit_margin_rad, 0.0, 1.0);
  r.numbers<6>(t, "supervision", "max_velocity", s.max_velocity, 1e-6, 100.0);
  r.numbers<6>(t, "supervision", "max_acceleration", s.max_acceleration, 1e-6, 1e4);
  // The supervisor may be stricter than the drives, never looser.
  for (int i = 0; i < 6 && !r.failed(); ++i) {
    if (s.max_velocity(i) > rated.max_velocity(i))
      r.fail(r.node(t, "max_velocity"), "supervision.max_velocity[" + std::to_string(i) + "] (" +
                                            Reader::num(s.max_velocity(i)) +
                                            " rad/s) exceeds what drive " + std::to_string(i + 1) +
                                            " of cell " + c.cell.name + " can do (" +
                                            Reader::num(rated.max_velocity(i)) + " rad/s)");
    if (s.max_acceleration(i) > rated.max_acceleration(i))
      r.fail(r.node(t, "max_acceleration"),
             "supervision.max_acceleration[" + std::to_string(i) + "] (" +
                 Reader::num(s.max_acceleration(i)) + " rad/s^2) exceeds what drive " +
                 std::to_string(i + 1) + " of cell " + c.cell.name + " can do (" +
                 Reader::num(rated.max_acceleration(i)) + " rad/s^2)");
  }
  r.number(t, "supervision", "max_following_error_rad", s.max_following_error_rad, 1e-6, 10.0);
  r.number(t, "supervision", "min_rcond", c.controller.min_rcond, 0.0, 1.0);
  r.number(t, "supervision", "stop_deceleration", s.stop_deceleration, 1e-3, 1e4);
  r.number(t, "supervision", "approach_speed", s.approach_speed, 1e-3, 10.0);
  // The approach's cosine profile peaks at approach_speed on the joint that moves furthest
  // (weld_controller.cpp, approach_cycles), which may be any joint: it must be a speed the
  // slowest joint may take, or the supervisor stops every approach that moves that joint most.
  Vec6::Index slowest = 0;
  const double vmin = s.max_velocity.minCoeff(&slowest);
  if (s.approach_speed > vmin) {
    const toml::node* at = r.node(t, "approach_speed");
    r.fail(at ? at : r.node(t, "max_velocity"),
           "supervision.approach_speed (" + Reader::num(s.approach_speed) +
               " rad/s, the approach's peak joint speed) exceeds the smallest "
               "supervision.max_velocity (" +
               Reader::num(vmin) + " rad/s, joint " + std::to_string(slowest + 1) + ")");
  }
  r.number(t, "supervision", "max_position_jump_m", s.max_position_jump_m, 1e-6, 1.0);
  r.number(t, "supervision", "max_axis_jump_rad", s.max_axis_jump_rad, 1e-6, 3.2);
}

/// [bus]: the CAN interface and its timing (the node ids are the cell's). Fills c.bus.
void read_bus(Reader& r, WeldctlConfig& c) {
  const toml::table* t = r.section(
      "bus", {"interface", "node_ids", "bitrate", "heartbeat_ms", "heartbeat_timeout_ms"});
  if (!t) return;
  r.text(t, "bus", "interface", c.bus.interface);
  if (c.bus.interface.empty() || c.bus.interface.size() >= 16)
    r.fail(r.node(t, "interface"), "bus.interface must be a CAN interface name (or \"sim\")");
  if (const toml::node* n = r.node(t, "node_ids"))
    r.fail(n,
           "bus.node_ids belongs to the cell file now (each [[drive]] has its node_id), so "
           "that weldctl and the drive emulator use the same ids");
  r.integer(t, "bus", "bitrate", c.bus.timing.bitrate, 10'000, 1'000'000);
  r.integer(t, "bus", "heartbeat_ms", c.bus.timing.heartbeat_ms, 1, 10'000);
  r.integer(t, "bus", "heartbeat_timeout_ms", c.bus.timing.heartbeat_timeout_ms, 1, 60'000);
  if (c.bus.timing.heartbeat_timeout_ms <= c.bus.timing.heartbeat_ms)
    r.fail(r.node(t, "heartbeat_timeout_ms"),
           "bus.heartbeat_timeout_ms must exceed bus.heartbeat_ms");
}

/// [power_source]: its node (none of the cell's drives') and the arc's timing. Reads c.cell;
/// fills c.power_source.
void read_power_source(Reader& r, WeldctlConfig& c) {
  const toml::table* t = r.section("power_source", {"node", "preflow_s", "ignition_timeout_s",
                                                    "burnback_s", "postflow_s", "wire_feed_m_min"});
  if (!t) return;
  PowerSourceSettings& p = c.power_source;
  r.integer(t, "power_source", "node", p.node, 1, 127);
  for (std::size_t i = 0; i < c.cell.drives.size(); ++i)
    if (p.node == c.cell.drives[i].node_id)
      r.fail(r.node(t, "node"),
             "power_source.node is the node id of drive " + std::to_string(i + 1) + " in the cell");
  r.number(t, "power_source", "preflow_s", p.preflow_s, 0.0, 10.0);
  r.number(t, "power_source", "ignition_timeout_s", p.ignition_timeout_s, 0.01, 10.0);
  r.number(t, "power_source", "burnback_s", p.burnback_s, 0.0, 2.0);
  r.number(t, "power_source", "postflow_s", p.postflow_s, 0.0, 10.0);
  r.number(t, "power_source", "wire_feed_m_min", p.wire_feed_m_min, 0.1, 30.0);
}

/// [server]: the intake's address, port, key file (relative to source) and limits. Fills
/// c.listen_address, c.listen_port, c.key_file and c.intake_limits.
void read_server(Reader& r, const std::string& source, WeldctlConfig& c) {
  const toml::table* t = r.section(
      "server", {"address", "port", "key_file", "max_clients", "max_frame_bytes",
                 "handshake_timeout_ms", "idle_timeout_ms", "frame_timeout_ms", "send_timeout_ms"});
  if (!t) return;
  r.text(t, "server", "address", c.listen_address);
  r.integer(t, "server", "port", c.listen_port, 1, 65535);
  std::string key;
  r.text(t, "server", "key_file", key);
  if (!key.empty()) c.key_file = detail::join_path(detail::dir_of(source), key);
  IntakeLimits& l = c.intake_limits;
  r.integer(t, "server", "max_clients", l.max_clients, 1, kMaxIntakeClients);
  // The smallest useful frame holds a sealed HELLO_ACK; the largest is the protocol's.
  r.integer(t, "server", "max_frame_bytes", l.max_frame_bytes, 512,
            static_cast<std::uint32_t>(protocol::kMaxFrame));
  r.integer(t, "server", "handshake_timeout_ms", l.handshake_timeout_ms, 10, 600'000);
  r.integer(t, "server", "idle_timeout_ms", l.idle_timeout_ms, 10, 86'400'000);
  r.integer(t, "server", "frame_timeout_ms", l.frame_timeout_ms, 10, 600'000);
  r.integer(t, "server", "send_timeout_ms", l.send_timeout_ms, 10, 600'000);
}

/// [realtime]: the cycle's CPU and priority. Fills c.cpu and c.priority.
void read_realtime(Reader& r, WeldctlConfig& c) {
  const toml::table* t = r.section("realtime", {"cpu", "priority"});
  if (!t) return;
  r.integer(t, "realtime", "cpu", c.cpu, -1, 1023);
  r.integer(t, "realtime", "priority", c.priority, 1, 99);
}

/// [placement]: the part frame in the base frame. Fills c.placement.
void read_placement(Reader& r, WeldctlConfig& c) {
  const toml::table* t = r.section("placement", {"xyz", "yaw", "roll", "pitch"});
  if (!t) return;
  // The part frame in the base frame, as weldpath writes it: R = Rz(yaw) Ry(pitch) Rx(roll).
  Vec3 xyz = c.placement.p;
  double roll = 0.0, pitch = 0.0;
  r.number(t, "placement", "roll", roll, -10.0, 10.0);
  r.number(t, "placement", "pitch", pitch, -10.0, 10.0);
  double yaw = 0.0;
  r.numbers<3>(t, "placement", "xyz", xyz, -10.0, 10.0);
  r.number(t, "placement", "yaw", yaw, -10.0, 10.0);
  c.placement.p = xyz;
  c.placement.R = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                   Eigen::AngleAxisd(roll, Vec3::UnitX()))
                      .toRotationMatrix();
}

/// [home]: the home pose, over the cell's. Fills c.cell.home.
void read_home(Reader& r, WeldctlConfig& c) {
  const toml::table* t = r.section("home", {"theta"});
  if (!t) return;
  r.numbers<6>(t, "home", "theta", c.cell.home, -10.0, 10.0);
}

/// The whole of weldctl.toml: the sections it may have, the cell first (every other section is
/// checked against it), then each section in turn. Fills c; the first problem fails r.
void read(Reader& r, const std::string& source, UrdfReader urdf, WeldctlConfig& c) {
  for (const char* moved : {"limits", "encoders"})
    if (const toml::node* n = r.root().get(moved))
      r.fail(n, std::string("[") + moved +
                    "] belongs to the cell file now ([cell] file = "
                    "\"...\"; its [limits] and [[drive]] tables), so that weldctl, weldpath and "
                    "the drive "
                    "emulator read the same robot");
  r.only_sections({"cell", "controller", "supervision", "bus", "power_source", "server", "realtime",
                   "placement", "home", "limits", "encoders"});
  read_cell(r, source, urdf, c);
  if (r.failed()) return;
  const SupervisionLimits rated = c.supervision;  // the cell's drive ratings
  read_controller(r, c);
  read_supervision(r, rated, c);
  read_bus(r, c);
  read_power_source(r, c);
  read_server(r, source, c);
  read_realtime(r, c);
  read_placement(r, c);
  read_home(r, c);
}

}  // namespace

ConfigResult parse_config(const std::string& text, const std::string& source_name,
                          cell::UrdfReader urdf) {
  ConfigResult out;
  toml::parse_result parsed;
  if (!detail::parse_toml_text(text, source_name, parsed, out.error)) return out;
  Reader r(parsed.table(), source_name);
  read(r, source_name, urdf, out.config);
  if (r.failed()) {
    out.error = r.error();
    return out;
  }
  out.ok = true;
  return out;
}

ConfigResult load_config_file(const std::string& path, cell::UrdfReader urdf) {
  std::string text;
  if (!detail::read_text_file(path, text)) {
    ConfigResult out;
    out.error = path + ": cannot open the configuration file";
    return out;
  }
  return parse_config(text, path, urdf);
}

}  // namespace arcsym::firmware
