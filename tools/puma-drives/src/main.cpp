// puma-drives: six emulated CiA 402 joint drives on a SocketCAN interface, and optionally the
// welding power source (a CiA 401 style I/O node) beside them.
//
//   puma-drives --iface vcan0 [--nodes 1-6] [--initial-rad a,b,c,d,e,f] [--control PATH]
//               [--power-source NODE [--ignition-ms MS]]
//               [--silence N] [--drop P] [--delay-ms D] [--fault N:CODE]
//               [--at SECONDS:COMMAND]... [--duration SECONDS] [--seed S]
//               [--rt-priority N] [-v]
//   puma-drives --send PATH "COMMAND"     (talk to a running emulator's control socket)
//
// Commands: silence N | resume N | drop P | delay MS | fault N CODE | clear | status, and for
// the power source arc no-ignite | arc lose | arc fault CODE (hex) | arc clear.
// --at times count from the first SYNC the emulator sees, so a test can say "1.5 s into the
// motion" without knowing how long bring-up took.
//
// --power-source NODE emulates the power source at that node id (1..127, none of the cell's
// drives); --ignition-ms is its delay from trigger to established arc (default 120 ms).
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "arcsym/cell/cell_file.hpp"
#include "arcsym/hal/canopen/cob_id.hpp"
#include "arcsym/hal/clock.hpp"
#include "arcsym/hal/socketcan/socketcan_transport.hpp"
#include "arcsym/tools/cli_options.hpp"
#include "arcsym/tools/number_list.hpp"
#include "arcsym/tools/tool_realtime.hpp"
#include "puma_drives/drive_set.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

/// An --at command: COMMAND at_s after the first SYNC.
struct Scheduled {
  double at_s;
  std::string command;
  bool done = false;
};

/// --send: sends cmd to the control socket at path and prints the reply. Returns the exit
/// status: 0 when the reply begins with "ok", 1 for another reply, 2 when none came.
int send_command(const std::string& path, const std::string& cmd) {
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return perror("socket"), 2;
  // Autobind to an abstract address so the emulator can answer.
  sockaddr_un me{};
  me.sun_family = AF_UNIX;
  if (bind(fd, reinterpret_cast<sockaddr*>(&me), sizeof(sa_family_t)) != 0)
    return perror("bind"), 2;
  sockaddr_un to{};
  to.sun_family = AF_UNIX;
  std::snprintf(to.sun_path, sizeof to.sun_path, "%s", path.c_str());
  if (sendto(fd, cmd.data(), cmd.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to) < 0)
    return perror("sendto"), 2;
  pollfd p{fd, POLLIN, 0};
  if (poll(&p, 1, 2000) <= 0)
    return std::fprintf(stderr, "puma-drives: no reply from %s\n", path.c_str()), 2;
  char buf[4096];
  const ssize_t n = recv(fd, buf, sizeof buf - 1, 0);
  close(fd);
  if (n < 0) return perror("recv"), 2;
  buf[n] = '\0';
  std::printf("%s\n", buf);
  return std::strncmp(buf, "ok", 2) == 0 ? 0 : 1;
}

/// Binds the non-blocking control socket at path (an old one there is removed); -1 on failure
/// (errno says why).
int open_control(const std::string& path) {
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.size() >= sizeof a.sun_path) return -1;
  std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
  unlink(path.c_str());
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

/// puma-drives's command line.
struct EmulatorOptions {
  std::string iface, control_path, send_path, send_cmd, cell_file;
  std::vector<std::uint8_t> nodes;  ///< empty: all of the cell's drives
  std::vector<double> initial;      ///< empty: the cell's home (or 0)
  std::vector<int> silence;
  std::vector<std::string> faults, at_args;
  double drop = 0.0, delay_ms = 0.0, duration = 0.0;
  std::uint64_t seed = 1;
  bool verbose = false;
  int rt_priority = 0;
  bool power_source_given = false;  ///< --power-source was on the command line
  int power_source = 0;
  unsigned ignition_ms = puma_drives::PowerSourceConfig{}.ignition_ms;
};

