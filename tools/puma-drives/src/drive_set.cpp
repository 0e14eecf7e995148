#include "puma_drives/drive_set.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "arcsym/hal/canopen/cob_id.hpp"
#include "arcsym/hal/clock.hpp"

namespace puma_drives {

namespace co = arcsym::hal::canopen;

void apply_cell(const arcsym::cell::Cell& cell, EmulatorConfig& cfg) {
  cfg.nodes.clear();
  for (std::size_t i = 0; i < 6; ++i) {
    const arcsym::cell::CellDrive& d = cell.drives[i];
    cfg.node_ids[i] = d.node_id;
    cfg.nodes.push_back(d.node_id);
    cfg.encoders[i] = d.encoder;
    cfg.max_velocity_rad_s[i] = d.max_velocity;
    cfg.max_acceleration_rad_s2[i] = d.max_acceleration;
    cfg.drives[i] = d.setup;
    cfg.initial_rad[i] = cell.home(static_cast<int>(i));
  }
}

AxisLimits axis_limits(const EmulatorConfig& cfg, std::size_t i) {
  const double k = arcsym::hal::counts_per_radian(cfg.encoders[i]);
  AxisLimits l;
  l.max_velocity = cfg.max_velocity_rad_s[i] * k;
  l.max_acceleration = cfg.max_acceleration_rad_s2[i] * k;
  l.quick_stop_deceleration = 2.0 * l.max_acceleration;
  const std::int32_t a =
      arcsym::hal::joint_to_counts(cfg.encoders[i], -cfg.position_limit_rad[i]).counts;
  const std::int32_t b =
      arcsym::hal::joint_to_counts(cfg.encoders[i], cfg.position_limit_rad[i]).counts;
  l.min_position = std::min(a, b);
  l.max_position = std::max(a, b);
  // Window: 50 ms at full speed. A drive that cannot keep up for that long faults.
  l.following_error_window = static_cast<std::uint32_t>(0.05 * l.max_velocity);
  return l;
}

std::string power_source_problem(const EmulatorConfig& cfg) {
  const PowerSourceConfig& p = cfg.power_source;
  if (p.node_id == 0) return "";
  if (!co::valid_node_id(p.node_id))
    return "node id " + std::to_string(p.node_id) + " is outside 1..127";
  const auto it = std::find(cfg.node_ids.begin(), cfg.node_ids.end(), p.node_id);
  if (it != cfg.node_ids.end())
    return "node " + std::to_string(p.node_id) + " is the drive of joint " +
           std::to_string(it - cfg.node_ids.begin() + 1);
  if (p.ignition_ms > kMaxIgnitionMs)
    return "ignition delay " + std::to_string(p.ignition_ms) + " ms is above " +
           std::to_string(kMaxIgnitionMs) + " ms";
  return "";
}

DriveSet::DriveSet(const EmulatorConfig& cfg) : rng_(cfg.seed ? cfg.seed : 1) {
  for (std::uint8_t id : cfg.nodes) {
    const auto it = std::find(cfg.node_ids.begin(), cfg.node_ids.end(), id);
    if (it == cfg.node_ids.end()) continue;
    const auto axis = static_cast<std::size_t>(it - cfg.node_ids.begin());
    const std::int32_t start =
        arcsym::hal::joint_to_counts(cfg.encoders[axis], cfg.initial_rad[axis]).counts;
    nodes_.emplace_back(id, axis_limits(cfg, axis), start, cfg.drives[axis]);
  }
  if (cfg.power_source.node_id != 0 && power_source_problem(cfg).empty())
    power_.emplace(cfg.power_source);
}

DriveNode* DriveSet::node(std::uint8_t id) {
  for (DriveNode& n : nodes_)
    if (n.id() == id) return &n;
  return nullptr;
}

bool DriveSet::drop_roll() {
  if (inj_.drop_fraction <= 0.0) return false;
  // splitmix64: deterministic for a given seed, so a failing run can be repeated.
  std::uint64_t z = (rng_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53 < inj_.drop_fraction;
}

void DriveSet::collect(std::uint8_t id, std::vector<Frame>& produced, std::int64_t now) {
  for (const Frame& f : produced) {
    if (inj_.silent[id]) continue;
    if (drop_roll()) {
      ++counters_.dropped_injected;
      continue;
    }
    const bool tpdo = (f.can_id & 0x780) == co::kTpdo1Base;
    if (tpdo && inj_.tpdo_delay_ns > 0) {
      ++counters_.delayed;
      queue_.push_back({now + inj_.tpdo_delay_ns, f});
    } else {
      queue_.push_back({now, f});
    }
  }
  produced.clear();
}

void DriveSet::power_on(std::int64_t now) {
  for (DriveNode& n : nodes_) {
    n.power_on(now, scratch_);
    collect(n.id(), scratch_, now);
  }
  if (power_) {
    power_->power_on(now, scratch_);
    collect(power_->id(), scratch_, now);
  }
}

void DriveSet::on_frame(const Frame& f, std::int64_t now) {
  ++counters_.frames_in;
  for (DriveNode& n : nodes_) {
    if (inj_.silent[n.id()]) continue;  // a hung node hears nothing and says nothing
    n.on_frame(f, now, scratch_);
    collect(n.id(), scratch_, now);
  }
  if (power_ && !inj_.silent[power_->id()]) {
    power_->on_frame(f, now, scratch_);
    collect(power_->id(), scratch_, now);
  }
}

void DriveSet::tick(std::int64_t now) {
  for (DriveNode& n : nodes_) {
    if (inj_.silent[n.id()]) continue;
    n.on_tick(now, scratch_);
    collect(n.id(), scratch_, now);
  }
  if (power_ && !inj_.silent[power_->id()]) {
    power_->on_tick(now, scratch_);
    collect(power_->id(), scratch_, now);
  }
}

bool DriveSet::pop_due(std::int64_t now, Frame& out) {
  // Delayed TPDOs may sit behind immediate frames queued later: take the first due entry.
  for (auto it = queue_.begin(); it != queue_.end(); ++it) {
    if (it->due_ns <= now) {
      out = it->frame;
      queue_.erase(it);
      ++counters_.frames_out;
      return true;
    }
  }
  return false;
}

std::int64_t DriveSet::next_deadline_ns() const {
  std::int64_t t = INT64_MAX;
  for (const Pending& p : queue_) t = std::min(t, p.due_ns);
  // A silenced node's timers do not run (tick() skips it): its stale heartbeat deadline must
  // not count, or the socket loop would spin on a deadline that never moves.
  for (const DriveNode& n : nodes_)
    if (!inj_.silent[n.id()]) t = std::min(t, n.next_deadline_ns());
  if (power_ && !inj_.silent[power_->id()]) t = std::min(t, power_->next_deadline_ns());
  return t;
}

namespace {

bool parse_int(std::string_view s, long& v) {
  int base = 10;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    s.remove_prefix(2);
    base = 16;
  }
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, base);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size();
}

// A hexadecimal number, with or without 0x: EMCY codes are written as CiA 301 lists them.
bool parse_hex(std::string_view s, long& v) {
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) s.remove_prefix(2);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, 16);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size();
}

