#include "arcsym/firmware/weldctl_app.hpp"

#include <arpa/inet.h>

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <memory>
#include <optional>
#include <thread>
#include <utility>

#include "arcsym/firmware/cycle_loop.hpp"
#include "arcsym/firmware/intake_server.hpp"
#include "arcsym/firmware/realtime_setup.hpp"
#include "arcsym/hal/clock.hpp"
#include "weldctl_bus.hpp"
#include "weldctl_log.hpp"
#include "weldctl_report.hpp"
#include "weldctl_self_test.hpp"

namespace arcsym::firmware {

// weldctl's parts: the bus, the self-test, the log text, the bench report.
using app::check_bus_load;
using app::feed_pipe_bride;
using app::kSelfTestStartToken;
using app::open_drive_bus;
using app::pipe_bride_start;
using app::print_log;
using app::self_test_verdict;
using app::SelfTestWatch;
using app::watch_self_test;
using app::WeldctlBus;
using app::write_json;
using app::write_trace;

namespace {

/// A start-up step's result when weldctl goes on (every exit status is 0 or more).
constexpr int kCarryOn = -1;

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

/// Prints the cell and the mode's line, then checks what must hold before anything is opened:
/// the bus load, the intake key, and that an intake without a key listens on loopback only.
/// Reads cfg and opts; fills cfg.intake_key from cfg.key_file. Returns kCarryOn, or the exit
/// status: 0 after the check-only run, 2 or 3 on a refusal (its message printed).
int check_configuration(WeldctlConfig& cfg, const AppOptions& opts) {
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
  return kCarryOn;
}

/// The drives' bring-up, as the cycle thread tells the threads that wait for it.
enum class BusUp : int { pending, up, failed };

/// weldctl after its checks: everything the cycle touches (made once, before the cycle runs),
/// the threads beside the cycle and the flags between them. Lives on run_weldctl's stack and
/// does not move once a thread is made: the threads use it by reference. Its members are
/// declared in the order they are made, so they are destroyed in the reverse order.
struct Weldctl {
  Weldctl(WeldctlConfig c, const AppOptions& o, std::atomic<bool>& q)
      : cfg(std::move(c)), opts(o), quit(q), self_test(o.self_test_s > 0.0) {}

  WeldctlConfig cfg;        ///< as checked; the bench's home is moved onto the path's start
  const AppOptions& opts;   ///< the command line's mode and options
  std::atomic<bool>& quit;  ///< set by a signal, or once weldctl is done
  const bool self_test;     ///< the self-test mode (the post-update health check)

  std::unique_ptr<WeldPathRing> ring = std::make_unique<WeldPathRing>();
  std::unique_ptr<WeldLogRing> log = std::make_unique<WeldLogRing>();
  std::unique_ptr<StatusBoard> board = std::make_unique<StatusBoard>();
  CommandMailbox mailbox;
  Vec7 path_start = Vec7::Zero();  ///< bench and self-test: the streamed path's first sample
  WeldctlBus drive_bus;
  hal::DriveBus* bus = nullptr;                      ///< drive_bus's open bus
  hal::socketcan::SocketCanDriveBus* can = nullptr;  ///< null: simulated drives
  hal::CycleFeedback fb0;                            ///< the drives as they came up
  std::optional<WeldController> controller;
  std::unique_ptr<TraceRing> trace;  ///< recording: the executed cycles, for the logger
  FILE* record = nullptr;            ///< recording: the CSV the logger writes
  std::optional<CycleLoop> loop;
  RealtimeReport rt;

  std::atomic<bool> helpers_stop{false};  ///< ends the feeder and the logger
  // The cycle runs until cycle_quit, not until the signal (quit): a signal during a run first
  // stops the run, so the record and the log end with the stop and its reason.
  std::atomic<bool> cycle_quit{false}, cycle_done{false}, intake_stop{false};
  std::unique_ptr<IntakeServer> intake;
  std::thread intake_thread;
  std::thread feeder;
  std::thread logger;
  std::uint64_t max_cycles = 0;  ///< 0: until cycle_quit
  std::atomic<BusUp> bus_up{BusUp::pending};
  char bring_up_error[400] = {};
  std::thread watcher;  ///< --exit-after-run
  SelfTestWatch watch;  ///< what the self-test's watcher saw
  std::thread self_test_watcher;
  std::thread cycle;

