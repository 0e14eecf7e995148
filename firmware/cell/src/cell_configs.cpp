#include "arcsym/cell/cell_configs.hpp"

#include <algorithm>

#include "arcsym/hal/clock.hpp"

namespace arcsym::cell {

CountLimits joint_limit_counts(const hal::JointEncoder& e, double lo_rad, double hi_rad) {
  const hal::CountResult lo = hal::joint_to_counts(e, lo_rad);
  const hal::CountResult hi = hal::joint_to_counts(e, hi_rad);
  CountLimits out;
  out.min_counts = std::min(lo.counts, hi.counts);
  out.max_counts = std::max(lo.counts, hi.counts);
  out.in_range = lo.in_range && hi.in_range;
  return out;
}

void apply_cell(const Cell& cell, ControllerConfig& c) {
  c.model = cell.model;
  c.allowable_deviation = half_ranges(cell.model.limits);
  c.theta_bar = cell.model.theta_R;
}

ControllerSettings controller_settings(const ControllerConfig& c) {
  ControllerSettings s;
  s.strategy = c.strategy;
  s.theta_bar_given = true;
  s.theta_bar = c.theta_bar;
  s.allowable_deviation = c.allowable_deviation;
  s.k_null = c.k_null;
  s.feedback_gain = c.feedback_gain;
  s.dt = c.dt;
  s.pivot_floor = c.pivot_floor;
  s.min_rcond = c.min_rcond;
  return s;
}

namespace {

ControllerConfig controller_config(const Cell& cell, const ControllerSettings& s) {
  ControllerConfig c;
  apply_cell(cell, c);
  c.strategy = s.strategy;
  if (s.theta_bar_given) c.theta_bar = s.theta_bar;
  for (int i = 0; i < kRobotJoints; ++i)
    if (s.allowable_deviation(i) > 0.0) c.allowable_deviation(i) = s.allowable_deviation(i);
  c.k_null = s.k_null;
  c.feedback_gain = s.feedback_gain;
  c.dt = s.dt;
  c.pivot_floor = s.pivot_floor;
  c.min_rcond = s.min_rcond;
  return c;
}

hal::canopen::MasterConfig master_config(const Cell& cell, std::int64_t cycle_ns,
                                         const BusSettings& b) {
  hal::canopen::MasterConfig m;
  for (std::size_t i = 0; i < kRobotJoints; ++i) {
    m.joints[i] = cell.drives[i].encoder;
    m.node_ids[i] = cell.drives[i].node_id;
    m.drives[i] = cell.drives[i].setup;  // PDO layout, drive-side limits, quick stop, identity
  }
  m.cycle_ns = cycle_ns;
  m.producer_heartbeat_ms = b.timing.heartbeat_ms;
  m.consumer_heartbeat_ms = b.timing.heartbeat_timeout_ms;
  // The drives watch the master's heartbeat with the same period and timeout.
  m.master_heartbeat_ms = b.timing.heartbeat_ms;
  m.drive_consumer_heartbeat_ms = b.timing.heartbeat_timeout_ms;
  m.bitrate_bps = b.timing.bitrate;
  m.power_source_node = b.power_source_node;
  m.bus_kind = b.kind;
  return m;
}

hal::sim::SimConfig sim_config(const Cell& cell, std::int64_t cycle_ns, const BusSettings& b) {
  hal::sim::SimConfig sc;
  for (std::size_t i = 0; i < kRobotJoints; ++i) {
    const int j = static_cast<int>(i);
    sc.joints[i] = cell.drives[i].encoder;
    sc.node_ids[i] = cell.drives[i].node_id;
    sc.initial_rad[i] = cell.home(j);
    sc.max_velocity_rad_s[i] = cell.drives[i].max_velocity;
  }
  sc.cycle_ns = cycle_ns;
  sc.consumer_heartbeat_ms = b.timing.heartbeat_timeout_ms;
  sc.power_source = b.power_source_node != 0;
  return sc;
}

}  // namespace

CellConfigs derive_configs(const Cell& cell, const ControllerSettings& controller,
                           const BusSettings& bus) {
  const std::int64_t cycle_ns = hal::ns_from_seconds(controller.dt);
  return {controller_config(cell, controller), master_config(cell, cycle_ns, bus),
          sim_config(cell, cycle_ns, bus)};
}

}  // namespace arcsym::cell