std::string power_source_status(const PowerSourceNode& p, bool silent) {
  namespace out = co::arc_out;
  const std::uint8_t o = p.outputs();
  std::string outs;
  if (o & out::kGas) outs += " gas";
  if (o & out::kArcOn) outs += " arc-on";
  if (o & out::kWireInch) outs += " wire-inch";
  const char* arc = p.established() ? "established" : "off";
  std::string injected;
  if (p.no_ignite()) injected += " no-ignite";
  if (p.fault_code() != 0) {
    char c[16];
    std::snprintf(c, sizeof c, " fault 0x%04X", p.fault_code());
    injected += c;
  }
  if (p.heartbeat_lost()) injected += " heartbeat-lost";
  if (silent) injected += " silent";
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "\npower-source %u nmt 0x%02X outputs 0x%02X (%s) wire-feed %d.%02d m/min arc %s "
                "current %d A inputs 0x%02X emcy 0x%04X injected %s",
                p.id(), static_cast<unsigned>(p.nmt()), o, outs.empty() ? "off" : outs.c_str() + 1,
                p.wire_feed() / 100, p.wire_feed() % 100, arc, p.current_a(), p.inputs(),
                p.last_emcy(), injected.empty() ? "none" : injected.c_str() + 1);
  return buf;
}

}  // namespace

