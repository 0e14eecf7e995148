#include "arcsym/firmware/weldctl_app.hpp"

#include <arpa/inet.h>

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <memory>
#include <numbers>
#include <thread>

#include <linux/can/error.h>

#include "arcsym/firmware/cycle_loop.hpp"
#include "arcsym/firmware/intake_server.hpp"
#include "arcsym/firmware/realtime_setup.hpp"
#include "arcsym/hal/bus_load.hpp"
#include "arcsym/hal/sim/sim_drive_bus.hpp"
#include "arcsym/hal/socketcan/socketcan_drive_bus.hpp"
#include "arcsym/initial_configuration.hpp"
#include "arcsym/pipe_bride.hpp"

namespace arcsym::firmware {

namespace {

hal::canopen::MasterConfig master_config(const WeldctlConfig& c) {
  hal::canopen::MasterConfig m;
  m.joints = c.bus.encoders;
  m.node_ids = c.bus.node_ids;
  m.drives = c.bus.drives;  // the cell's PDO layout, drive-side limits, quick stop, identity
  m.cycle_ns = static_cast<std::int64_t>(c.controller.dt * 1e9 + 0.5);
  m.producer_heartbeat_ms = c.bus.heartbeat_ms;
  m.consumer_heartbeat_ms = c.bus.heartbeat_timeout_ms;
  // The drives watch the master's heartbeat with the same period and timeout.
  m.master_heartbeat_ms = c.bus.heartbeat_ms;
  m.drive_consumer_heartbeat_ms = c.bus.heartbeat_timeout_ms;
  m.bitrate_bps = c.bus.bitrate;
  m.bus_kind = c.bus.interface.rfind("vcan", 0) == 0 ? hal::BusKind::Vcan : hal::BusKind::Classical;
  return m;
}

/// Prints the bus-load report; false when the configuration must be refused.
bool check_bus_load(const WeldctlConfig& c) {
  if (c.bus.interface == "sim") {
    std::printf("weldctl: bus: in-process simulated drives (no CAN, no bus load)\n");
    return true;
  }
  // The master's own traffic model: the cell's PDO lengths, SYNC, every heartbeat.
  const hal::canopen::MasterConfig m = master_config(c);
  const hal::BusLoadConfig lc = hal::canopen::bus_load_config(m);
  hal::FrameClass classes[8];
  const std::size_t n = hal::canopen::master_traffic(m, classes);
  const hal::BusLoad load = hal::compute_bus_load(lc, std::span<const hal::FrameClass>(classes, n));
  char text[512];
  hal::format_bus_load(lc, load, text, sizeof text);
  std::printf("weldctl: bus %s: %s\n", c.bus.interface.c_str(), text);
  return load.acceptable;
}

/// " (the CAN transport failed)" or " (CAN error frame: bus-off, class 0x...)" for a bus
/// error's code (the CAN error class; 0: the transport itself).
void describe_bus_error(char* out, std::size_t size, std::uint32_t error_class) {
  if (error_class == 0)
    std::snprintf(out, size, " (the CAN transport failed)");
  else
    std::snprintf(out, size, " (CAN error frame%s, class 0x%03x)",
                  (error_class & CAN_ERR_BUSOFF) ? ": bus-off" : "", error_class);
}

void print_log(const LogRecord& r, double dt) {
  const double t = static_cast<double>(r.cycle) * dt;
  switch (r.kind) {
    case LogKind::state_change:
      std::fprintf(stderr, "weldctl: [%9.3f s] state %s -> %s\n", t,
                   to_string(static_cast<ControllerState>(r.a)),
                   to_string(static_cast<ControllerState>(r.b)));
      break;
    case LogKind::stop: {
      const auto why = static_cast<StopReason>(r.a);
      char detail[80] = "";
      if (why == StopReason::bus_error)
        describe_bus_error(detail, sizeof detail, r.code);
      else if (r.b != 0xFF && r.b != 0)
        std::snprintf(detail, sizeof detail, " (node %u, code 0x%04x)", r.b, r.code);
      std::fprintf(stderr, "weldctl: [%9.3f s] stop: %s%s%s\n", t, to_string(why), detail,
                   r.phase == RunPhase::approach ? " during the approach" : "");
      break;
    }
    case LogKind::drive_fault:
      std::fprintf(stderr, "weldctl: [%9.3f s] drive fault: node %u code 0x%04x\n", t, r.a, r.code);
      break;
    case LogKind::path_started:
      std::fprintf(stderr, "weldctl: [%9.3f s] path started (%u samples%s)\n", t, r.code,
                   r.code ? "" : ", streamed");
      break;
    case LogKind::path_done:
      std::fprintf(stderr, "weldctl: [%9.3f s] path complete: %u samples, max tip error %.3g m\n",
                   t, r.code, r.value);
      break;
    case LogKind::command_refused:
      std::fprintf(stderr, "weldctl: [%9.3f s] command %u refused in state %s\n", t, r.a,
                   to_string(static_cast<ControllerState>(r.b)));
      break;
  }
}

void write_trace(FILE* f, const TraceRecord& r, double dt) {
  // Columns 2-8 as in weldpath's trajectory.csv; %.17g carries every bit of a double.
  std::fprintf(f, "%.6f", static_cast<double>(r.cycle) * dt);
  for (double v : r.theta) std::fprintf(f, ",%.17g", v);
  std::fprintf(f, ",%.17g", r.virtual_joint);
  for (double v : r.actual) std::fprintf(f, ",%.17g", v);
  std::fprintf(f, ",%u,%s\n", r.path_index, to_string(r.state));
}

/// Bench feeder: streams pipe-bride samples into the ring for as long as the run lasts. The
/// path speeds up from rest over one second (a cosine ramp of the path parameter's rate), as a
/// real weld does, so the first cycles respect the acceleration limits.
void feed_pipe_bride(WeldPathRing& ring, const WeldctlConfig& cfg, const std::atomic<bool>& stop) {
  const PipeBride p;
  const double dt = cfg.controller.dt, ramp_s = 1.0;
  std::uint32_t k = 0;
  double tau = 0.0;
  while (!stop.load(std::memory_order_relaxed)) {
    int pushed = 0;
    while (ring.free_slots() > 0 && pushed < 1024) {
      const double t = k * dt;
      const double speed = t >= ramp_s ? 1.0 : 0.5 - 0.5 * std::cos(std::numbers::pi * t / ramp_s);
      PathSample s = pipe_bride_sample(p, tau);
      s.twist *= speed;
      if (!ring.push({to_base_frame(cfg.placement, s), k, false})) break;
      tau += speed * dt;
      ++k;
      ++pushed;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

/// The configuration at the pipe-bride's first sample at the configured placement, solved from
/// the configured home pose (virtual joint 0); false when it is unreachable.
bool pipe_bride_start(const WeldctlConfig& cfg, Vec7& out) {
  const Controller core = make_controller(cfg.controller);
  Vec7 seed;
  seed << cfg.home, 0.0;
  const IkResult ik = solve_initial_configuration(
      core, to_base_frame(cfg.placement, pipe_bride_sample(PipeBride{}, 0.0)).pose, seed);
  out = ik.theta;
  return ik.converged;
}

/// A failure before the cycle runs: the message on stderr as ever and, in self-test mode, the
/// verdict line the health check records. Returns `status`.
__attribute__((format(printf, 3, 4))) int fail_start(const AppOptions& o, int status,
                                                     const char* fmt, ...) {
  char text[320];
  std::va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  std::fprintf(stderr, "weldctl: %s\n", text);
  if (o.self_test_s > 0.0) print_self_test_failure(text);
  return status;
}

/// 127.0.0.0/8: only this machine reaches it.
bool is_loopback(const std::string& address) {
  in_addr a{};
  return ::inet_pton(AF_INET, address.c_str(), &a) == 1 && (ntohl(a.s_addr) >> 24) == 127;
}

constexpr std::uint32_t kSelfTestStartToken = 1;
constexpr std::uint32_t kSelfTestStopToken = 2;

/// What the self-test's watcher saw. Written by the watcher thread, read after it is joined.
struct SelfTestWatch {
  std::uint32_t samples_needed = 0;
  std::uint32_t approach_planned = 0;  ///< cycles
  double deadline_s = 0.0;             ///< from the cycle's start
  bool stop_posted = false;
  bool finished = false;  ///< idle again after the start, or fault
  bool deadline_passed = false;
  ControllerStatus at_deadline;
  bool interrupted = false;  ///< quit (a signal) before the run finished
};

/// The self-test's watcher, on an ordinary thread while the cycle runs (no heap, no text I/O):
/// posts the operator stop once enough samples were followed, ends the run once the controller
/// is idle again (or in fault), and gives up at the deadline (a stop, then at most two seconds
/// for it).
void watch_self_test(SelfTestWatch& w, const StatusBoard& board, CommandMailbox& mailbox,
                     std::atomic<bool>& quit) {
  using clock = std::chrono::steady_clock;
  const clock::time_point t0 = clock::now();
  const auto deadline =
      t0 + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(w.deadline_s));
  const auto give_up = deadline + std::chrono::seconds(2);
  ControllerStatus s;
  while (!quit.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!board.read(s)) continue;
    const bool started = s.last_token >= kSelfTestStartToken;
    if (s.state == ControllerState::fault || (started && s.state == ControllerState::idle)) {
      w.finished = true;
      break;
    }
    const bool overdue = clock::now() > deadline;
    if (overdue && !w.deadline_passed) {
      w.deadline_passed = true;
      w.at_deadline = s;
    }
    if (!w.stop_posted && s.state == ControllerState::running &&
        (s.path_index >= w.samples_needed || overdue))
      w.stop_posted = mailbox.post({Command::stop, 0, kSelfTestStopToken, Vec7::Zero()});
    if (clock::now() > give_up) break;
  }
  if (!w.finished && !w.deadline_passed) {
    w.interrupted = true;
    return;
  }
  // Hold a little at rest: a fault right after the stop (a drive that cannot hold) still counts.
  if (w.finished) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  quit.store(true);
}

/// Where in the run the controller was: "during the approach (cycle a of A)" or "during the
/// path after N samples".
void describe_phase(char* out, std::size_t size, const ControllerStatus& s,
                    std::uint32_t approach_planned) {
  if (s.path_cycles == 0)
    std::snprintf(out, size, "during the approach (cycle %u of %u)", s.approach_cycles,
                  approach_planned);
  else
    std::snprintf(out, size, "during the path after %u samples", s.path_index);
}

/// The verdict: prints the one line and returns the exit status (0, 5 or 6).
int self_test_verdict(const WeldctlConfig& cfg, const AppOptions& opts, const SelfTestWatch& w,
                      const ControllerStatus& st, std::uint64_t heap) {
  const double dt = cfg.controller.dt;
  char phase[96];
  describe_phase(phase, sizeof phase, st, w.approach_planned);
  char why[256];
  int status = 6;
  if (st.state == ControllerState::fault) {
    status = 5;
    char detail[96] = "";
    if (st.last_stop == StopReason::following_error)
      std::snprintf(detail, sizeof detail, " beyond %.3g rad",
                    cfg.supervision.max_following_error_rad);
    else if (st.last_stop == StopReason::bus_error)  // names no drive
      describe_bus_error(detail, sizeof detail, st.fault_code);
    else if (st.fault_node != 0)
      std::snprintf(detail, sizeof detail, " on node %u (code 0x%04x)", st.fault_node,
                    st.fault_code);
    std::snprintf(why, sizeof why, "controller fault: %s%s %s", to_string(st.last_stop), detail,
                  phase);
  } else if (w.deadline_passed) {
    char then[96];
    describe_phase(then, sizeof then, w.at_deadline, w.approach_planned);
    std::snprintf(why, sizeof why,
                  "deadline passed (%.1f s) in state %s %s, %u of %u samples followed",
                  w.deadline_s, to_string(w.at_deadline.state), then, w.at_deadline.path_index,
                  w.samples_needed);
  } else if (w.interrupted) {
    std::snprintf(why, sizeof why, "interrupted in state %s %s", to_string(st.state), phase);
  } else if (st.state != ControllerState::idle) {
    std::snprintf(why, sizeof why, "ended in state %s, not idle", to_string(st.state));
  } else if (st.last_stop != StopReason::operator_stop) {
    std::snprintf(why, sizeof why, "stopped by the supervisor: %s %s", to_string(st.last_stop),
                  phase);
  } else if (st.path_cycles == 0 || st.path_index < w.samples_needed) {
    std::snprintf(why, sizeof why, "followed %u of %u samples", st.path_index, w.samples_needed);
  } else if (heap != 0) {
    std::snprintf(why, sizeof why, "%" PRIu64 " heap allocations during the run (must be 0)", heap);
  } else {
    std::printf(
        "weldctl: self-test passed: approach %u cycles (%.2f s), path %u cycles, %u samples "
        "followed (%.2f s of %.3g s asked), max tip error %.3g m, %" PRIu64
        " overruns, heap allocations during the run: %" PRIu64 "\n",
        st.approach_cycles, st.approach_cycles * dt, st.path_cycles, st.path_index,
        st.path_index * dt, opts.self_test_s, st.max_position_error_m, st.stats.overruns, heap);
    std::fflush(stdout);
    return 0;
  }
  print_self_test_failure(why);
  return status;
}

void write_histogram(FILE* f, const char* name, const TimingHistogram& h) {
  std::fprintf(f,
               "  \"%s\": {\"count\": %" PRIu64 ", \"p50_ns\": %" PRIu64 ", \"p99_ns\": %" PRIu64
               ", \"p999_ns\": %" PRIu64 ", \"max_ns\": %" PRIu64 ", \"overflow\": %" PRIu64
               ", \"bin_ns\": %u, \"bins\": [",
               name, h.count(), h.percentile_ns(0.5), h.percentile_ns(0.99), h.percentile_ns(0.999),
               h.max_ns(), h.overflow(), TimingHistogram::kBinNs);
  bool first = true;
  for (std::uint32_t i = 0; i < TimingHistogram::kBins; ++i) {
    if (h.bin(i) == 0) continue;
    std::fprintf(f, "%s[%u, %" PRIu64 "]", first ? "" : ", ", i, h.bin(i));
    first = false;
  }
  std::fprintf(f, "]}");
}

bool write_json(const std::string& path, const WeldctlConfig& cfg, const LoopTiming& t,
                const RealtimeReport& rt, std::uint64_t heap, const ControllerStatus& st) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "{\n  \"program\": \"weldctl --bench-cycle\",\n  \"period_ns\": %" PRId64 ",\n",
               static_cast<std::int64_t>(cfg.controller.dt * 1e9 + 0.5));
  std::fprintf(f,
               "  \"cycles\": %" PRIu64 ",\n  \"overruns\": %" PRIu64
               ",\n  \"missed_releases\": %" PRIu64 ",\n",
               t.cycles, t.overruns, t.missed_releases);
  std::fprintf(f, "  \"cpu\": %d,\n  \"pinned\": %s,\n  \"sched_fifo\": %s,\n  \"priority\": %d,\n",
               cfg.cpu, rt.pinned ? "true" : "false", rt.fifo ? "true" : "false", rt.priority);
  std::fprintf(f, "  \"memory_locked\": %s,\n  \"heap_allocations\": %" PRIu64 ",\n",
               rt.memory_locked ? "true" : "false", heap);
  std::fprintf(f, "  \"state\": \"%s\",\n  \"last_stop\": \"%s\",\n  \"path_samples\": %u,\n",
               to_string(st.state), to_string(st.last_stop), st.path_index);
  write_histogram(f, "latency", t.latency);
  std::fprintf(f, ",\n");
  write_histogram(f, "compute", t.compute);
  std::fprintf(f, "\n}\n");
  return std::fclose(f) == 0;
}

}  // namespace

