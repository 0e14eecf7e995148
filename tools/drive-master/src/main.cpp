// drive-master: bring up the drives over SocketCAN with arcsym_hal's CANopen master, stream a
// joint trajectory at a fixed cycle (clock_nanosleep, absolute deadlines), report the result.
//
//   drive-master --iface vcan0 (--trajectory trajectory.csv | --demo SECONDS)
//                [--nodes 1-6] [--cycle-ms 4] [--bitrate 1000000] [--bus auto|classical|vcan]
//                [--speedup F] [--max-seconds S] [--hold-ms 300] [--approach-speed 1.0]
//                [--heartbeat-ms 20] [--consumer-ms 60] [--master-heartbeat-ms MS]
//                [--drive-consumer-ms MS] [--after-fault-ms 200] [--max-late-cycles N] [--no-rt]
//
// Exit status: 0 success; 1 a drive faulted or was lost; 2 usage, configuration or bring-up
// failure; 3 final positions off by more than one count; 4 a SYNC deadline missed by more
// than --max-late-cycles cycles (when given).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <optional>
#include <string>
#include <vector>

#include "arcsym/hal/clock.hpp"
#include "arcsym/hal/socketcan/socketcan_drive_bus.hpp"
#include "arcsym/tools/cli_options.hpp"
#include "arcsym/tools/node_list.hpp"
#include "arcsym/tools/tool_realtime.hpp"
#include "trajectory.hpp"

namespace hal = arcsym::hal;
namespace co = arcsym::hal::canopen;

namespace {

/// drive-master's command line.
struct MasterOptions {
  std::string iface;      ///< the CAN interface
  std::string traj_path;  ///< --trajectory, or empty for --demo
  std::string bus = "auto";
  std::vector<std::uint8_t> nodes{1, 2, 3, 4, 5, 6};
  double demo_s = 0.0, cycle_ms = 4.0, speedup = 1.0, max_seconds = 0.0, hold_ms = 300.0;
  double approach_speed = 1.0, after_fault_ms = 200.0;
  std::uint32_t bitrate = 1'000'000;
  std::uint16_t heartbeat_ms = 20, consumer_ms = 60, master_hb_ms = 0, drive_consumer_ms = 0;
  int max_late_cycles = 0;
  bool no_rt = false;
};

/// Parses argv into o. nullopt: go on; otherwise the exit status (0 after --help, 2 after a
/// refusal or when neither a trajectory nor a demo is given, reported on stderr).
std::optional<int> parse_options(int argc, char** argv, MasterOptions& o) {
  CLI::App app{"drive-master: CANopen CiA 402 master streaming a joint trajectory to six drives"};
  app.add_option("--iface", o.iface, "CAN interface (e.g. vcan0)")->required();
  auto* topt = app.add_option("--trajectory", o.traj_path,
                              "CSV with header t,theta1..theta7,... (weldpath simulate)");
  app.add_option("--demo", o.demo_s,
                 "instead of a file: a smooth joint-space motion of this many seconds")
      ->excludes(topt);
  arcsym::tools::add_nodes_option(app, o.nodes, 6,
                                  "axes/node ids on the bus: list and ranges, e.g. 1-6 (default)");
  app.add_option("--cycle-ms", o.cycle_ms, "control cycle [ms]")->check(CLI::Range(0.05, 255.0));
  app.add_option("--bitrate", o.bitrate, "CAN bitrate for the bus-load check [bit/s]");
  app.add_option("--bus", o.bus, "auto | classical | vcan (auto: vcan* is vcan)")
      ->check(CLI::IsMember({"auto", "classical", "vcan"}));
  app.add_option("--speedup", o.speedup, "play the trajectory this many times faster")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-seconds", o.max_seconds,
                 "stream at most this much of the trajectory [s, trajectory time]");
  app.add_option("--hold-ms", o.hold_ms, "hold the final target this long before comparing");
  app.add_option("--approach-speed", o.approach_speed,
                 "peak joint speed of the move to the start [rad/s]")
      ->check(CLI::PositiveNumber);
  app.add_option("--heartbeat-ms", o.heartbeat_ms,
                 "producer heartbeat written to the drives (0x1017)");
  app.add_option("--consumer-ms", o.consumer_ms,
                 "heartbeat consumer time: loss after this much silence");
  app.add_option("--master-heartbeat-ms", o.master_hb_ms,
                 "the master's own heartbeat period on 0x77F (default: --heartbeat-ms)");
  app.add_option("--drive-consumer-ms", o.drive_consumer_ms,
                 "the drives' timeout for the master's heartbeat, 0x1016 (default: --consumer-ms)");
  app.add_option("--after-fault-ms", o.after_fault_ms,
                 "keep cycling (quick stop) this long after a fault");
  app.add_option("--max-late-cycles", o.max_late_cycles,
                 "fail if a cycle wakes later than this many periods (0: report only)");
  app.add_flag("--no-rt", o.no_rt, "do not try mlockall / SCHED_FIFO");
  if (const auto exit = arcsym::tools::parse_command_line(app, argc, argv, "drive-master"))
    return exit;
  if (o.traj_path.empty() && o.demo_s <= 0.0) {
    std::fprintf(stderr, "drive-master: give --trajectory FILE or --demo SECONDS\n");
    return 2;
  }
  return std::nullopt;
}

