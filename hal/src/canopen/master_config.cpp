#include "arcsym/hal/canopen/master_config.hpp"

#include <bit>
#include <cstdio>

#include "arcsym/hal/canopen/bring_up.hpp"
#include "arcsym/hal/canopen/pdo.hpp"
#include "arcsym/hal/canopen/power_source.hpp"

namespace arcsym::hal::canopen {
namespace {

bool has_bit(std::uint8_t mask, std::size_t i) {
  return (mask >> i) & 1u;
}

}  // namespace

bool check_master_config(const MasterConfig& cfg, char* why, std::size_t cap) {
  auto bad = [&](const char* what) {
    std::snprintf(why, cap, "configuration: %s", what);
    return false;
  };
  std::uint8_t v = 0;
  std::int8_t e = 0;
  if (cfg.cycle_ns <= 0 || !interpolation_period(cfg.cycle_ns, v, e))
    return bad("cycle period not representable in 0x60C2 (1..255 x 1 ms/100 us/10 us/1 us)");
  if ((cfg.axis_mask & 0x3F) == 0) return bad("no axis selected");
  for (std::size_t i = 0; i < kAxes; ++i) {
    if (!has_bit(cfg.axis_mask, i)) continue;
    if (!valid_node_id(cfg.node_ids[i])) return bad("node id outside 1..127");
    if (!valid(cfg.joints[i])) return bad("invalid joint encoder configuration");
    for (std::size_t j = 0; j < i; ++j)
      if (has_bit(cfg.axis_mask, j) && cfg.node_ids[j] == cfg.node_ids[i])
        return bad("two axes share a node id");
    if (cfg.master_heartbeat_ms > 0 && cfg.node_ids[i] == cfg.master_node_id)
      return bad("a drive has the master's node id");
    if (cfg.power_source_node != 0 && cfg.node_ids[i] == cfg.power_source_node)
      return bad("the power source has a drive's node id");
    Cia402Pdos p;
    const char* reason = "";
    if (!cia402_pdos(cfg.drives[i], p, reason)) {
      std::snprintf(why, cap, "configuration: axis %zu (node %u): %s", i + 1, cfg.node_ids[i],
                    reason);
      return false;
    }
  }
  if (cfg.power_source_node != 0 && !valid_node_id(cfg.power_source_node))
    return bad("power source node id outside 1..127");
  if (cfg.power_source_node != 0 && cfg.master_heartbeat_ms > 0 &&
      cfg.power_source_node == cfg.master_node_id)
    return bad("the power source has the master's node id");
  if (cfg.producer_heartbeat_ms == 0 || cfg.consumer_heartbeat_ms <= cfg.producer_heartbeat_ms)
    return bad("consumer heartbeat time must exceed a non-zero producer time");
  if (cfg.master_heartbeat_ms > 0) {
    if (!valid_node_id(cfg.master_node_id)) return bad("master node id outside 1..127");
    if (cfg.drive_consumer_heartbeat_ms <= cfg.master_heartbeat_ms)
      return bad("the drives' consumer time must exceed the master's heartbeat period");
  }
  if (cfg.sdo_attempts == 0 || cfg.sdo_timeout_ns <= 0 || cfg.bring_up_poll_ns <= 0 ||
      cfg.max_rx_per_call == 0)
    return bad("SDO timeout, attempts, poll period and drain bound must be positive");
  return true;
}

std::size_t master_traffic(const MasterConfig& cfg, std::span<FrameClass> out) {
  std::uint8_t rpdo_bytes = 0, tpdo_bytes = 0;
  for (std::size_t i = 0; i < kAxes; ++i) {
    if (!has_bit(cfg.axis_mask, i)) continue;
    Cia402Pdos p;
    const char* why = "";
    cia402_pdos(cfg.drives[i], p, why);  // a bad mapping is check_master_config's to report
    if (p.rpdo.bytes > rpdo_bytes) rpdo_bytes = p.rpdo.bytes;
    if (p.tpdo.bytes > tpdo_bytes) tpdo_bytes = p.tpdo.bytes;
  }
  const auto axes =
      static_cast<std::uint16_t>(std::popcount(static_cast<unsigned>(cfg.axis_mask & 0x3F)));
  const std::int64_t drive_hb = std::int64_t{cfg.producer_heartbeat_ms} * 1'000'000;
  const std::int64_t master_hb = std::int64_t{cfg.master_heartbeat_ms} * 1'000'000;
  std::size_t n = 0;
  auto add = [&](const FrameClass& c) {
    if (n < out.size()) out[n++] = c;
  };
  add({"RPDO1", axes, rpdo_bytes, false, 0});
  add({"SYNC", 1, 0, false, 0});
  add({"TPDO1", axes, tpdo_bytes, false, 0});
  // A heartbeat that is off (period 0) is no traffic, not cyclic traffic.
  if (drive_hb > 0) add({"heartbeat", axes, 1, false, drive_hb});
  if (master_hb > 0) add({"master heartbeat", 1, 1, false, master_hb});
  if (cfg.power_source_node != 0) {
    add({"power source RPDO1", 1, kPowerSourcePdoBytes, false, 0});
    add({"power source TPDO1", 1, kPowerSourcePdoBytes, false, 0});
    if (drive_hb > 0) add({"power source heartbeat", 1, 1, false, drive_hb});
  }
  return n;
}

BusLoadConfig bus_load_config(const MasterConfig& cfg) {
  BusLoadConfig b;
  b.bitrate_bps = cfg.bitrate_bps;
  b.cycle_ns = cfg.cycle_ns;
  b.kind = cfg.bus_kind;
  return b;
}

}  // namespace arcsym::hal::canopen