std::string DriveSet::arc_command(const std::string& sub, const std::string& arg,
                                  std::int64_t now) {
  if (!power_) return "error: arc: no power source is emulated (--power-source NODE)";
  PowerSourceNode& p = *power_;
  if (sub == "no-ignite") {
    p.inject_no_ignite(now);
    return "ok arc no-ignite: it strikes no more until arc clear";
  }
  if (sub == "lose") {
    if (!p.lose_arc(now)) return "error: arc lose: no arc is burning";
    return "ok arc lost: it strikes again once the trigger is released and applied";
  }
  if (sub == "fault") {
    long c = 0;
    if (!parse_hex(arg, c) || c <= 0 || c > 0xFFFF)
      return "error: arc fault needs an EMCY code 0001..FFFF (hex)";
    p.inject_fault(static_cast<std::uint16_t>(c), now, scratch_);
    collect(p.id(), scratch_, now);
    char buf[48];
    std::snprintf(buf, sizeof buf, "ok arc fault 0x%04lX", c);
    return buf;
  }
  if (sub == "clear") {
    p.clear_injection(now, scratch_);
    collect(p.id(), scratch_, now);
    return "ok arc cleared";
  }
  return "error: unknown arc command '" + sub +
         "' (arc no-ignite | arc lose | arc fault CODE | arc clear)";
}

std::string DriveSet::command(std::string_view line, std::int64_t now) {
  std::istringstream in{std::string(line)};
  std::string verb, a, b;
  in >> verb >> a >> b;
  long n = 0, c = 0;
  auto node_arg = [&](const std::string& s) -> DriveNode* {
    return parse_int(s, n) && n >= 1 && n <= 127 ? node(static_cast<std::uint8_t>(n)) : nullptr;
  };
  // The power source can be silenced like a drive.
  auto is_power_source = [&](const std::string& s) {
    return power_ && parse_int(s, n) && n == power_->id();
  };
  if (verb == "arc") return arc_command(a, b, now);
  if (verb == "silence" || verb == "stop") {
    if (!node_arg(a) && !is_power_source(a)) return "error: silence needs an emulated node id";
    inj_.silent[n] = true;
    return "ok node " + a + " silent";
  }
  if (verb == "resume") {
    if (!node_arg(a) && !is_power_source(a)) return "error: resume needs an emulated node id";
    inj_.silent[n] = false;
    return "ok node " + a + " answering";
  }
  if (verb == "drop") {
    double p = -1.0;
    try {
      p = std::stod(a);
    } catch (...) {
    }
    if (!(p >= 0.0 && p <= 1.0)) return "error: drop needs a fraction in [0, 1]";
    inj_.drop_fraction = p;
    return "ok drop " + a;
  }
  if (verb == "delay") {
    double ms = -1.0;
    try {
      ms = std::stod(a);
    } catch (...) {
    }
    if (!(ms >= 0.0 && ms <= 10'000.0)) return "error: delay needs milliseconds in [0, 10000]";
    inj_.tpdo_delay_ns = arcsym::hal::ns_from_ms(ms);
    return "ok tpdo delay " + a + " ms";
  }
  if (verb == "fault") {
    DriveNode* d = node_arg(a);
    if (!d && is_power_source(a))
      return "error: node " + a + " is the power source: arc fault CODE";
    if (!d) return "error: fault needs an emulated node id";
    if (!parse_int(b, c) || c <= 0 || c > 0xFFFF) return "error: fault needs a code 0x0001..0xFFFF";
    d->raise_fault(static_cast<std::uint16_t>(c), now, scratch_);
    collect(d->id(), scratch_, now);
    return "ok node " + a + " fault " + b;
  }
  if (verb == "clear") {
    inj_ = InjectionState{};
    return "ok cleared";
  }
  if (verb == "status") {
    std::string s = "ok";
    for (const DriveNode& d : nodes_) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "\nnode %u nmt 0x%02X %s pos %d target %d emcy 0x%04X%s",
                    d.id(), static_cast<unsigned>(d.nmt()), co::to_string(d.state()), d.position(),
                    d.target(), d.last_emcy(), inj_.silent[d.id()] ? " silent" : "");
      s += buf;
    }
    if (power_) s += power_source_status(*power_, inj_.silent[power_->id()]);
    return s;
  }
  return "error: unknown command '" + verb +
         "' (silence N | resume N | drop P | delay MS | fault N CODE | clear | status | arc ...)";
}

}  // namespace puma_drives