/// The master's configuration from the options: cycle, bitrate, bus kind, heartbeats, axes.
co::MasterConfig master_config(const MasterOptions& o) {
  co::MasterConfig cfg;
  cfg.cycle_ns = hal::ns_from_ms(o.cycle_ms);
  cfg.bitrate_bps = o.bitrate;
  cfg.bus_kind = (o.bus == "vcan" || (o.bus == "auto" && o.iface.rfind("vcan", 0) == 0))
                     ? hal::BusKind::Vcan
                     : hal::BusKind::Classical;
  cfg.producer_heartbeat_ms = o.heartbeat_ms;
  cfg.consumer_heartbeat_ms = o.consumer_ms;
  cfg.master_heartbeat_ms = o.master_hb_ms != 0 ? o.master_hb_ms : o.heartbeat_ms;
  cfg.drive_consumer_heartbeat_ms = o.drive_consumer_ms != 0 ? o.drive_consumer_ms : o.consumer_ms;
  cfg.axis_mask = arcsym::tools::axis_mask(o.nodes);
  return cfg;
}

/// Opens bus_io on o.iface with cfg, prints the bus-load report and validates the master's
/// configuration. False, with the reason on stderr, when either fails.
bool open_bus(hal::socketcan::SocketCanDriveBus& bus_io, const MasterOptions& o,
              const co::MasterConfig& cfg) {
  const auto os = bus_io.open(o.iface.c_str(), cfg);
  if (os != hal::socketcan::OpenStatus::Ok) {
    std::fprintf(stderr, "drive-master: %s: %s (%s)\n", o.iface.c_str(),
                 hal::socketcan::to_string(os), std::strerror(bus_io.transport().last_errno()));
    return false;
  }
  co::CanopenMaster& m = bus_io.master();
  char text[400];
  hal::format_bus_load(m.bus_load_config(), m.bus_load(), text, sizeof text);
  std::printf("drive-master: %s\n", text);
  if (const hal::BusStatus v = m.validate(); v != hal::BusStatus::Ok) {
    std::fprintf(stderr, "drive-master: %s: %s\n", hal::to_string(v), m.failure());
    return false;
  }
  return true;
}

