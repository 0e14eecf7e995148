// The six (or fewer) drives of the emulated arm, optionally the welding power source beside
// them, plus the fault-injection switches that sit between them and the bus: a node that stops
// answering, a fraction of outgoing frames dropped, TPDOs delayed, a fault raised on a node, and
// the arc's own failures (no ignition, a lost arc, a fault of the source). Pure logic like
// DriveNode: the socket loop and the unit tests drive it with frames and time.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "arcsym/cell/cell.hpp"
#include "arcsym/hal/joint_encoder.hpp"
#include "puma_drives/drive_node.hpp"
#include "puma_drives/power_source_node.hpp"

namespace puma_drives {

struct EmulatorConfig {
  std::array<std::uint8_t, 6> node_ids = {1, 2, 3, 4, 5, 6};  // axis i's node id
  std::vector<std::uint8_t> nodes = {1, 2, 3, 4, 5, 6};       // the node ids emulated
  std::array<double, 6> initial_rad{};
  std::array<arcsym::hal::JointEncoder, 6> encoders = arcsym::hal::puma560_encoders();
  // Joint-side limits, converted to counts per axis with the encoders above.
  std::array<double, 6> max_velocity_rad_s = {3.0, 3.0, 3.0, 5.0, 5.0, 5.0};
  std::array<double, 6> max_acceleration_rad_s2 = {15.0, 15.0, 15.0, 30.0, 30.0, 30.0};
  std::array<double, 6> position_limit_rad = {6.5, 6.5, 6.5, 6.5, 6.5, 6.5};  // +-
  // Per axis, the drive as it leaves the factory, from the same description the master's
  // MasterConfig::drives holds: the initial PDO mappings (which bring-up then rewrites), the
  // quick-stop option 0x605A, and when non-zero the position limits (instead of
  // position_limit_rad), the following-error window and the identity the drive reports.
  std::array<arcsym::hal::canopen::DriveSetup, 6> drives{};
  // The welding power source (node_id 0: none).
  PowerSourceConfig power_source{};
  std::uint64_t seed = 1;
};

// Why the configured power source cannot be emulated ("" when it can, or when there is none):
// a node id outside 1..127, one of the cell's drives' node ids, or an ignition delay above
// kMaxIgnitionMs.
std::string power_source_problem(const EmulatorConfig& cfg);

// The drives a cell describes: node ids, encoders, speed limits, drive setup (PDO layout,
// position limits, quick stop, identity), resting at the cell's home pose.
void apply_cell(const arcsym::cell::Cell& cell, EmulatorConfig& cfg);

// Per-axis limits in counts from the joint-side configuration.
AxisLimits axis_limits(const EmulatorConfig& cfg, std::size_t axis);

struct InjectionState {
  std::array<bool, 128> silent{};
  double drop_fraction = 0.0;
  std::int64_t tpdo_delay_ns = 0;
};

struct SetCounters {
  std::uint64_t frames_in = 0;
  std::uint64_t frames_out = 0;
  std::uint64_t dropped_injected = 0;
  std::uint64_t delayed = 0;
};

class DriveSet {
 public:
  // A power source with a power_source_problem() is not emulated.
  explicit DriveSet(const EmulatorConfig& cfg);

  void power_on(std::int64_t now_ns);
  void on_frame(const Frame& f, std::int64_t now_ns);
  void tick(std::int64_t now_ns);
  // Next frame whose time has come, in order; false when none.
  bool pop_due(std::int64_t now_ns, Frame& out);
  // When the caller must call tick()/pop_due() next.
  std::int64_t next_deadline_ns() const;

  // Control commands (control socket, --at, tests). Returns "ok ..." or "error: ...".
  //   silence N | resume N | drop P | delay MS | fault N CODE | clear | status
  //   arc no-ignite | arc lose | arc fault CODE | arc clear   (the power source; CODE in hex)
  // silence / resume take the power source's node id too; clear resets the bus-level switches
  // (silence, drop, delay), arc clear the arc's.
  std::string command(std::string_view line, std::int64_t now_ns);

  DriveNode* node(std::uint8_t id);
  const std::vector<DriveNode>& nodes() const { return nodes_; }
  PowerSourceNode* power_source() { return power_ ? &*power_ : nullptr; }
  const PowerSourceNode* power_source() const { return power_ ? &*power_ : nullptr; }
  const InjectionState& injection() const { return inj_; }
  const SetCounters& counters() const { return counters_; }

 private:
  struct Pending {
    std::int64_t due_ns;
    Frame frame;
  };
  void collect(std::uint8_t id, std::vector<Frame>& produced, std::int64_t now_ns);
  bool drop_roll();
  std::string arc_command(const std::string& sub, const std::string& arg, std::int64_t now_ns);

  std::vector<DriveNode> nodes_;
  std::optional<PowerSourceNode> power_;
  InjectionState inj_{};
  std::deque<Pending> queue_;  // due times are non-decreasing except for delayed TPDOs
  std::vector<Frame> scratch_;
  std::uint64_t rng_;
  SetCounters counters_{};
};

}  // namespace puma_drives