/// Parses argv into o. nullopt: go on; otherwise the exit status (0 after --help, 2 after a
/// refusal, reported on stderr).
std::optional<int> parse_options(int argc, char** argv, EmulatorOptions& o) {
  CLI::App app{
      "puma-drives: six emulated CiA 402 joint drives (CANopen, CSP) on SocketCAN, and "
      "optionally a welding power source (CiA 401 I/O node)"};
  app.add_option("--iface", o.iface, "CAN interface (e.g. vcan0)");
  app.add_option("--cell", o.cell_file,
                 "cell file: emulate the drives it describes (node ids, encoder scaling, speed "
                 "and position limits, PDO layout, identity) resting at its home pose; default "
                 "the Puma's drives at zero (a URDF cell must be resolved first: weldpath cell "
                 "resolve)");
  arcsym::tools::add_nodes_option(app, o.nodes, 127,
                                  "node ids to emulate, of the cell's: list and ranges, e.g. 1-6 "
                                  "or 1,3,5 (default: all six)");
  arcsym::tools::add_numbers_option(
      app, "--initial-rad", o.initial, 6,
      "initial joint angles, 6 comma-separated radians (default: the cell's home, or 0)");
  app.add_option("--control", o.control_path, "UNIX datagram control socket path");
  CLI::Option* ps = app.add_option(
      "--power-source", o.power_source,
      "also emulate the welding power source (CiA 401 I/O node) at this node id, 1..127");
  app.add_option("--ignition-ms", o.ignition_ms,
                 "the power source's delay from trigger to established arc in ms (default 120)")
      ->check(CLI::Range(0u, puma_drives::kMaxIgnitionMs))
      ->needs(ps);
  app.add_option("--silence", o.silence, "node that never answers (repeatable)");
  app.add_option("--drop", o.drop, "fraction of outgoing frames to drop")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--delay-ms", o.delay_ms, "delay every TPDO by this many ms")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--fault", o.faults, "raise a fault at start-up: N:CODE (repeatable)");
  app.add_option("--at", o.at_args, "SECONDS:COMMAND, run COMMAND that long after the first SYNC");
  app.add_option("--duration", o.duration, "exit after this many seconds (0: run until signalled)");
  app.add_option("--seed", o.seed, "seed of the frame-drop generator");
  app.add_option("--rt-priority", o.rt_priority,
                 "run SCHED_FIFO at this priority (1..99) with locked memory, like the separate "
                 "hardware a drive is")
      ->check(CLI::Range(0, 99));
  app.add_flag("-v,--verbose", o.verbose, "log NMT/state changes and commands to stderr");
  app.add_option("--send", o.send_path,
                 "send a command to the control socket at PATH and print the reply");
  app.add_option("command", o.send_cmd, "the command for --send");
  if (const auto exit = arcsym::tools::parse_command_line(app, argc, argv, "puma-drives"))
    return exit;
  o.power_source_given = ps->count() > 0;
  return std::nullopt;
}