/// Brings the drives up to Operation Enabled (CSP) and prints each one's identity; t_up is when
/// bring-up began. False, with the reason on stderr and the faults on stdout, when it fails.
bool bring_up(co::CanopenMaster& m, const co::MasterConfig& cfg, std::int64_t t_up) {
  const hal::BusStatus up = m.bring_up();
  if (up != hal::BusStatus::Ok) {
    std::fprintf(stderr, "drive-master: bring-up failed: %s: %s\n", hal::to_string(up),
                 m.failure());
    hal::FaultEvent e{};
    while (m.next_fault(e))
      std::printf("fault node %u %s detail 0x%08X\n", e.node, hal::to_string(e.kind), e.detail);
    return false;
  }
  std::printf("drive-master: bring-up ok in %.1f ms: all drives Operation Enabled (CSP)\n",
              (hal::monotonic_now_ns() - t_up) / 1e6);
  for (std::size_t i = 0; i < hal::kAxes; ++i) {
    if (!((cfg.axis_mask >> i) & 1u)) continue;
    const co::DriveIdentity& id = m.identity(i);
    std::printf(
        "drive-master: node %u: \"%s\"%s vendor 0x%08X product 0x%08X revision 0x%08X serial %u\n",
        cfg.node_ids[i], id.name, id.name_truncated ? " (truncated)" : "", id.vendor_id,
        id.product_code, id.revision, id.serial);
  }
  return true;
}

/// The targets of every cycle, printed as a line: the approach from start to the trajectory's
/// first sample, the trajectory resampled at dt * o.speedup (the demo motion from start when no
/// file was given), and the hold at its last sample. Reads tr (filled here for the demo).
std::vector<hal::JointVector> plan_cycles(const MasterOptions& o, const hal::JointVector& start,
                                          double dt, drive_master::Trajectory& tr) {
  if (o.traj_path.empty()) tr = drive_master::demo(start, o.demo_s, 0.3);
  std::vector<hal::JointVector> path = drive_master::resample(tr, dt * o.speedup, o.max_seconds);
  // Axes not on this bus stay where they are reported (zero).
  const std::vector<hal::JointVector> lead =
      drive_master::approach(start, path.front(), o.approach_speed, dt, 0.1);
  std::vector<hal::JointVector> plan = lead;
  plan.insert(plan.end(), path.begin(), path.end());
  const std::size_t hold = static_cast<std::size_t>(std::ceil(o.hold_ms * 1e-3 / dt));
  plan.insert(plan.end(), hold, path.back());
  std::printf(
      "drive-master: streaming %zu cycles: approach %zu, trajectory %zu (x%.2f), hold %zu\n",
      plan.size(), lead.size(), path.size(), o.speedup, hold);
  std::fflush(stdout);
  return plan;
}

/// What the streamed cycles gave: the cycles' timing, whether a drive faulted, the last command
/// and the last feedback.
struct StreamResult {
  hal::CycleFeedback fb{};
  std::int64_t late_max = 0, late_sum = 0, work_max = 0;
  std::uint64_t late_over_cycle = 0, skipped = 0, cycles = 0, late_over_tenth = 0;
  std::uint64_t late_max_cycle = 0;
  std::vector<std::int64_t> lateness;  ///< per cycle, for percentiles; reserved before the loop
  bool faulted = false;
  hal::JointVector last_cmd{};
};