  /// Waits until the cycle thread has brought the drives up or failed to; true when they are up.
  bool wait_bus() const {
    while (bus_up.load(std::memory_order_acquire) == BusUp::pending)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return bus_up.load(std::memory_order_acquire) == BusUp::up;
  }
};

/// Recording: opens the --record CSV, writes its header and makes the trace ring the cycle fills
/// and the logger empties into it. Reads s.opts.record_csv; fills s.record and s.trace. Returns
/// kCarryOn, or 2 when the file cannot be written.
int open_recording(Weldctl& s) {
  s.record = std::fopen(s.opts.record_csv.c_str(), "w");
  if (!s.record) return fail_start(s.opts, 2, "cannot write %s", s.opts.record_csv.c_str());
  std::fputs(
      "t,theta1,theta2,theta3,theta4,theta5,theta6,theta7,"
      "actual1,actual2,actual3,actual4,actual5,actual6,path_index,state\n",
      s.record);
  s.trace = std::make_unique<TraceRing>();
  return kCarryOn;
}

/// Makes everything the cycle touches, once: the streamed path's start (bench and self-test),
/// the drive bus (opened, not yet brought up), the controller, the recording, the cycle loop;
/// then locks memory and keeps the threads made from here on off the cycle's CPU. Reads s.cfg
/// and s.opts; fills s.path_start, s.cfg.cell.home (bench), s.drive_bus, s.bus, s.can,
/// s.controller, s.record, s.trace, s.loop and s.rt. Returns kCarryOn or the exit status (2, 4).
int make_cycle_parts(Weldctl& s) {
  // The bench and the self-test follow the streamed pipe-bride from its first sample.
  if (s.opts.bench || s.self_test) {
    if (!pipe_bride_start(s.cfg, s.path_start))
      return fail_start(s.opts, 2,
                        "%s: the pipe-bride start is unreachable at the configured placement",
                        s.self_test ? "self-test" : "bench");
    // The bench makes no approach move: every cycle runs the core. The self-test's drives start
    // where they are, and the approach takes them to the path.
    if (s.opts.bench) s.cfg.cell.home = s.path_start.head<6>();
  }

  // The bus is opened now (a missing interface fails before anything else starts) but brought up
  // last, just before the cycle: from the first heartbeat the master sends, the drives watch
  // for the next one (0x1016), and every start-up step between bring-up and the cycle (memory
  // locking, threads, the self-test's first samples) would count against their consumer time.
  char open_error[320];
  if (!open_drive_bus(s.cfg, s.drive_bus, open_error, sizeof open_error))
    return fail_start(s.opts, 4, "%s", open_error);
  s.bus = s.drive_bus.bus;
  s.can = s.drive_bus.can.get();

  s.controller.emplace(s.cfg, *s.ring, s.mailbox, *s.log);
  if (!s.opts.record_csv.empty()) {
    if (const int status = open_recording(s); status != kCarryOn) return status;
  }
  s.loop.emplace(*s.bus, *s.controller, *s.board, hal::ns_from_seconds(s.cfg.controller.dt),
                 s.trace.get());

  lock_memory(s.rt, 128 * 1024);
  keep_off_cpu(s.cfg.cpu);  // the threads made from here on, but the cycle, use the other CPUs
  return kCarryOn;
}

/// Bench and self-test: starts the pipe-bride feeder, waits until it has filled half the path
/// ring, and posts the start command at the path's first sample. Reads s.cfg and s.path_start;
/// fills s.feeder (the thread, which fills s.ring until s.helpers_stop) and s.mailbox.
void start_path_feeder(Weldctl& s) {
  s.feeder = std::thread([&s] { feed_pipe_bride(*s.ring, s.cfg, s.helpers_stop); });
  while (s.ring->size() < WeldPathRing::capacity() / 2)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  s.mailbox.post({Command::start, 0, kSelfTestStartToken, s.path_start});
}

/// Starts the logger: every 10 ms until s.helpers_stop, and once more after it, it prints the
/// cycle's log records on stderr and writes its trace records (recording) to s.record. Fills
/// s.logger.
void start_logger(Weldctl& s) {
  s.logger = std::thread([&s] {
    LogRecord r;
    TraceRecord tr;
    auto drain = [&] {
      while (s.log->pop(r)) print_log(r, s.cfg.controller.dt);
      while (s.trace && s.trace->pop(tr)) write_trace(s.record, tr, s.cfg.controller.dt);
    };
    while (!s.helpers_stop.load(std::memory_order_relaxed)) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    drain();
  });
}

/// Run mode: the path intake listens from now on but accepts only once the drives are up and the
/// controller is idle (a client that connects early waits in the backlog instead of being
/// refused as "boot"). Reads s.cfg; fills s.intake and s.intake_thread (which runs it until
/// s.intake_stop). False, with the reason on stderr, when it cannot listen.
bool start_intake(Weldctl& s) {
  s.intake = std::make_unique<IntakeServer>(s.cfg, *s.ring, s.mailbox, *s.board);
  char err[160];
  if (!s.intake->listen(err, sizeof err)) {
    std::fprintf(stderr, "weldctl: path intake: %s\n", err);
    return false;
  }
  s.intake_thread = std::thread([&s] {
    if (s.wait_bus()) s.intake->run(s.intake_stop);
  });
  return true;
}

/// --exit-after-run: starts the thread that ends weldctl (sets s.quit) half a second after a run
/// ends and its arc is off (the post-flow over), or the controller faults, so the drives' final
/// positions are read. Reads s.board every 10 ms until s.quit; fills s.watcher.
void start_run_watcher(Weldctl& s) {
  s.watcher = std::thread([&s] {
    bool ran = false;
    ControllerStatus st;
    while (!s.quit.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (!s.board->read(st)) continue;
      if (st.state == ControllerState::running || st.state == ControllerState::stopping) ran = true;
      // A fault ends it too when no run came first: fault is terminal until a restart, so
      // the run it waits for can never come.
      const bool arc_off = static_cast<ArcState>(st.arc_state) == ArcState::off;
      if ((ran && st.state == ControllerState::idle && arc_off) ||
          st.state == ControllerState::fault) {
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        s.quit.store(true);
      }
    }
  });
}

/// Self-test: starts its watcher once the drives are up. Its plan, printed: the approach from
/// where the drives came up (s.fb0) to s.path_start, the path time, and a deadline with a margin
/// of 5 s plus a quarter (the missed releases of a stalling guest make the cycles slower than
/// the clock). Fills s.watch (read once the thread is joined) and s.self_test_watcher.
void start_self_test_watcher(Weldctl& s) {
  s.self_test_watcher = std::thread([&s] {
    if (!s.wait_bus()) return;
    Vec6 from;
    for (int i = 0; i < 6; ++i) from(i) = s.fb0.axes[static_cast<std::size_t>(i)].position_rad;
    const double dt = s.cfg.controller.dt;
    SelfTestWatch& watch = s.watch;
    watch.approach_planned = approach_cycles(s.cfg, from, s.path_start.head<6>());
    watch.samples_needed = static_cast<std::uint32_t>(std::ceil(s.opts.self_test_s / dt - 1e-9));
    const double planned = watch.approach_planned * dt + s.opts.self_test_s;
    watch.deadline_s = s.opts.self_test_deadline_s > 0.0 ? s.opts.self_test_deadline_s
                                                         : planned + 5.0 + 0.25 * planned;
    std::printf(
        "weldctl: self-test: approach of %u cycles (%.2f s) to the pipe-bride start, then %u "
        "path samples (%.3g s), then stop; deadline %.1f s\n",
        watch.approach_planned, watch.approach_planned * dt, watch.samples_needed,
        s.opts.self_test_s, watch.deadline_s);
    std::fflush(stdout);
    watch_self_test(watch, *s.board, s.mailbox, s.quit);
  });
}

/// Starts the cycle thread. The drives are brought up by it, right before its first cycle: from
/// bring-up on they watch the master's heartbeat (0x1016), which only the cycle sends, so no
/// start-up work may come between the two. Every other thread is made before (creating a thread
/// allocates, and the cycle counts the process's heap calls). Fills s.rt (its real-time set-up),
/// s.fb0, s.bus_up (with s.bring_up_error when it failed), s.board, then runs s.loop until
/// s.cycle_quit or s.max_cycles and sets s.cycle_done.
void start_cycle(Weldctl& s) {
  s.cycle = std::thread([&s] {
    make_thread_realtime(s.rt, s.cfg.cpu, s.cfg.priority);
    const hal::BusStatus bs = s.bus->bring_up();
    if (bs != hal::BusStatus::Ok) {
      std::snprintf(s.bring_up_error, sizeof s.bring_up_error, "drive bring-up failed: %s: %s",
                    hal::to_string(bs), s.can ? s.can->master().failure() : "simulated drives");
      s.bus_up.store(BusUp::failed, std::memory_order_release);
      return;
    }
    if (s.can)
      s.fb0 = s.can->master().feedback();
    else
      s.bus->cycle(s.drive_bus.sim_config.initial_rad, s.fb0);
    s.controller->enable(s.fb0);
    s.board->publish(s.controller->status());
    s.bus_up.store(BusUp::up, std::memory_order_release);
    s.loop->run(s.cycle_quit, s.max_cycles);
    s.cycle_done.store(true);
  });
}

/// Once the drives are up: prints their names (CAN), the power source, the intake's port (run
/// mode) and the cycle's real-time set-up (a warning on stderr when part of it failed). Reads s.
void print_running(const Weldctl& s) {
  const WeldctlConfig& cfg = s.cfg;
  if (s.can) {
    for (std::size_t i = 0; i < 6; ++i)
      std::printf("weldctl: node %u: \"%s\"\n", cfg.cell.drives[i].node_id,
                  s.can->master().device_name(i));
    std::printf("weldctl: six drives in Operation Enabled (CSP)\n");
    if (cfg.power_source.node != 0)
      std::printf("weldctl: node %u (power source): \"%s\", operational\n", cfg.power_source.node,
                  s.can->master().power_source_identity().name);
  } else if (cfg.power_source.node != 0) {
    std::printf("weldctl: simulated power source (arc established %.0f ms after the strike)\n",
                hal::sim::PowerSourceModel{}.ignition_ns / 1e6);
  }
  if (cfg.power_source.node == 0)
    std::printf(
        "weldctl: no power source configured: arc segments run as dry runs (motion only)\n");
  if (s.intake)
    std::printf("weldctl: path intake listening on %s:%u\n", cfg.listen_address.c_str(),
                s.intake->port());
  std::printf("weldctl: cycle running: memory %s, CPU %d %s, %s\n",
              s.rt.memory_locked ? "locked" : "NOT locked", cfg.cpu,
              s.rt.pinned ? "pinned" : "not pinned", s.rt.fifo ? "SCHED_FIFO" : "SCHED_OTHER");
  if (s.rt.message[0]) std::fprintf(stderr, "weldctl: warning: %s; carrying on\n", s.rt.message);
  std::fflush(stdout);
}

/// Waits until the cycle ends by itself (--cycles, the bench's duration) or a signal comes; then
/// a run in progress is stopped (an operator stop, the controlled ramp) and the cycle runs on to
/// rest, at most 10 s, before s.cycle_quit ends it. The mailbox has one producer at a time: the
/// intake and the self-test's watcher end (are joined) first. Reads s.cycle_done, s.quit and
/// s.board; posts to s.mailbox; sets s.intake_stop and s.cycle_quit.
void stop_cycle(Weldctl& s) {
  while (!s.cycle_done.load() && !s.quit.load())
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  s.intake_stop.store(true);
  if (s.intake_thread.joinable()) s.intake_thread.join();
  if (s.self_test_watcher.joinable()) s.self_test_watcher.join();
  ControllerStatus now_st;
  if (!s.cycle_done.load() && s.board->read(now_st) &&
      (now_st.state == ControllerState::running || now_st.state == ControllerState::stopping)) {
    std::fprintf(stderr, "weldctl: signal received in state %s: stopping the run first\n",
                 to_string(now_st.state));
    if (now_st.state == ControllerState::running)
      for (int i = 0;
           i < 100 && !s.mailbox.post({Command::stop, 0, 0, Vec7::Zero(), StopReason::shutdown});
           ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    // At most 10 s: the ramp from the velocity limit takes max_velocity / stop_deceleration
    // (1 s with the defaults); a stalled cycle does not keep weldctl alive for ever.
    for (int i = 0; i < 2000 && !s.cycle_done.load(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      // At rest, and the arc's post-flow over: weldctl does not cut the gas short.
      if (s.board->read(now_st) && now_st.state != ControllerState::running &&
          now_st.state != ControllerState::stopping &&
          static_cast<ArcState>(now_st.arc_state) == ArcState::off)
        break;
    }
  }
  s.cycle_quit.store(true);
}

/// Ends and joins the threads beside the cycle (those that were made): the intake, the watchers,
/// then the feeder and the logger, which drains the rings once more; closes the recording.
/// Called once the cycle thread is joined, or before it was made.
void join_helpers(Weldctl& s) {
  s.intake_stop.store(true);
  if (s.watcher.joinable()) s.watcher.join();
  if (s.self_test_watcher.joinable()) s.self_test_watcher.join();
  s.helpers_stop.store(true);
  if (s.feeder.joinable()) s.feeder.join();
  if (s.intake_thread.joinable()) s.intake_thread.join();
  s.logger.join();
  if (s.record) std::fclose(s.record);
}

/// The end of a run that went through the cycle: warns of dropped trace records, disables the
/// drives, prints the cycle statistics and writes the bench's JSON (--json). Reads s once every
/// thread is joined. Returns the exit status: 1 when the JSON cannot be written, the self-test's
/// verdict (0, 5 or 6), else 5 after a fault and 0.
int finish_run(Weldctl& s) {
  if (s.trace && s.trace->dropped())
    std::fprintf(stderr, "weldctl: warning: %llu trace records dropped\n",
                 static_cast<unsigned long long>(s.trace->dropped()));
  s.bus->disable();

  const LoopTiming& t = s.loop->timing();
  const std::uint64_t heap = s.loop->heap_calls_during_run();
  ControllerStatus st;
  s.board->read(st);
  std::printf(
      "weldctl: %" PRIu64 " cycles, %" PRIu64 " overruns (%" PRIu64
      " releases skipped); wake-up latency p50 %.1f us, p99 %.1f us, "
      "max %.1f us; compute p50 %.1f us, max %.1f us; heap allocations during the run: %" PRIu64
      "\n",
      t.cycles, t.overruns, t.missed_releases, t.latency.percentile_ns(0.5) * 1e-3,
      t.latency.percentile_ns(0.99) * 1e-3, t.latency.max_ns() * 1e-3,
      t.compute.percentile_ns(0.5) * 1e-3, t.compute.max_ns() * 1e-3, heap);
  if (!s.opts.json_out.empty() && !write_json(s.opts.json_out, s.cfg, t, s.rt, heap, st)) {
    std::fprintf(stderr, "weldctl: cannot write %s\n", s.opts.json_out.c_str());
    return 1;
  }
  if (s.self_test) return self_test_verdict(s.cfg, s.opts, s.watch, st, heap);
  return st.state == ControllerState::fault ? 5 : 0;
}

}  // namespace

int run_weldctl(const WeldctlConfig& cfg_in, const AppOptions& opts, std::atomic<bool>& quit) {
  WeldctlConfig cfg = cfg_in;
  if (const int status = check_configuration(cfg, opts); status != kCarryOn) return status;
  Weldctl s(std::move(cfg), opts, quit);
  if (const int status = make_cycle_parts(s); status != kCarryOn) return status;

  // The threads beside the cycle, each mode's own, all made before the cycle's.
  if (opts.bench || s.self_test) start_path_feeder(s);
  start_logger(s);
  s.max_cycles = opts.max_cycles;
  if (opts.bench && s.max_cycles == 0)
    s.max_cycles = static_cast<std::uint64_t>(opts.bench_duration_s / s.cfg.controller.dt + 0.5);
  // The path intake is the run mode's: the timing bench and the self-test stream their own path.
  if (!opts.bench && !s.self_test && !start_intake(s)) {
    join_helpers(s);
    return 2;
  }
  if (opts.exit_after_run) start_run_watcher(s);
  if (s.self_test) start_self_test_watcher(s);

  if (s.can) std::printf("weldctl: bringing up drives on %s ...\n", s.cfg.bus.interface.c_str());
  std::fflush(stdout);
  start_cycle(s);
  if (!s.wait_bus()) {
    s.cycle.join();
    quit.store(true);
    join_helpers(s);
    return fail_start(opts, 4, "%s", s.bring_up_error);
  }
  print_running(s);
  stop_cycle(s);
  s.cycle.join();
  quit.store(true);
  join_helpers(s);
  return finish_run(s);
}

}  // namespace arcsym::firmware