/// The emulator's configuration from the options: the cell's drives (the Puma's without --cell),
/// the nodes, start positions and power source asked for, and the --at schedule. Fills cfg
/// (all but the seed), cell_name and schedule. nullopt: go on; otherwise the exit status (2: the
/// cell cannot be read; kUsageExit: a refused option), with the reason on stderr.
std::optional<int> configure(const EmulatorOptions& o, puma_drives::EmulatorConfig& cfg,
                             std::string& cell_name, std::vector<Scheduled>& schedule) {
  // Without --cell: the emulated Puma's drives as they leave the factory (at zero, no software
  // position limits until the master writes 0x607D).
  cell_name = "puma560-torch";
  if (!o.cell_file.empty()) {
    arcsym::cell::CellResult r = arcsym::cell::load_cell_file(o.cell_file);
    if (!r.ok) {
      std::fprintf(stderr, "puma-drives: %s\n", r.error.c_str());
      return 2;
    }
    puma_drives::apply_cell(r.cell, cfg);
    cell_name = r.cell.name;
  }
  try {
    if (!o.nodes.empty()) cfg.nodes = o.nodes;
    for (std::uint8_t id : cfg.nodes)
      if (std::find(cfg.node_ids.begin(), cfg.node_ids.end(), id) == cfg.node_ids.end())
        throw CLI::ValidationError("--nodes", "node " + std::to_string(id) + " is none of cell " +
                                                  cell_name + "'s drives");
    if (!o.initial.empty()) std::copy(o.initial.begin(), o.initial.end(), cfg.initial_rad.begin());
    if (o.power_source_given) {
      if (o.power_source < 1 || o.power_source > 127)
        throw CLI::ValidationError(
            "--power-source", "node id " + std::to_string(o.power_source) + " is outside 1..127");
      cfg.power_source.node_id = static_cast<std::uint8_t>(o.power_source);
      cfg.power_source.ignition_ms = o.ignition_ms;
      const std::string why = puma_drives::power_source_problem(cfg);
      if (!why.empty())
        throw CLI::ValidationError("--power-source", why + " (cell " + cell_name + ")");
    }
    for (const std::string& a : o.at_args) {
      const std::size_t colon = a.find(':');
      if (colon == std::string::npos) throw CLI::ValidationError("--at", "expects SECONDS:COMMAND");
      schedule.push_back({arcsym::tools::parse_numbers(a.substr(0, colon), 1, "--at SECONDS")[0],
                          a.substr(colon + 1)});
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "puma-drives: error: %s (see puma-drives --help)\n", e.what());
    return arcsym::tools::kUsageExit;
  }
  return std::nullopt;
}

/// The hardware acceptance filter: NMT, SYNC, RPDO1 / SDO requests of the served nodes (the
/// drives and the power source), and heartbeats (the drives' consumers watch the master's,
/// 0x1016). The drives' own frames do not come back: the socket does not receive what it sent.
std::vector<can_filter> acceptance_filters(const puma_drives::EmulatorConfig& cfg) {
  std::vector<can_filter> filters;
  const canid_t mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  filters.push_back({arcsym::hal::canopen::kNmtCobId, mask});
  filters.push_back({arcsym::hal::canopen::kSyncCobId, mask});
  filters.push_back({arcsym::hal::canopen::kHeartbeatBase, 0x780 | CAN_EFF_FLAG | CAN_RTR_FLAG});
  std::vector<std::uint8_t> served = cfg.nodes;
  if (cfg.power_source.node_id != 0) served.push_back(cfg.power_source.node_id);
  for (std::uint8_t id : served) {
    filters.push_back({arcsym::hal::canopen::rpdo1_cob_id(id), mask});
    filters.push_back({arcsym::hal::canopen::sdo_rx_cob_id(id), mask});
  }
  return filters;
}

/// Powers the nodes on at start with the injections of the command line (silence, drop, delay,
/// the start-up faults, each fault's reply on stderr), then says on stderr what runs where.
void power_on(puma_drives::DriveSet& set, const EmulatorOptions& o, const std::string& cell_name,
              int ctl, std::int64_t start) {
  for (int n : o.silence) set.command("silence " + std::to_string(n), start);
  if (o.drop > 0.0) set.command("drop " + std::to_string(o.drop), start);
  if (o.delay_ms > 0.0) set.command("delay " + std::to_string(o.delay_ms), start);
  set.power_on(start);
  for (const std::string& f : o.faults) {
    std::string c = f;
    std::replace(c.begin(), c.end(), ':', ' ');
    std::fprintf(stderr, "puma-drives: %s\n", set.command("fault " + c, start).c_str());
  }
  std::fprintf(stderr, "puma-drives: cell %s\n", cell_name.c_str());
  std::fprintf(stderr, "puma-drives: %zu node(s) on %s%s%s\n", set.nodes().size(), o.iface.c_str(),
               ctl >= 0 ? ", control " : "", ctl >= 0 ? o.control_path.c_str() : "");
  if (const puma_drives::PowerSourceNode* p = set.power_source())
    std::fprintf(stderr, "puma-drives: power source at node %u, ignition %u ms\n", p->id(),
                 p->ignition_ms());
}