/// Streams plan to the drives, one target per cycle on absolute deadlines (clock_nanosleep
/// TIMER_ABSTIME); after a fault it keeps cycling (the master sends quick stop) for
/// o.after_fault_ms. Lateness = wake-up minus deadline; work = wake-up to the SYNC written (what
/// the master itself costs per cycle). Fills r (r.last_cmd starts at start). False, with the
/// reason on stderr, on a transport error.
bool stream(co::CanopenMaster& m, const co::MasterConfig& cfg, const MasterOptions& o,
            const std::vector<hal::JointVector>& plan, const hal::JointVector& start, double dt,
            StreamResult& r) {
  std::int64_t next = hal::monotonic_now_ns() + cfg.cycle_ns;
  r.lateness.reserve(plan.size() + static_cast<std::size_t>(o.after_fault_ms * 1e-3 / dt) + 16);
  std::int64_t fault_deadline = 0;
  r.last_cmd = start;
  for (std::size_t k = 0; r.faulted || k < plan.size(); ++k) {
    hal::sleep_until_monotonic_ns(next);
    const std::int64_t woke = hal::monotonic_now_ns();
    const std::int64_t late = woke - next;
    if (late > r.late_max) {
      r.late_max = late;
      r.late_max_cycle = r.cycles;
    }
    if (late * 10 > cfg.cycle_ns) ++r.late_over_tenth;
    r.late_sum += late;
    if (r.lateness.size() < r.lateness.capacity()) r.lateness.push_back(late);
    if (late > cfg.cycle_ns) {
      // A stall longer than a period: re-anchor instead of bursting SYNCs to catch up, and keep
      // streaming the next sample, so the drives see a slower but smooth motion, never a jump.
      ++r.late_over_cycle;
      const std::int64_t missed = late / cfg.cycle_ns;
      r.skipped += static_cast<std::uint64_t>(missed);
      next += missed * cfg.cycle_ns;
    }
    next += cfg.cycle_ns;
    const std::size_t idx = std::min(k, plan.size() - 1);
    r.last_cmd = plan[idx];
    const hal::BusStatus s = m.cycle(plan[idx], r.fb);
    r.work_max = std::max(r.work_max, hal::monotonic_now_ns() - woke);
    ++r.cycles;
    if (s == hal::BusStatus::TransportError) {
      std::fprintf(stderr, "drive-master: transport error on %s\n", o.iface.c_str());
      return false;
    }
    if (s == hal::BusStatus::Fault && !r.faulted) {
      r.faulted = true;
      fault_deadline = hal::monotonic_now_ns() + hal::ns_from_ms(o.after_fault_ms);
      std::printf("drive-master: fault at cycle %llu (%.3f s); quick stop\n",
                  static_cast<unsigned long long>(r.cycles), r.cycles * dt);
    }
    // After a fault keep cycling (the master sends quick stop) until the after-fault time ends.
    if (r.faulted && hal::monotonic_now_ns() > fault_deadline) break;
  }
  return true;
}

/// The cycles' timing: the result line and the lateness percentiles (r.lateness sorted here).
void print_timing(StreamResult& r) {
  std::printf(
      "result: cycles %llu late_max_us %.1f (cycle %llu) late_mean_us %.1f late_over_tenth %llu "
      "late_over_one_cycle %llu skipped_deadlines %llu work_max_us %.1f\n",
      static_cast<unsigned long long>(r.cycles), r.late_max / 1e3,
      static_cast<unsigned long long>(r.late_max_cycle),
      r.cycles ? r.late_sum / 1e3 / static_cast<double>(r.cycles) : 0.0,
      static_cast<unsigned long long>(r.late_over_tenth),
      static_cast<unsigned long long>(r.late_over_cycle),
      static_cast<unsigned long long>(r.skipped), r.work_max / 1e3);
  std::vector<std::int64_t>& lateness = r.lateness;
  std::sort(lateness.begin(), lateness.end());
  auto pct = [&](double p) {
    if (lateness.empty()) return 0.0;
    const auto i = static_cast<std::size_t>(p * static_cast<double>(lateness.size() - 1));
    return static_cast<double>(lateness[i]) / 1e3;
  };
  std::printf("lateness: p50_us %.1f p90_us %.1f p99_us %.1f max_us %.1f\n", pct(0.5), pct(0.9),
              pct(0.99), r.late_max / 1e3);
}

/// One line per axis on the bus: commanded and actual position in counts, statusword, state.
/// True when a run without a fault ended more than one count off on some axis.
bool print_axes(const co::MasterConfig& cfg, const StreamResult& r) {
  bool mismatch = false;
  for (std::size_t i = 0; i < hal::kAxes; ++i) {
    if (!((cfg.axis_mask >> i) & 1u)) continue;
    const hal::AxisFeedback& a = r.fb.axes[i];
    const std::int32_t cmd = hal::joint_to_counts(cfg.joints[i], r.last_cmd[i]).counts;
    const long diff = static_cast<long>(a.position_counts) - cmd;
    if (!r.faulted && std::labs(diff) > 1) mismatch = true;
    std::printf("axis %zu node %u commanded %d actual %d diff %ld statusword 0x%04X state %s%s\n",
                i + 1, cfg.node_ids[i], cmd, a.position_counts, diff, a.statusword,
                co::to_string(a.state), a.lost ? " LOST" : "");
  }
  return mismatch;
}