void print_self_test_failure(const char* reason) {
  char line[400];
  std::snprintf(line, sizeof line, "weldctl: self-test failed: %s", reason);
  for (char* c = line; *c; ++c)
    if (static_cast<unsigned char>(*c) < 0x20) *c = ' ';
  std::printf("%s\n", line);
  std::fflush(stdout);
}

int run_weldctl(const WeldctlConfig& cfg_in, const AppOptions& opts, std::atomic<bool>& quit) {
  WeldctlConfig cfg = cfg_in;
  const bool self_test = opts.self_test_s > 0.0;
  const std::string strategy(strategy_name(cfg.controller.strategy));
  std::printf("weldctl: cell %s (%s)\n", cfg.cell.name.c_str(), cfg.cell.file.c_str());
  if (self_test)
    std::printf("weldctl: strategy %s, cycle %.3g ms, bus %s, self-test of %.3g s\n",
                strategy.c_str(), cfg.controller.dt * 1e3, cfg.bus.interface.c_str(),
                opts.self_test_s);
  else
    std::printf("weldctl: strategy %s, cycle %.3g ms, bus %s, listen %s:%u\n", strategy.c_str(),
                cfg.controller.dt * 1e3, cfg.bus.interface.c_str(), cfg.listen_address.c_str(),
                cfg.listen_port);
  if (!check_bus_load(cfg))
    return fail_start(opts, 3, "refused: the configured cycle would overload the bus");
  if (!cfg.key_file.empty()) {
    char err[320];
    if (!protocol::load_key_file(cfg.key_file.c_str(), cfg.intake_key, err, sizeof err))
      return fail_start(opts, 2, "server.key_file: %s", err);
  }
  if (!cfg.intake_key.set && !is_loopback(cfg.listen_address))
    return fail_start(opts, 2,
                      "refused: server.address = \"%s\" is not a loopback address, and the path "
                      "intake moves the robot: set server.key_file to a key (make one with "
                      "`tools/arcsym intake-key --out FILE`; clients then use weldpath --key "
                      "FILE), or listen on 127.0.0.1",
                      cfg.listen_address.c_str());
  if (cfg.intake_key.set)
    std::printf("weldctl: path intake authenticated with the key in %s\n", cfg.key_file.c_str());
  if (opts.check_only) {
    std::printf("weldctl: configuration OK\n");
    return 0;
  }

  // Everything the cycle touches is made now, once.
  auto ring = std::make_unique<WeldPathRing>();
  auto log = std::make_unique<WeldLogRing>();
  auto board = std::make_unique<StatusBoard>();
  CommandMailbox mailbox;

  // The bench and the self-test follow the streamed pipe-bride from its first sample.
  Vec7 path_start = Vec7::Zero();
  if (opts.bench || self_test) {
    if (!pipe_bride_start(cfg, path_start))
      return fail_start(opts, 2,
                        "%s: the pipe-bride start is unreachable at the configured placement",
                        self_test ? "self-test" : "bench");
    // The bench makes no approach move: every cycle runs the core. The self-test's drives start
    // where they are, and the approach takes them to the path.
    if (opts.bench) cfg.home = path_start.head<6>();
  }

  // The bus is opened now (a missing interface fails before anything else starts) but brought up
  // last, just before the cycle: from the first heartbeat the master sends, the drives watch
  // for the next one (0x1016), and every start-up step between bring-up and the cycle (memory
  // locking, threads, the self-test's first samples) would count against their consumer time.
  std::unique_ptr<hal::sim::SimDriveBus> sim;
  std::unique_ptr<hal::socketcan::SocketCanDriveBus> can;
  hal::DriveBus* bus = nullptr;
  hal::CycleFeedback fb0;
  hal::sim::SimConfig sc;
  if (cfg.bus.interface == "sim") {
    sc.joints = cfg.bus.encoders;
    sc.node_ids = cfg.bus.node_ids;
    for (std::size_t i = 0; i < 6; ++i) sc.initial_rad[i] = cfg.home(static_cast<int>(i));
    sc.cycle_ns = static_cast<std::int64_t>(cfg.controller.dt * 1e9 + 0.5);
    sc.consumer_heartbeat_ms = cfg.bus.heartbeat_timeout_ms;
    sim = std::make_unique<hal::sim::SimDriveBus>(sc);
    bus = sim.get();
  } else {
    can = std::make_unique<hal::socketcan::SocketCanDriveBus>();
    const hal::socketcan::OpenStatus os = can->open(cfg.bus.interface.c_str(), master_config(cfg));
    if (os != hal::socketcan::OpenStatus::Ok)
      return fail_start(opts, 4, "cannot open CAN interface %s: %s", cfg.bus.interface.c_str(),
                        hal::socketcan::to_string(os));
    bus = &can->master();
  }

  WeldController controller(cfg, *ring, mailbox, *log);
  std::unique_ptr<TraceRing> trace;
  FILE* record = nullptr;
  if (!opts.record_csv.empty()) {
    record = std::fopen(opts.record_csv.c_str(), "w");
    if (!record) return fail_start(opts, 2, "cannot write %s", opts.record_csv.c_str());
    std::fputs(
        "t,theta1,theta2,theta3,theta4,theta5,theta6,theta7,"
        "actual1,actual2,actual3,actual4,actual5,actual6,path_index,state\n",
        record);
    trace = std::make_unique<TraceRing>();
  }
  CycleLoop loop(*bus, controller, *board, static_cast<std::int64_t>(cfg.controller.dt * 1e9 + 0.5),
                 trace.get());

  RealtimeReport rt;
  lock_memory(rt, 128 * 1024);
  keep_off_cpu(cfg.cpu);  // the threads made from here on, but the cycle, use the other CPUs

  std::atomic<bool> helpers_stop{false};
  // The cycle runs until cycle_quit, not until the signal (quit): a signal during a run first
  // stops the run, so the record and the log end with the stop and its reason.
  std::atomic<bool> cycle_quit{false}, cycle_done{false}, intake_stop{false};
  std::unique_ptr<IntakeServer> intake;
  std::thread intake_thread;
  std::thread feeder;
  if (opts.bench || self_test) {
    feeder = std::thread([&] { feed_pipe_bride(*ring, cfg, helpers_stop); });
    while (ring->size() < WeldPathRing::capacity() / 2)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    mailbox.post({Command::start, 0, kSelfTestStartToken, path_start});
  }
  std::thread logger([&] {
    LogRecord r;
    TraceRecord tr;
    auto drain = [&] {
      while (log->pop(r)) print_log(r, cfg.controller.dt);
      while (trace && trace->pop(tr)) write_trace(record, tr, cfg.controller.dt);
    };
    while (!helpers_stop.load(std::memory_order_relaxed)) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    drain();
  });

  std::uint64_t max_cycles = opts.max_cycles;
  if (opts.bench && max_cycles == 0)
    max_cycles = static_cast<std::uint64_t>(opts.bench_duration_s / cfg.controller.dt + 0.5);

  // The drives are brought up by the cycle thread itself, right before its first cycle: from
  // bring-up on they watch the master's heartbeat (0x1016), which only the cycle sends, so no
  // start-up work may come between the two. Every other thread is made before (creating a
  // thread allocates, and the cycle counts the process's heap calls); those that need the
  // drives up wait for it.
  enum class BusUp : int { pending, up, failed };
  std::atomic<BusUp> bus_up{BusUp::pending};
  char bring_up_error[400] = {};
  const auto wait_bus = [&] {
    while (bus_up.load(std::memory_order_acquire) == BusUp::pending)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return bus_up.load(std::memory_order_acquire) == BusUp::up;
  };

  // The path intake (not in the timing bench or the self-test, which stream their own path)
  // listens from now on but accepts only once the controller is idle: a client that connects
  // early waits in the backlog instead of being refused as "boot".
  if (!opts.bench && !self_test) {
    intake = std::make_unique<IntakeServer>(cfg, *ring, mailbox, *board);
    char err[160];
    if (!intake->listen(err, sizeof err)) {
      std::fprintf(stderr, "weldctl: path intake: %s\n", err);
      helpers_stop.store(true);
      if (feeder.joinable()) feeder.join();
      logger.join();
      if (record) std::fclose(record);
      return 2;
    }
    intake_thread = std::thread([&] {
      if (wait_bus()) intake->run(intake_stop);
    });
  }
  std::thread watcher;
  if (opts.exit_after_run) {
    // Ends weldctl half a second after a run ends (or the controller faults), so the drives'
    // final positions are read.
    watcher = std::thread([&] {
      bool ran = false;
      ControllerStatus s;
      while (!quit.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        if (!board->read(s)) continue;
        if (s.state == ControllerState::running || s.state == ControllerState::stopping) ran = true;
        // A fault ends it too when no run came first: fault is terminal until a restart, so
        // the run it waits for can never come.
        if ((ran && s.state == ControllerState::idle) || s.state == ControllerState::fault) {
          std::this_thread::sleep_for(std::chrono::milliseconds(500));
          quit.store(true);
        }
      }
    });
  }
  // The self-test's watcher; its deadline: the approach from where the drives came up, the path
  // time, and a margin of 5 s plus a quarter (the missed releases of a stalling guest make the
  // cycles slower than the clock).
  SelfTestWatch watch;
  std::thread self_test_watcher;
  if (self_test) {
    self_test_watcher = std::thread([&] {
      if (!wait_bus()) return;
      Vec6 from;
      for (int i = 0; i < 6; ++i) from(i) = fb0.axes[static_cast<std::size_t>(i)].position_rad;
      const double dt = cfg.controller.dt;
      watch.approach_planned = approach_cycles(cfg, from, path_start.head<6>());
      watch.samples_needed = static_cast<std::uint32_t>(std::ceil(opts.self_test_s / dt - 1e-9));
      const double planned = watch.approach_planned * dt + opts.self_test_s;
      watch.deadline_s = planned + 5.0 + 0.25 * planned;
      std::printf(
          "weldctl: self-test: approach of %u cycles (%.2f s) to the pipe-bride start, then %u "
          "path samples (%.3g s), then stop; deadline %.1f s\n",
          watch.approach_planned, watch.approach_planned * dt, watch.samples_needed,
          opts.self_test_s, watch.deadline_s);
      std::fflush(stdout);
      watch_self_test(watch, *board, mailbox, quit);
    });
  }

  if (can) std::printf("weldctl: bringing up drives on %s ...\n", cfg.bus.interface.c_str());
  std::fflush(stdout);
  std::thread cycle([&] {
    make_thread_realtime(rt, cfg.cpu, cfg.priority);
    const hal::BusStatus bs = bus->bring_up();
    if (bs != hal::BusStatus::Ok) {
      std::snprintf(bring_up_error, sizeof bring_up_error, "drive bring-up failed: %s: %s",
                    hal::to_string(bs), can ? can->master().failure() : "simulated drives");
      bus_up.store(BusUp::failed, std::memory_order_release);
      return;
    }
    if (can)
      fb0 = can->master().feedback();
    else
      bus->cycle(sc.initial_rad, fb0);
    controller.enable(fb0);
    board->publish(controller.status());
    bus_up.store(BusUp::up, std::memory_order_release);
    loop.run(cycle_quit, max_cycles);
    cycle_done.store(true);
  });
  if (!wait_bus()) {
    cycle.join();
    quit.store(true);
    helpers_stop.store(true);
    intake_stop.store(true);
    if (watcher.joinable()) watcher.join();
    if (self_test_watcher.joinable()) self_test_watcher.join();
    if (intake_thread.joinable()) intake_thread.join();
    if (feeder.joinable()) feeder.join();
    logger.join();
    if (record) std::fclose(record);
    return fail_start(opts, 4, "%s", bring_up_error);
  }
  if (can) {
    for (std::size_t i = 0; i < 6; ++i)
      std::printf("weldctl: node %u: \"%s\"\n", cfg.bus.node_ids[i], can->master().device_name(i));
    std::printf("weldctl: six drives in Operation Enabled (CSP)\n");
  }
  if (intake)
    std::printf("weldctl: path intake listening on %s:%u\n", cfg.listen_address.c_str(),
                intake->port());
  std::printf("weldctl: cycle running: memory %s, CPU %d %s, %s\n",
              rt.memory_locked ? "locked" : "NOT locked", cfg.cpu,
              rt.pinned ? "pinned" : "not pinned", rt.fifo ? "SCHED_FIFO" : "SCHED_OTHER");
  if (rt.message[0]) std::fprintf(stderr, "weldctl: warning: %s; carrying on\n", rt.message);
  std::fflush(stdout);

  // Until the cycle ends by itself (--cycles, the bench's duration) or a signal comes; then a
  // run in progress is stopped (an operator stop, the controlled ramp) and the cycle runs on to
  // rest before it ends. The mailbox has one producer at a time: the intake and the self-test's
  // watcher end first.
  while (!cycle_done.load() && !quit.load())
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  intake_stop.store(true);
  if (intake_thread.joinable()) intake_thread.join();
  if (self_test_watcher.joinable()) self_test_watcher.join();
  ControllerStatus now_st;
  if (!cycle_done.load() && board->read(now_st) &&
      (now_st.state == ControllerState::running || now_st.state == ControllerState::stopping)) {
    std::fprintf(stderr, "weldctl: signal received in state %s: stopping the run first\n",
                 to_string(now_st.state));
    if (now_st.state == ControllerState::running)
      for (int i = 0;
           i < 100 && !mailbox.post({Command::stop, 0, 0, Vec7::Zero(), StopReason::shutdown}); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    // At most 10 s: the ramp from the velocity limit takes max_velocity / stop_deceleration
    // (1 s with the defaults); a stalled cycle does not keep weldctl alive for ever.
    for (int i = 0; i < 2000 && !cycle_done.load(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (board->read(now_st) && now_st.state != ControllerState::running &&
          now_st.state != ControllerState::stopping)
        break;
    }
  }
  cycle_quit.store(true);
  cycle.join();
  quit.store(true);
  if (watcher.joinable()) watcher.join();
  if (self_test_watcher.joinable()) self_test_watcher.join();
  helpers_stop.store(true);
  if (feeder.joinable()) feeder.join();
  if (intake_thread.joinable()) intake_thread.join();
  logger.join();
  if (record) std::fclose(record);
  if (trace && trace->dropped())
    std::fprintf(stderr, "weldctl: warning: %llu trace records dropped\n",
                 static_cast<unsigned long long>(trace->dropped()));
  bus->disable();

  const LoopTiming& t = loop.timing();
  ControllerStatus st;
  board->read(st);
  std::printf(
      "weldctl: %" PRIu64 " cycles, %" PRIu64 " overruns (%" PRIu64
      " releases skipped); wake-up latency p50 %.1f us, p99 %.1f us, "
      "max %.1f us; compute p50 %.1f us, max %.1f us; heap allocations during the run: %" PRIu64
      "\n",
      t.cycles, t.overruns, t.missed_releases, t.latency.percentile_ns(0.5) * 1e-3,
      t.latency.percentile_ns(0.99) * 1e-3, t.latency.max_ns() * 1e-3,
      t.compute.percentile_ns(0.5) * 1e-3, t.compute.max_ns() * 1e-3, loop.heap_calls_during_run());
  if (!opts.json_out.empty() &&
      !write_json(opts.json_out, cfg, t, rt, loop.heap_calls_during_run(), st)) {
    std::fprintf(stderr, "weldctl: cannot write %s\n", opts.json_out.c_str());
    return 1;
  }
  if (self_test) return self_test_verdict(cfg, opts, watch, st, loop.heap_calls_during_run());
  return st.state == ControllerState::fault ? 5 : 0;
}

}  // namespace arcsym::firmware
