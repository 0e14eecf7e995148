#include "arcsym/firmware/weldctl_app.hpp"

#include <arpa/inet.h>

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <memory>
#include <thread>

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

}  // namespace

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
    if (opts.bench) cfg.cell.home = path_start.head<6>();
  }

  // The bus is opened now (a missing interface fails before anything else starts) but brought up
  // last, just before the cycle: from the first heartbeat the master sends, the drives watch
  // for the next one (0x1016), and every start-up step between bring-up and the cycle (memory
  // locking, threads, the self-test's first samples) would count against their consumer time.
  WeldctlBus drive_bus;
  char open_error[320];
  if (!open_drive_bus(cfg, drive_bus, open_error, sizeof open_error))
    return fail_start(opts, 4, "%s", open_error);
  hal::DriveBus* const bus = drive_bus.bus;
  hal::socketcan::SocketCanDriveBus* const can = drive_bus.can.get();  // null: simulated drives
  const hal::sim::SimConfig& sc = drive_bus.sim_config;
  hal::CycleFeedback fb0;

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
  CycleLoop loop(*bus, controller, *board, hal::ns_from_seconds(cfg.controller.dt), trace.get());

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
    // Ends weldctl half a second after a run ends and its arc is off (the post-flow over), or
    // the controller faults, so the drives' final positions are read.
    watcher = std::thread([&] {
      bool ran = false;
      ControllerStatus s;
      while (!quit.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        if (!board->read(s)) continue;
        if (s.state == ControllerState::running || s.state == ControllerState::stopping) ran = true;
        // A fault ends it too when no run came first: fault is terminal until a restart, so
        // the run it waits for can never come.
        const bool arc_off = static_cast<ArcState>(s.arc_state) == ArcState::off;
        if ((ran && s.state == ControllerState::idle && arc_off) ||
            s.state == ControllerState::fault) {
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
      std::printf("weldctl: node %u: \"%s\"\n", cfg.cell.drives[i].node_id,
                  can->master().device_name(i));
    std::printf("weldctl: six drives in Operation Enabled (CSP)\n");
    if (cfg.power_source.node != 0)
      std::printf("weldctl: node %u (power source): \"%s\", operational\n", cfg.power_source.node,
                  can->master().power_source_identity().name);
  } else if (cfg.power_source.node != 0) {
    std::printf("weldctl: simulated power source (arc established %.0f ms after the strike)\n",
                hal::sim::PowerSourceModel{}.ignition_ns / 1e6);
  }
  if (cfg.power_source.node == 0)
    std::printf(
        "weldctl: no power source configured: arc segments run as dry runs (motion only)\n");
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
      // At rest, and the arc's post-flow over: weldctl does not cut the gas short.
      if (board->read(now_st) && now_st.state != ControllerState::running &&
          now_st.state != ControllerState::stopping &&
          static_cast<ArcState>(now_st.arc_state) == ArcState::off)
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