/// The master's faults (times from t_up, the start of bring-up) and its bus counters.
void print_faults_and_counters(co::CanopenMaster& m, std::int64_t t_up) {
  hal::FaultEvent e{};
  while (m.next_fault(e)) {
    if (e.kind == hal::FaultKind::Emcy)
      std::printf("fault node %u emcy code 0x%04X register 0x%02X at %.3f s\n", e.node, e.emcy_code,
                  e.error_register, (e.time_ns - t_up) / 1e9);
    else
      std::printf("fault node %u %s detail %u at %.3f s\n", e.node, hal::to_string(e.kind),
                  e.detail, (e.time_ns - t_up) / 1e9);
  }
  const hal::BusCounters c = m.counters();
  std::printf(
      "counters: sent %llu unsent %llu received %llu rx_dropped %llu rx_ignored %llu "
      "drain_limit_hits %llu tpdo_missing %llu heartbeat_losses %llu emcy %llu error_frames %llu\n",
      (unsigned long long)c.frames_sent, (unsigned long long)c.frames_unsent,
      (unsigned long long)c.frames_received, (unsigned long long)c.rx_dropped,
      (unsigned long long)c.rx_ignored, (unsigned long long)c.rx_drain_limit_hits,
      (unsigned long long)c.tpdo_missing, (unsigned long long)c.heartbeat_losses,
      (unsigned long long)c.emcy_received, (unsigned long long)c.error_frames);
}

/// The exit status of a streamed run (see the top of this file), with its line on stdout.
int verdict(const MasterOptions& o, const co::MasterConfig& cfg, const StreamResult& r,
            bool mismatch) {
  if (r.faulted) return 1;
  if (mismatch) {
    std::printf(
        "drive-master: final positions differ from the commanded ones by more than one count\n");
    return 3;
  }
  if (o.max_late_cycles > 0 &&
      r.late_max > static_cast<std::int64_t>(o.max_late_cycles) * cfg.cycle_ns) {
    std::printf("drive-master: a SYNC deadline was missed by more than %d cycle(s)\n",
                o.max_late_cycles);
    return 4;
  }
  std::printf("drive-master: ok\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  MasterOptions o;
  if (const auto exit = parse_options(argc, argv, o)) return *exit;
  const co::MasterConfig cfg = master_config(o);
  const double dt = static_cast<double>(cfg.cycle_ns) * 1e-9;

  // Everything that allocates happens here, before the cycle starts.
  drive_master::Trajectory tr;
  try {
    tr = o.traj_path.empty() ? drive_master::Trajectory{}
                             : drive_master::read_csv(o.traj_path, o.max_seconds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drive-master: %s\n", e.what());
    return 2;
  }
  static hal::socketcan::SocketCanDriveBus bus_io;  // static: large, lives for the program
  if (!open_bus(bus_io, o, cfg)) return 2;
  co::CanopenMaster& m = bus_io.master();
  if (!o.no_rt) arcsym::tools::request_realtime("drive-master", 80);

  const std::int64_t t_up = hal::monotonic_now_ns();
  if (!bring_up(m, cfg, t_up)) return 2;
  hal::JointVector start{};
  for (std::size_t i = 0; i < hal::kAxes; ++i) start[i] = m.feedback().axes[i].position_rad;
  const std::vector<hal::JointVector> plan = plan_cycles(o, start, dt, tr);

  StreamResult r;
  if (!stream(m, cfg, o, plan, start, dt, r)) return 2;
  print_timing(r);
  const bool mismatch = print_axes(cfg, r);
  print_faults_and_counters(m, t_up);
  if (!r.faulted) m.disable();  // power stages off; a faulted run leaves the quick stop in place
  return verdict(o, cfg, r, mismatch);
}
