// can-rtt: the per-cycle SocketCAN round trip of the project's CANopen master.
//
// Runs arcsym_hal's CanopenMaster on a SocketCanTransport with the master's filters and the
// monotonic clock (what SocketCanDriveBus puts together for weldctl and drive-master), against
// the drives on the bus (puma-drives, or real ones), brings them up to Operation Enabled (CSP)
// and then, every cycle on absolute clock_nanosleep deadlines (CLOCK_MONOTONIC throughout):
//
//   t0     just before CanopenMaster::cycle() (which first drains the master's socket: the
//          previous cycle's TPDO1s, heartbeats);
//   t1     just before the write() of the cycle's first frame (RPDO1 of the first axis), taken
//          by a pass-through FrameTransport between the master and the socket;
//   t2     after cycle() returns (every RPDO1 and the SYNC written);
//   t3     after the read that completes the set: the TPDO1 of every drive answering this SYNC,
//          read from a second raw socket on the same interface (filtered to TPDO1 only).
//
// round trip = t3 - t1; send = t2 - t1 (the writes); pre = t1 - t0 (drain, checks, encoding).
// A cycle waits for its whole set up to --max-wait-ms, so a slow answer is measured, not cut off
// at the period; the releases that pass meanwhile are skipped (counted), as cyclictest skips
// missed ones. A set still incomplete then counts as a timeout, and the cycle after it is
// excluded (a late answer could be taken for the next one). The motion is a slow
// smooth swing around the bring-up position, so the drives follow a moving target.
//
//   can-rtt --iface vcan0 [--nodes 1-6] [--cycle-ms 4] [--cycles 2500] [--warmup 100]
//           [--max-wait-ms 100] [--priority 0] [--cpu -1] [--samples FILE] [--json FILE]
//
// Exit status: 0 ok; 1 a drive faulted or the transport failed during the run; 2 usage,
// configuration or bring-up failure.
#include <poll.h>
#include <sched.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "arcsym/hal/canopen/cob_id.hpp"
#include "arcsym/hal/canopen/master.hpp"
#include "arcsym/hal/clock.hpp"
#include "arcsym/hal/socketcan/socketcan_transport.hpp"
#include "arcsym/tools/cli_options.hpp"
#include "arcsym/tools/node_list.hpp"
#include "arcsym/tools/tool_realtime.hpp"

namespace hal = arcsym::hal;
namespace co = arcsym::hal::canopen;