/// The emulator's sockets and what its loop keeps between passes.
struct EmulatorLoop {
  puma_drives::DriveSet& set;
  arcsym::hal::socketcan::SocketCanTransport& can;
  int ctl = -1;                  ///< the control socket, or -1
  std::int64_t first_sync = -1;  ///< when the first SYNC came (the --at times' origin), or -1
  std::uint64_t unsent = 0;      ///< frames the socket did not take
  std::vector<puma_drives::Cia402State> last_state;  ///< --verbose: each node's state last seen
  bool last_arc = false, last_fault = false;         ///< --verbose: the power source's, last seen
};

/// Sends every frame of the nodes due at now; counts the ones the socket refuses in l.unsent.
void send_due(EmulatorLoop& l, std::int64_t now) {
  arcsym::hal::canopen::Frame f{};
  while (l.set.pop_due(now, f))
    if (l.can.send(f) != arcsym::hal::TxResult::Sent) ++l.unsent;
}

/// Hands the frames waiting on the bus (at most 512) to the nodes, each at its own arrival time
/// as hardware would see it, and sends their due answers; notes the first SYNC in l.first_sync.
void serve_bus(EmulatorLoop& l) {
  arcsym::hal::canopen::Frame f{};
  for (int i = 0; i < 512 && l.can.receive(f) == arcsym::hal::RxResult::Frame; ++i) {
    const std::int64_t now = arcsym::hal::monotonic_now_ns();
    if (l.first_sync < 0 && (f.can_id & CAN_SFF_MASK) == arcsym::hal::canopen::kSyncCobId)
      l.first_sync = now;
    l.set.on_frame(f, now);
    send_due(l, now);
  }
}

/// Runs the commands waiting on the control socket (at most 16) and answers each sender that
/// has an address; --verbose logs each on stderr.
void serve_control(EmulatorLoop& l, bool verbose) {
  char buf[512];
  sockaddr_un from{};
  for (int i = 0; i < 16; ++i) {
    socklen_t fl = sizeof from;
    const ssize_t n =
        recvfrom(l.ctl, buf, sizeof buf - 1, 0, reinterpret_cast<sockaddr*>(&from), &fl);
    if (n <= 0) break;
    buf[n] = '\0';
    const std::string reply = l.set.command(buf, arcsym::hal::monotonic_now_ns());
    if (verbose) std::fprintf(stderr, "puma-drives: control '%s' -> %s\n", buf, reply.c_str());
    if (fl > sizeof(sa_family_t))
      sendto(l.ctl, reply.data(), reply.size(), 0, reinterpret_cast<sockaddr*>(&from), fl);
  }
}

/// Runs the --at commands due at now (once the first SYNC came), each with its reply on stderr.
void run_schedule(EmulatorLoop& l, std::vector<Scheduled>& schedule, std::int64_t now) {
  for (Scheduled& s : schedule) {
    if (s.done || l.first_sync < 0 || now < l.first_sync + static_cast<std::int64_t>(s.at_s * 1e9))
      continue;
    s.done = true;
    std::fprintf(stderr, "puma-drives: at %.3f s: %s -> %s\n", s.at_s, s.command.c_str(),
                 l.set.command(s.command, now).c_str());
  }
}

/// --verbose: logs on stderr each node's state change and the power source's arc changes since
/// the last pass.
void log_changes(EmulatorLoop& l) {
  for (std::size_t i = 0; i < l.set.nodes().size(); ++i) {
    const auto& d = l.set.nodes()[i];
    if (d.state() != l.last_state[i])
      std::fprintf(stderr, "puma-drives: node %u -> %s\n", d.id(),
                   arcsym::hal::canopen::to_string(d.state()));
    l.last_state[i] = d.state();
  }
  if (const puma_drives::PowerSourceNode* p = l.set.power_source()) {
    if (p->established() != l.last_arc || p->fault() != l.last_fault)
      std::fprintf(stderr, "puma-drives: power source %u: arc %s%s\n", p->id(),
                   p->established() ? "established" : "off", p->fault() ? ", fault" : "");
    l.last_arc = p->established();
    l.last_fault = p->fault();
  }
}

