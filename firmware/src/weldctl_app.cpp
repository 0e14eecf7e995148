#include "arcsym/firmware/weldctl_app.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <thread>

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
  m.cycle_ns = static_cast<std::int64_t>(c.controller.dt * 1e9 + 0.5);
  m.producer_heartbeat_ms = c.bus.heartbeat_ms;
  m.consumer_heartbeat_ms = c.bus.heartbeat_timeout_ms;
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
  const hal::canopen::MasterConfig m = master_config(c);
  hal::BusLoadConfig lc;
  lc.bitrate_bps = m.bitrate_bps;
  lc.cycle_ns = m.cycle_ns;
  lc.kind = m.bus_kind;
  hal::FrameClass classes[8];
  const std::size_t n =
      hal::drive_bus_traffic(6, std::int64_t{m.producer_heartbeat_ms} * 1'000'000, classes, 8);
  const hal::BusLoad load = hal::compute_bus_load(lc, std::span<const hal::FrameClass>(classes, n));
  char text[512];
  hal::format_bus_load(lc, load, text, sizeof text);
  std::printf("weldctl: bus %s: %s\n", c.bus.interface.c_str(), text);
  return load.acceptable;
}

void print_log(const LogRecord& r, double dt) {
  const double t = static_cast<double>(r.cycle) * dt;
  switch (r.kind) {
    case LogKind::state_change:
      std::fprintf(stderr, "weldctl: [%9.3f s] state %s -> %s\n", t,
                   to_string(static_cast<ControllerState>(r.a)),
                   to_string(static_cast<ControllerState>(r.b)));
      break;
    case LogKind::stop:
      if (r.b != 0xFF && r.b != 0)
        std::fprintf(stderr, "weldctl: [%9.3f s] stop: %s (node %u, code 0x%04x)\n", t,
                     to_string(static_cast<StopReason>(r.a)), r.b, r.code);
      else
        std::fprintf(stderr, "weldctl: [%9.3f s] stop: %s\n", t,
                     to_string(static_cast<StopReason>(r.a)));
      break;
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

void write_histogram(FILE* f, const char* name, const TimingHistogram& h) {
  std::fprintf(f,
               "  \"%s\": {\"count\": %" PRIu64
               ", \"p50_ns\": %u, \"p99_ns\": %u, \"p999_ns\": %u, "
               "\"max_ns\": %u, \"overflow\": %" PRIu64 ", \"bin_ns\": %u, \"bins\": [",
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

int run_weldctl(const WeldctlConfig& cfg_in, const AppOptions& opts, std::atomic<bool>& quit) {
  WeldctlConfig cfg = cfg_in;
  std::printf("weldctl: strategy %s, cycle %.3g ms, bus %s, listen %s:%u\n",
              cfg.controller.strategy == Strategy::none  ? "none"
              : cfg.controller.strategy == Strategy::mid ? "mid"
                                                         : "mean",
              cfg.controller.dt * 1e3, cfg.bus.interface.c_str(), cfg.listen_address.c_str(),
              cfg.listen_port);
  if (!check_bus_load(cfg)) {
    std::fprintf(stderr, "weldctl: refused: the configured cycle would overload the bus\n");
    return 3;
  }
  if (opts.check_only) {
    std::printf("weldctl: configuration OK\n");
    return 0;
  }

  // Everything the cycle touches is made now, once.
  auto ring = std::make_unique<WeldPathRing>();
  auto log = std::make_unique<WeldLogRing>();
  auto board = std::make_unique<StatusBoard>();
  CommandMailbox mailbox;

  Vec7 bench_start = Vec7::Zero();
  if (opts.bench) {
    const Controller core = make_controller(cfg.controller);
    Vec7 seed;
    seed << cfg.home, 0.0;
    const IkResult ik = solve_initial_configuration(
        core, to_base_frame(cfg.placement, pipe_bride_sample(PipeBride{}, 0.0)).pose, seed);
    if (!ik.converged) {
      std::fprintf(stderr, "weldctl: bench: the pipe-bride start is unreachable\n");
      return 2;
    }
    bench_start = ik.theta;
    cfg.home = ik.theta.head<6>();  // no approach move: every cycle runs the core
  }

  std::unique_ptr<hal::sim::SimDriveBus> sim;
  std::unique_ptr<hal::socketcan::SocketCanDriveBus> can;
  hal::DriveBus* bus = nullptr;
  hal::CycleFeedback fb0;
  if (cfg.bus.interface == "sim") {
    hal::sim::SimConfig sc;
    sc.joints = cfg.bus.encoders;
    sc.node_ids = cfg.bus.node_ids;
    for (std::size_t i = 0; i < 6; ++i) sc.initial_rad[i] = cfg.home(static_cast<int>(i));
    sc.cycle_ns = static_cast<std::int64_t>(cfg.controller.dt * 1e9 + 0.5);
    sc.consumer_heartbeat_ms = cfg.bus.heartbeat_timeout_ms;
    sim = std::make_unique<hal::sim::SimDriveBus>(sc);
    bus = sim.get();
    if (bus->bring_up() != hal::BusStatus::Ok) return 4;
    bus->cycle(sc.initial_rad, fb0);
  } else {
    can = std::make_unique<hal::socketcan::SocketCanDriveBus>();
    const hal::socketcan::OpenStatus os = can->open(cfg.bus.interface.c_str(), master_config(cfg));
    if (os != hal::socketcan::OpenStatus::Ok) {
      std::fprintf(stderr, "weldctl: cannot open CAN interface %s: %s\n", cfg.bus.interface.c_str(),
                   hal::socketcan::to_string(os));
      return 4;
    }
    bus = &can->master();
    std::printf("weldctl: bringing up drives on %s ...\n", cfg.bus.interface.c_str());
    const hal::BusStatus bs = bus->bring_up();
    if (bs != hal::BusStatus::Ok) {
      std::fprintf(stderr, "weldctl: drive bring-up failed: %s: %s\n", hal::to_string(bs),
                   can->master().failure());
      return 4;
    }
    fb0 = can->master().feedback();
    std::printf("weldctl: six drives in Operation Enabled (CSP)\n");
  }

  WeldController controller(cfg, *ring, mailbox, *log);
  controller.enable(fb0);
  board->publish(controller.status());
  std::unique_ptr<TraceRing> trace;
  FILE* record = nullptr;
  if (!opts.record_csv.empty()) {
    record = std::fopen(opts.record_csv.c_str(), "w");
    if (!record) {
      std::fprintf(stderr, "weldctl: cannot write %s\n", opts.record_csv.c_str());
      return 2;
    }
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
  // The path intake (not in the timing bench, which streams its own path).
  std::unique_ptr<IntakeServer> intake;
  std::thread intake_thread;
  if (!opts.bench) {
    intake = std::make_unique<IntakeServer>(cfg, *ring, mailbox, *board);
    char err[160];
    if (!intake->listen(err, sizeof err)) {
      std::fprintf(stderr, "weldctl: path intake: %s\n", err);
      return 2;
    }
    std::printf("weldctl: path intake listening on %s:%u\n", cfg.listen_address.c_str(),
                intake->port());
    intake_thread = std::thread([&] { intake->run(helpers_stop); });
  }
  std::thread feeder;
  if (opts.bench) {
    feeder = std::thread([&] { feed_pipe_bride(*ring, cfg, helpers_stop); });
    while (ring->size() < WeldPathRing::capacity() / 2)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    mailbox.post({Command::start, 0, 1, bench_start});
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
  // Made before the cycle starts: creating a thread allocates.
  std::thread watcher;
  if (opts.exit_after_run) {
    // Ends weldctl half a second after a run ends, so the drives' final positions are read.
    watcher = std::thread([&] {
      bool ran = false;
      ControllerStatus s;
      while (!quit.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        if (!board->read(s)) continue;
        if (s.state == ControllerState::running || s.state == ControllerState::stopping) ran = true;
        if (ran && (s.state == ControllerState::idle || s.state == ControllerState::fault)) {
          std::this_thread::sleep_for(std::chrono::milliseconds(500));
          quit.store(true);
        }
      }
    });
  }
  std::atomic<bool> rt_ready{false};
  std::thread cycle([&] {
    make_thread_realtime(rt, cfg.cpu, cfg.priority);
    rt_ready.store(true);
    loop.run(quit, max_cycles);
  });
  while (!rt_ready.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::printf("weldctl: cycle running: memory %s, CPU %d %s, %s\n",
              rt.memory_locked ? "locked" : "NOT locked", cfg.cpu,
              rt.pinned ? "pinned" : "not pinned", rt.fifo ? "SCHED_FIFO" : "SCHED_OTHER");
  if (rt.message[0]) std::fprintf(stderr, "weldctl: warning: %s; carrying on\n", rt.message);
  std::fflush(stdout);

  cycle.join();
  quit.store(true);
  if (watcher.joinable()) watcher.join();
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
  return st.state == ControllerState::fault ? 5 : 0;
}

}  // namespace arcsym::firmware