namespace {

std::int64_t clock_ns(clockid_t c) {
  timespec ts{};
  clock_gettime(c, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}
// Pass-through to the socket that notes when the first frame after arm() is handed to write().
class TimedTransport final : public hal::FrameTransport {
 public:
  explicit TimedTransport(hal::socketcan::SocketCanTransport& inner) : inner_(inner) {}
  void arm() {
    armed_ = true;
    first_send_ns_ = -1;
  }
  std::int64_t first_send_ns() const { return first_send_ns_; }
  hal::TxResult send(const co::Frame& f) override {
    if (armed_) {
      first_send_ns_ = hal::monotonic_now_ns();
      armed_ = false;
    }
    return inner_.send(f);
  }
  hal::RxResult receive(co::Frame& f) override { return inner_.receive(f); }
  hal::TransportCounters counters() const override { return inner_.counters(); }

 private:
  hal::socketcan::SocketCanTransport& inner_;
  bool armed_ = false;
  std::int64_t first_send_ns_ = -1;
};

struct Stats {
  std::size_t n = 0;
  double min = 0, p50 = 0, p90 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
};

// Nearest-rank percentiles of the sorted samples (ns), reported in us.
Stats stats_us(std::vector<std::int64_t> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto rank = [&](double q) {
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return static_cast<double>(v[std::clamp<std::size_t>(k, 1, v.size()) - 1]) / 1e3;
  };
  double sum = 0;
  for (std::int64_t x : v) sum += static_cast<double>(x);
  s.min = static_cast<double>(v.front()) / 1e3;
  s.p50 = rank(0.50);
  s.p90 = rank(0.90);
  s.p99 = rank(0.99);
  s.p999 = rank(0.999);
  s.max = static_cast<double>(v.back()) / 1e3;
  s.mean = sum / static_cast<double>(v.size()) / 1e3;
  return s;
}

void print_stats(std::FILE* f, const char* name, const Stats& s) {
  std::fprintf(f,
               "\"%s\": {\"count\": %zu, \"min\": %.1f, \"p50\": %.1f, \"p90\": %.1f, "
               "\"p99\": %.1f, \"p99_9\": %.1f, \"max\": %.1f, \"mean\": %.1f}",
               name, s.n, s.min, s.p50, s.p90, s.p99, s.p999, s.max, s.mean);
}

/// can-rtt's command line.
struct RttOptions {
  std::string iface;         ///< the CAN interface
  std::string samples_path;  ///< one line per measured cycle, or empty
  std::string json_path;     ///< the summary as JSON, or empty
  std::vector<std::uint8_t> nodes{1, 2, 3, 4, 5, 6};
  double cycle_ms = 4.0, max_wait_ms = 100.0, swing_rad = 0.05, swing_period_s = 2.0;
  std::size_t cycles = 2500, warmup = 100;
  int priority = 0, cpu = -1;
};

/// Parses argv into o. nullopt: go on; otherwise the exit status (0 after --help, 2 after a
/// refusal, reported on stderr).
std::optional<int> parse_options(int argc, char** argv, RttOptions& o) {
  CLI::App app{
      "can-rtt: per-cycle SocketCAN round trip of arcsym's CANopen master (first frame sent to "
      "the last drive's TPDO1 received)"};
  app.add_option("--iface", o.iface, "CAN interface (e.g. vcan0)")->required();
  arcsym::tools::add_nodes_option(
      app, o.nodes, 6, "drives on the bus: node ids 1..6, list and ranges (default 1-6)");
  app.add_option("--cycle-ms", o.cycle_ms, "control cycle [ms]")->check(CLI::Range(0.1, 255.0));
  app.add_option("--cycles", o.cycles, "measured cycles")->check(CLI::Range(1, 10'000'000));
  app.add_option("--warmup", o.warmup, "cycles run before measuring");
  app.add_option("--max-wait-ms", o.max_wait_ms,
                 "wait this long for a cycle's answers before calling it a timeout [ms]")
      ->check(CLI::Range(0.1, 10'000.0));
  app.add_option("--swing-rad", o.swing_rad, "amplitude of the motion about the start [rad]");
  app.add_option("--swing-period-s", o.swing_period_s, "period of the motion [s]")
      ->check(CLI::PositiveNumber);
  app.add_option("--priority", o.priority,
                 "SCHED_FIFO priority with mlockall (0: keep the caller's policy)")
      ->check(CLI::Range(0, 99));
  app.add_option("--cpu", o.cpu, "pin to this CPU (-1: no pinning)")->check(CLI::Range(-1, 1023));
  app.add_option("--samples", o.samples_path,
                 "write one line per measured cycle: rtt_ns send_ns pre_ns (rtt -1: timeout, "
                 "0: excluded after a timeout)");
  app.add_option("--json", o.json_path, "write the summary as JSON");
  return arcsym::tools::parse_command_line(app, argc, argv, "can-rtt");
}

/// The master's configuration from the options: cycle, bus kind, the axes of the listed nodes,
/// and a consumer heartbeat time for the drives that outlasts a cycle's longest wait.
co::MasterConfig master_config(const RttOptions& o) {
  co::MasterConfig cfg;
  cfg.cycle_ns = hal::ns_from_ms(o.cycle_ms);
  cfg.bus_kind = o.iface.rfind("vcan", 0) == 0 ? hal::BusKind::Vcan : hal::BusKind::Classical;
  cfg.axis_mask = arcsym::tools::axis_mask(o.nodes);
  // A cycle may wait up to --max-wait-ms for its answers, sending nothing meanwhile (the
  // master's heartbeat included): the drives' watch of the master must outlast that wait.
  cfg.drive_consumer_heartbeat_ms = static_cast<std::uint16_t>(
      std::clamp(o.max_wait_ms + 2.0 * o.cycle_ms + 60.0, 60.0, 60'000.0));
  return cfg;
}

/// The answers a cycle waits for: the TPDO1 of every configured axis.
struct AnswerSet {
  std::uint8_t all = 0;            ///< bit i: the TPDO1 of axis i is expected every cycle
  can_filter filters[hal::kAxes];  ///< the observer socket's filters, one per expected TPDO1
  std::size_t count = 0;           ///< filters used (the number of drives)
};

/// The answer set of cfg's axes.
AnswerSet answer_set(const co::MasterConfig& cfg) {
  AnswerSet a;
  const canid_t exact = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  for (std::size_t i = 0; i < hal::kAxes; ++i) {
    if (!((cfg.axis_mask >> i) & 1u)) continue;
    a.all |= static_cast<std::uint8_t>(1u << i);
    a.filters[a.count++] = can_filter{co::tpdo1_cob_id(cfg.node_ids[i]), exact};
  }
  return a;
}

/// Pins the process to cpu; a warning on stderr when it cannot.
void pin_to_cpu(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof set, &set) != 0)
    std::fprintf(stderr, "can-rtt: warning: cannot pin to CPU %d: %s\n", cpu, std::strerror(errno));
}

/// Opens sock on iface as the master's socket, exactly as SocketCanDriveBus::open() sets it up
/// (the master's filters for cfg's nodes and error mask). False, with the reason on stderr, when
/// it cannot be opened.
bool open_master_socket(hal::socketcan::SocketCanTransport& sock, const co::MasterConfig& cfg,
                        const std::string& iface) {
  std::uint8_t ids[hal::kAxes];
  std::size_t count = 0;
  for (std::size_t i = 0; i < hal::kAxes; ++i)
    if ((cfg.axis_mask >> i) & 1u) ids[count++] = cfg.node_ids[i];
  can_filter mf[4 * hal::kAxes];
  const std::size_t n =
      hal::socketcan::master_filters(std::span<const std::uint8_t>(ids, count), mf, 4 * hal::kAxes);
  const auto s = sock.open(iface.c_str(), std::span<const can_filter>(mf, n),
                           hal::socketcan::kMasterErrorMask);
  if (s != hal::socketcan::OpenStatus::Ok) {
    std::fprintf(stderr, "can-rtt: %s: %s (%s)\n", iface.c_str(), hal::socketcan::to_string(s),
                 std::strerror(sock.last_errno()));
    return false;
  }
  return true;
}

/// Brings the drives up to Operation Enabled (CSP) and empties the observer of the answers to
/// bring-up's SYNCs (not the loop's). Fills start with the drives' positions then. False, with
/// the reason on stderr, when bring-up fails.
bool bring_up(co::CanopenMaster& m, hal::socketcan::SocketCanTransport& observer,
              hal::JointVector& start) {
  const hal::BusStatus up = m.bring_up();
  if (up != hal::BusStatus::Ok) {
    std::fprintf(stderr, "can-rtt: bring-up failed: %s: %s\n", hal::to_string(up), m.failure());
    return false;
  }
  for (std::size_t i = 0; i < hal::kAxes; ++i) start[i] = m.feedback().axes[i].position_rad;
  co::Frame f{};
  for (int i = 0; i < 100'000 && observer.receive(f) == hal::RxResult::Frame; ++i) {
  }
  return true;
}

/// What the measured cycles gave, sized before the loop (the loop only writes into it).
struct Measurements {
  explicit Measurements(std::size_t cycles)
      : rtt(cycles, 0), send(cycles, 0), pre(cycles, 0), kind(cycles, 0) {}
  std::vector<std::int64_t> rtt, send, pre;  ///< per measured cycle [ns]
  std::vector<std::uint8_t> kind;            ///< 0 complete, 1 timeout, 2 excluded
  std::uint64_t stale = 0, late_wakeups = 0, skipped_releases = 0, faults = 0;
  std::uint64_t skipped_waiting = 0;  ///< releases passed while a cycle waited for its answers
  std::int64_t late_max = 0;          ///< the latest wake-up [ns]
  bool transport_error = false;
  std::int64_t real_first = 0, real_last = 0;  ///< CLOCK_REALTIME of the measured cycles [ns]
};

/// Waits on the observer, until give_up (monotonic ns), for the answers of set.all. Returns the
/// answers seen (a mask like set.all); fills t3 with the time the set completed (untouched when
/// it did not).
std::uint8_t wait_for_answers(hal::socketcan::SocketCanTransport& observer,
                              const co::MasterConfig& cfg, const AnswerSet& set,
                              std::int64_t give_up, std::int64_t& t3) {
  std::uint8_t got = 0;
  co::Frame f{};
  for (int polls = 0; polls < 4096 && got != set.all; ++polls) {
    const std::int64_t wait = give_up - hal::monotonic_now_ns();
    if (wait <= 0) break;
    pollfd p{observer.fd(), POLLIN, 0};
    const timespec ts{static_cast<time_t>(wait / 1'000'000'000),
                      static_cast<long>(wait % 1'000'000'000)};
    if (ppoll(&p, 1, &ts, nullptr) <= 0) continue;
    for (int i = 0; i < 64 && got != set.all && observer.receive(f) == hal::RxResult::Frame; ++i) {
      const co::CobInfo c = co::classify_cob_id(f.can_id & CAN_SFF_MASK);
      for (std::size_t a = 0; a < hal::kAxes; ++a)
        if (c.function == co::CobFunction::Tpdo1 && c.node == cfg.node_ids[a])
          got |= static_cast<std::uint8_t>((1u << a) & set.all);
      if (got == set.all) t3 = hal::monotonic_now_ns();
    }
  }
  return got;
}

/// The warm-up and measured cycles on absolute deadlines (see the top of this file): each moves
/// the drives along the swing about start, times the master's cycle and waits for the answers.
/// Reads o and cfg; fills r. Ends early on a transport error.
void run_cycles(co::CanopenMaster& m, TimedTransport& timed,
                hal::socketcan::SocketCanTransport& observer, const co::MasterConfig& cfg,
                const RttOptions& o, const AnswerSet& set, const hal::JointVector& start,
                Measurements& r) {
  const std::size_t total = o.warmup + o.cycles;
  const auto max_wait_ns = hal::ns_from_ms(o.max_wait_ms);
  bool prev_timeout = false;
  hal::CycleFeedback fb{};
  const double omega = 2.0 * std::numbers::pi / o.swing_period_s;
  const double dt = static_cast<double>(cfg.cycle_ns) * 1e-9;
  std::int64_t next = hal::monotonic_now_ns() + cfg.cycle_ns;
  std::printf("can-rtt: %zu drive(s) up on %s; %zu warm-up + %zu measured cycles of %.3f ms\n",
              set.count, o.iface.c_str(), o.warmup, o.cycles, o.cycle_ms);
  std::fflush(stdout);
  for (std::size_t k = 0; k < total; ++k) {
    hal::sleep_until_monotonic_ns(next);
    const std::int64_t woke = hal::monotonic_now_ns();
    const std::int64_t late = woke - next;
    r.late_max = std::max(r.late_max, late);
    if (late > cfg.cycle_ns) {  // re-anchor after a stall rather than bursting SYNCs
      ++r.late_wakeups;
      const std::int64_t missed = late / cfg.cycle_ns;
      r.skipped_releases += static_cast<std::uint64_t>(missed);
      next += missed * cfg.cycle_ns;
    }
    next += cfg.cycle_ns;

    // Late answers to an earlier SYNC still queued: not this cycle's.
    co::Frame f{};
    for (int i = 0; i < 64 && observer.receive(f) == hal::RxResult::Frame; ++i) ++r.stale;

    hal::JointVector q = start;
    const double s = o.swing_rad * (1.0 - std::cos(omega * static_cast<double>(k) * dt));
    for (std::size_t i = 0; i < hal::kAxes; ++i) q[i] += (i % 2 == 0) ? s : -s;

    const bool measured = k >= o.warmup;
    if (measured && r.real_first == 0) r.real_first = clock_ns(CLOCK_REALTIME);
    timed.arm();
    const std::int64_t t0 = hal::monotonic_now_ns();
    const hal::BusStatus st = m.cycle(q, fb);
    const std::int64_t t2 = hal::monotonic_now_ns();
    const std::int64_t t1 = timed.first_send_ns() >= 0 ? timed.first_send_ns() : t2;
    if (st == hal::BusStatus::TransportError) r.transport_error = true;
    if (st == hal::BusStatus::Fault) ++r.faults;

    std::int64_t t3 = -1;
    const std::uint8_t got = wait_for_answers(observer, cfg, set, t2 + max_wait_ns, t3);
    if (measured) {
      const std::size_t j = k - o.warmup;
      r.send[j] = t2 - t1;
      r.pre[j] = t1 - t0;
      if (got != set.all) {
        r.kind[j] = 1;
      } else if (prev_timeout) {
        r.kind[j] = 2;
      } else {
        r.rtt[j] = t3 - t1;
      }
      r.real_last = clock_ns(CLOCK_REALTIME);
    }
    prev_timeout = got != set.all;
    // The releases that passed while waiting are skipped, as an overrunning cycle would.
    const std::int64_t after = hal::monotonic_now_ns();
    for (std::int64_t i = 0; i <= max_wait_ns / cfg.cycle_ns + 1 && next <= after; ++i) {
      next += cfg.cycle_ns;
      ++r.skipped_waiting;
    }
    if (r.transport_error) break;
  }
}

/// The statistics of the complete cycles and the count of the others.
struct Summary {
  Stats rtt, send, pre;  ///< [us]
  std::size_t timeouts = 0, excluded = 0;
};

/// Summarises r's complete cycles (timeouts and the cycles excluded after one apart).
Summary summarise(const Measurements& r) {
  std::vector<std::int64_t> ok_rtt, ok_send, ok_pre;
  Summary s;
  for (std::size_t j = 0; j < r.kind.size(); ++j) {
    if (r.kind[j] == 1) ++s.timeouts;
    if (r.kind[j] == 2) ++s.excluded;
    if (r.kind[j] != 0) continue;
    ok_rtt.push_back(r.rtt[j]);
    ok_send.push_back(r.send[j]);
    ok_pre.push_back(r.pre[j]);
  }
  s.rtt = stats_us(ok_rtt);
  s.send = stats_us(ok_send);
  s.pre = stats_us(ok_pre);
  return s;
}

/// The summary's two lines on stdout.
void print_summary(const Summary& s, const Measurements& r) {
  const Stats &sr = s.rtt, &ss = s.send, &sp = s.pre;
  std::printf(
      "can-rtt: round trip us: p50 %.1f p99 %.1f p99.9 %.1f max %.1f (%zu cycles; %zu timeouts, "
      "%zu excluded after one)\n",
      sr.p50, sr.p99, sr.p999, sr.max, sr.n, s.timeouts, s.excluded);
  std::printf(
      "can-rtt: writes us: p50 %.1f p99 %.1f max %.1f; before the first write: p50 %.1f max %.1f; "
      "wake-up late max %.1f us\n",
      ss.p50, ss.p99, ss.max, sp.p50, sp.max, static_cast<double>(r.late_max) / 1e3);
}

/// --samples: one line per measured cycle to path. False (perror) when it cannot be written.
bool write_samples(const std::string& path, const Measurements& r) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return std::perror(path.c_str()), false;
  std::fprintf(f, "# rtt_ns send_ns pre_ns per measured cycle; rtt -1: timeout, 0: excluded\n");
  for (std::size_t j = 0; j < r.kind.size(); ++j)
    std::fprintf(f, "%lld %lld %lld\n",
                 r.kind[j] == 1   ? -1LL
                 : r.kind[j] == 2 ? 0LL
                                  : static_cast<long long>(r.rtt[j]),
                 static_cast<long long>(r.send[j]), static_cast<long long>(r.pre[j]));
  std::fclose(f);
  return true;
}

/// --json: the run's options, counters, statistics and the master's bus counters c to path.
/// False (perror) when it cannot be written.
bool write_json(const std::string& path, const RttOptions& o, const co::MasterConfig& cfg,
                std::size_t nf, bool fifo, const Measurements& r, const Summary& s,
                const hal::BusCounters& c) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return std::perror(path.c_str()), false;
  std::fprintf(f,
               "{\n  \"tool\": \"can-rtt\",\n  \"iface\": \"%s\",\n  \"drives\": %zu,\n"
               "  \"frames_out_per_cycle\": %zu,\n  \"frames_back_per_cycle\": %zu,\n"
               "  \"cycle_ns\": %lld,\n  \"warmup_cycles\": %zu,\n  \"cycles\": %zu,\n"
               "  \"timeouts\": %zu,\n  \"excluded_after_timeout\": %zu,\n"
               "  \"stale_tpdo1\": %llu,\n  \"late_wakeups\": %llu,\n"
               "  \"skipped_releases\": %llu,\n  \"skipped_while_waiting\": %llu,\n"
               "  \"max_wait_ns\": %lld,\n  \"wakeup_late_max_us\": %.1f,\n"
               "  \"sched_fifo\": %s,\n  \"priority\": %d,\n  \"cpu\": %d,\n"
               "  \"fault_cycles\": %llu,\n  \"transport_error\": %s,\n"
               "  \"realtime_first_ns\": %lld,\n  \"realtime_last_ns\": %lld,\n  ",
               o.iface.c_str(), nf, nf + 1, nf, static_cast<long long>(cfg.cycle_ns), o.warmup,
               o.cycles, s.timeouts, s.excluded, static_cast<unsigned long long>(r.stale),
               static_cast<unsigned long long>(r.late_wakeups),
               static_cast<unsigned long long>(r.skipped_releases),
               static_cast<unsigned long long>(r.skipped_waiting),
               static_cast<long long>(hal::ns_from_ms(o.max_wait_ms)),
               static_cast<double>(r.late_max) / 1e3, fifo ? "true" : "false", o.priority, o.cpu,
               static_cast<unsigned long long>(r.faults), r.transport_error ? "true" : "false",
               static_cast<long long>(r.real_first), static_cast<long long>(r.real_last));
  print_stats(f, "rtt_us", s.rtt);
  std::fprintf(f, ",\n  ");
  print_stats(f, "send_us", s.send);
  std::fprintf(f, ",\n  ");
  print_stats(f, "pre_us", s.pre);
  std::fprintf(f,
               ",\n  \"bus\": {\"frames_sent\": %llu, \"frames_unsent\": %llu, "
               "\"frames_received\": %llu, \"rx_dropped\": %llu, \"tpdo_missing\": %llu, "
               "\"heartbeat_losses\": %llu}\n}\n",
               static_cast<unsigned long long>(c.frames_sent),
               static_cast<unsigned long long>(c.frames_unsent),
               static_cast<unsigned long long>(c.frames_received),
               static_cast<unsigned long long>(c.rx_dropped),
               static_cast<unsigned long long>(c.tpdo_missing),
               static_cast<unsigned long long>(c.heartbeat_losses));
  std::fclose(f);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  RttOptions o;
  if (const auto exit = parse_options(argc, argv, o)) return *exit;
  const co::MasterConfig cfg = master_config(o);
  const AnswerSet set = answer_set(cfg);
  if (o.cpu >= 0) pin_to_cpu(o.cpu);

  static hal::socketcan::SocketCanTransport sock;
  if (!open_master_socket(sock, cfg, o.iface)) return 2;
  static TimedTransport timed(sock);
  static hal::MonotonicClock clock;
  static co::CanopenMaster m(timed, clock, cfg);  // static: large, lives for the program
  // The observer: a second raw socket on the same interface. SocketCAN delivers every frame
  // sent on the interface to every other socket bound to it, so it sees the drives' TPDO1s
  // exactly as the master's own socket does, and can block on them without touching the master.
  hal::socketcan::SocketCanTransport observer;
  if (const auto s =
          observer.open(o.iface.c_str(), std::span<const can_filter>(set.filters, set.count), 0);
      s != hal::socketcan::OpenStatus::Ok) {
    std::fprintf(stderr, "can-rtt: observer socket on %s: %s\n", o.iface.c_str(),
                 hal::socketcan::to_string(s));
    return 2;
  }
  if (const hal::BusStatus v = m.validate(); v != hal::BusStatus::Ok) {
    std::fprintf(stderr, "can-rtt: %s: %s\n", hal::to_string(v), m.failure());
    return 2;
  }
  const bool fifo = o.priority > 0 && arcsym::tools::request_realtime("can-rtt", o.priority);
  hal::JointVector start{};
  if (!bring_up(m, observer, start)) return 2;

  // Everything that allocates happens here; the loop only writes into these.
  Measurements r(o.cycles);
  run_cycles(m, timed, observer, cfg, o, set, start, r);
  m.disable();

  const Summary s = summarise(r);
  const hal::BusCounters c = m.counters();
  print_summary(s, r);
  if (!o.samples_path.empty() && !write_samples(o.samples_path, r)) return 2;
  if (!o.json_path.empty() && !write_json(o.json_path, o, cfg, set.count, fifo, r, s, c)) return 2;
  return (r.transport_error || r.faults > 0) ? 1 : 0;
}