/// The emulator's loop until a signal or --duration after start: waits for a frame, a control
/// command or the next deadline (the nodes' own, an --at command's, at most 50 ms), serves them,
/// and lets the nodes' time run on.
void run_emulator(EmulatorLoop& l, const EmulatorOptions& o, std::vector<Scheduled>& schedule,
                  std::int64_t start) {
  while (!g_stop) {
    std::int64_t now = arcsym::hal::monotonic_now_ns();
    if (o.duration > 0.0 && now - start > static_cast<std::int64_t>(o.duration * 1e9)) break;
    std::int64_t wake = std::min(l.set.next_deadline_ns(), now + 50'000'000);
    for (const Scheduled& s : schedule)
      if (!s.done && l.first_sync >= 0)
        wake = std::min(wake, l.first_sync + static_cast<std::int64_t>(s.at_s * 1e9));
    const std::int64_t wait = std::max<std::int64_t>(0, wake - now);
    pollfd p[2] = {{l.can.fd(), POLLIN, 0}, {l.ctl, POLLIN, 0}};
    timespec ts{static_cast<time_t>(wait / 1'000'000'000), static_cast<long>(wait % 1'000'000'000)};
    ppoll(p, l.ctl >= 0 ? 2 : 1, &ts, nullptr);

    serve_bus(l);
    if (l.ctl >= 0) serve_control(l, o.verbose);
    now = arcsym::hal::monotonic_now_ns();
    run_schedule(l, schedule, now);
    l.set.tick(now);
    send_due(l, now);
    if (o.verbose) log_changes(l);
  }
}

}  // namespace

int main(int argc, char** argv) {
  EmulatorOptions o;
  if (const auto exit = parse_options(argc, argv, o)) return *exit;
  if (!o.send_path.empty()) return send_command(o.send_path, o.send_cmd);
  if (o.iface.empty()) {
    std::fprintf(stderr, "puma-drives: error: --iface is required (see puma-drives --help)\n");
    return arcsym::tools::kUsageExit;
  }

  puma_drives::EmulatorConfig cfg;
  std::string cell_name;
  std::vector<Scheduled> schedule;
  if (const auto exit = configure(o, cfg, cell_name, schedule)) return *exit;
  cfg.seed = o.seed;
  puma_drives::DriveSet set(cfg);

  arcsym::hal::socketcan::SocketCanTransport can;
  const std::vector<can_filter> filters = acceptance_filters(cfg);
  const auto os = can.open(o.iface.c_str(), filters, 0);
  if (os != arcsym::hal::socketcan::OpenStatus::Ok) {
    std::fprintf(stderr, "puma-drives: %s: %s (%s)\n", o.iface.c_str(),
                 arcsym::hal::socketcan::to_string(os), std::strerror(can.last_errno()));
    return 2;
  }
  int ctl = -1;
  if (!o.control_path.empty() && (ctl = open_control(o.control_path)) < 0) {
    std::fprintf(stderr, "puma-drives: cannot bind control socket %s: %s\n", o.control_path.c_str(),
                 std::strerror(errno));
    return 2;
  }
  if (o.rt_priority > 0) arcsym::tools::request_realtime("puma-drives", o.rt_priority);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  const std::int64_t start = arcsym::hal::monotonic_now_ns();
  power_on(set, o, cell_name, ctl, start);
  EmulatorLoop loop{set, can, ctl,
                    -1,  0,   std::vector<puma_drives::Cia402State>(set.nodes().size())};
  run_emulator(loop, o, schedule, start);
  std::printf("%s\n", set.command("status", arcsym::hal::monotonic_now_ns()).c_str());
  std::printf("frames in %llu out %llu unsent %llu dropped-by-injection %llu\n",
              static_cast<unsigned long long>(set.counters().frames_in),
              static_cast<unsigned long long>(set.counters().frames_out),
              static_cast<unsigned long long>(loop.unsent),
              static_cast<unsigned long long>(set.counters().dropped_injected));
  if (ctl >= 0) unlink(o.control_path.c_str());
  return 0;
}
