#include "send_command.hpp"

#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cell_option.hpp"
#include "client.hpp"
#include "controller_cell.hpp"
#include "path_files.hpp"
#include "program_file.hpp"
#include "program_path.hpp"
#include "status_command.hpp"

namespace weldpath {

namespace proto = arcsym::firmware::protocol;
using proto::MsgType;

namespace {

// Ctrl-C during a run must stop the robot, not just the client: the first one sends STOP and
// waits for the run's end, a second one leaves at once (the default action, restored).
volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void on_interrupt(int) {
  g_interrupted = 1;
  std::signal(SIGINT, SIG_DFL);
}

/// Progress on stderr: one line rewritten in place on a terminal, a line per 10 % in a log.
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(isatty(fileno(stderr)) != 0) {}
  void update(const proto::StatusMessage& m) {
    if (quiet_) return;
    const auto& s = m.status;
    const double total = s.path_length > 0 ? s.path_length : 0.0;
    const double frac = total > 0 ? std::min(1.0, s.path_index / total) : 0.0;
    if (tty_) {
      char bar[31];
      const int fill = static_cast<int>(frac * 30);
      for (int i = 0; i < 30; ++i) bar[i] = i < fill ? '#' : '-';
      bar[30] = '\0';
      std::fprintf(stderr, "\r[%s] %5.1f%% %u/%u %-8s tip err %.1e m  ", bar, 100 * frac,
                   s.path_index, s.path_length, arcsym::firmware::to_string(s.state),
                   s.position_error_m);
      dirty_ = true;
    } else {
      const int step = static_cast<int>(frac * 10);
      if (step <= last_step_) return;
      last_step_ = step;
      std::fprintf(stderr, "progress %3d%% %u/%u %s\n", step * 10, s.path_index, s.path_length,
                   arcsym::firmware::to_string(s.state));
    }
    std::fflush(stderr);
  }
  void done() {
    if (dirty_) std::fprintf(stderr, "\n");
    dirty_ = false;
  }

 private:
  bool quiet_, tty_;
  bool dirty_ = false;
  int last_step_ = -1;
};

/// The session: frames in, with TELEMETRY folded into the progress display and the credit.
class Session {
 public:
  Session(IntakeClient& c, Progress& p) : c_(c), progress_(p) {}

  /// The next frame that is not TELEMETRY (throws after timeout_ms of silence); with
  /// `telemetry`, a TELEMETRY frame is returned too (after its credit is taken).
  Frame next(int timeout_ms, bool telemetry = false) {
    Frame f;
    int silent_ms = 0;
    for (;;) {
      // Short waits, so an interrupt is acted on within 100 ms.
      if (g_interrupted && !stop_sent) {
        stop_sent = true;
        progress_.done();
        std::fprintf(stderr, "weldpath: interrupted: stopping the robot (Ctrl-C again to leave)\n");
        c_.send(MsgType::stop, proto::Token{token});
      }
      if (!c_.receive(f, 100)) {
        silent_ms += 100;
        if (silent_ms >= timeout_ms)
          throw std::runtime_error("weldctl went silent for " + std::to_string(timeout_ms) + " ms");
        continue;
      }
      silent_ms = 0;
      if (f.type != MsgType::telemetry) return f;
      const auto m = f.as<proto::StatusMessage>();
      credit = m.credit;
      if (m.token == token && m.status.last_token != 0) progress_.update(m);  // our run only
      if (telemetry) return f;
    }
  }
  /// The answer to a request: ACK (returned) or ERROR (recorded, returns false).
  bool answer(int timeout_ms) {
    for (;;) {
      const Frame f = next(timeout_ms);
      if (f.type == MsgType::ack) {
        credit = f.as<proto::Ack>().credit;
        return true;
      }
      if (f.type == MsgType::error) {
        error = describe(f.as<proto::Error>());
        return false;
      }
      if (f.type == MsgType::run_end) {
        end = f.as<proto::StatusMessage>();
        ended = true;
        return false;
      }
    }
  }

  std::uint32_t token = 0;  ///< of our START: telemetry of earlier runs shows no progress
  bool stop_sent = false;   ///< after an interrupt
  std::uint32_t credit = 0;
  std::string error;
  bool ended = false;
  proto::StatusMessage end;

 private:
  IntakeClient& c_;
  Progress& progress_;
};

/// Streams the samples within the server's credit; START once the whole path is validated or
/// the ring is full. Returns false when the path is rejected before the run.
bool stream_samples(IntakeClient& c, Session& s, const std::vector<PathPoint>& samples, double dt,
                    std::uint32_t token,
                    const std::vector<arcsym::firmware::ArcSegment>& arcs = {}) {
  const auto n = static_cast<std::uint32_t>(samples.size());
  c.send(MsgType::path_begin, proto::PathBegin{n, dt});
  if (!s.answer(10000)) return false;
  if (!arcs.empty()) {
    if (arcs.size() > arcsym::firmware::kMaxArcSegments)
      throw std::runtime_error("the program has " + std::to_string(arcs.size()) +
                               " arc segments; weldctl takes at most " +
                               std::to_string(arcsym::firmware::kMaxArcSegments));
    proto::PathArc m;
    m.count = static_cast<std::uint16_t>(arcs.size());
    std::copy(arcs.begin(), arcs.end(), m.segments.begin());
    c.send(MsgType::path_arc, m);
    if (!s.answer(10000)) return false;
  }
  std::uint32_t sent = 0;
  bool started = false;
  auto start = [&] {
    if (g_interrupted) {
      s.error = "interrupted before the start";
      return false;
    }
    c.send(MsgType::start, proto::Token{token});
    started = true;
    return s.answer(10000);
  };
  proto::PathSamples b;
  while (sent < n) {
    if (g_interrupted) return started;  // before the start: nothing moves; after: STOP is sent
    if (s.credit == 0) {
      if (!started) {
        if (!start()) return false;
      } else {
        // Telemetry refreshes the credit as the ring drains: back to sending on the first one
        // (waiting for another kind of frame here left a path longer than the ring to underrun).
        const Frame f = s.next(10000, true);
        if (f.type == MsgType::error) s.error = describe(f.as<proto::Error>());
        if (f.type == MsgType::run_end) {
          s.end = f.as<proto::StatusMessage>();
          s.ended = true;
        }
        if (!s.error.empty() || s.ended) return started;
      }
      continue;
    }
    b.first = sent;
    b.count = static_cast<std::uint16_t>(
        std::min<std::uint32_t>({s.credit, n - sent, proto::kMaxSamplesPerBatch}));
    for (std::uint16_t k = 0; k < b.count; ++k) {
      const PathPoint& p = samples[sent + k];
      b.samples[k].p = {p.p.x(), p.p.y(), p.p.z()};
      b.samples[k].q = {p.q.x(), p.q.y(), p.q.z()};
    }
    c.send(MsgType::path_samples, b);
    sent += b.count;
    if (!s.answer(60000)) return started;
  }
  c.send_u32(MsgType::path_end, n);
  if (!s.answer(60000)) return started;
  if (!started && !start()) return false;
  return true;
}

}  // namespace

void add_send_command(CLI::App& app, SendArgs& a) {
  CLI::App* s = app.add_subcommand("send", "stream a weld path to weldctl and follow the run");
  s->add_option("--to", a.to, "weldctl's intake, HOST:PORT")->capture_default_str();
  s->add_option("--key", a.key,
                "the intake's key file (weldctl's server.key_file), for an authenticated intake");
  s->add_option("path,--path", a.path,
                "pipe-bride, a CSV file, an APT-CL file or a weld program (.toml)")
      ->capture_default_str();
  s->add_option("--cell", a.cell,
                "cell file to plan with; refused unless it is the cell weldctl runs (default: "
                "weldctl's own cell, fetched from it)");
  s->add_option("--period", a.period_s, "pipe-bride: one turn [s] (280 s is the paper's)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  s->add_option("--turns", a.turns, "pipe-bride: turns")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  s->add_option("--ramp-s", a.ramp_s,
                "speed ramps at start and end [s] (default: pipe-bride 0, files 0.5)");
  s->add_flag(
      "--retime", a.retime,
      "a file shorter than its ramps: run it slowed down until they fit (default: refuse it)");
  s->add_option("--speed", a.speed, "APT-CL travel speed [m/s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  s->add_option("--telemetry-ms", a.telemetry_ms, "telemetry period [ms]")
      ->check(CLI::Range(10, 10000))
      ->capture_default_str();
  s->add_flag("--quiet", a.quiet, "no progress bar");
}

int run_send(const SendArgs& a) {
  IntakeClient c(a.to, 5000, a.key);
  const proto::HelloAck hello = c.hello();
  // The cell weldctl runs, or --cell when it is that cell: a plan for another robot is refused
  // before anything is sent.
  const arcsym::cell::Cell cell = controller_cell(c, hello, a.cell);
  g_interrupted = 0;
  std::signal(SIGINT, on_interrupt);
  Progress progress(a.quiet);
  Session s(c, progress);
  c.send_u32(MsgType::telemetry_subscribe, static_cast<std::uint32_t>(a.telemetry_ms));
  if (!s.answer(5000)) throw std::runtime_error(s.error);
  // Non-zero and unlikely to repeat between runs: the status echoes it for our run only.
  const std::uint32_t token = static_cast<std::uint32_t>(::getpid()) | 0x80000000U;
  s.token = token;
  bool running = false;
  if (a.path == "pipe-bride") {
    proto::PathPipeBride m;
    m.period_s = a.period_s;
    m.turns = static_cast<std::uint32_t>(a.turns);
    m.ramp_s = a.ramp_s >= 0.0 ? a.ramp_s : 0.0;
    c.send(MsgType::path_pipe_bride, m);
    if (s.answer(60000)) {
      if (g_interrupted) {
        s.error = "interrupted before the start";
      } else {
        c.send(MsgType::start, proto::Token{token});
        running = s.answer(10000);
      }
    }
  } else if (is_program_file(a.path)) {
    // Planned as check and simulate plan it: the cell, weldctl's placement and cycle.
    arcsym::Pose placement;
    for (int i = 0; i < 3; ++i) placement.p(i) = hello.placement_p[static_cast<std::size_t>(i)];
    for (int i = 0; i < 9; ++i)
      placement.R(i / 3, i % 3) = hello.placement_R[static_cast<std::size_t>(i)];
    const PlanContext ctx = plan_context(cell, placement, hello.cycle_s);
    const LoadedProgram lp = load_program(a.path, ctx);
    if (!a.quiet)
      std::fprintf(stderr, "%s: %zu samples at %.4g ms\n", lp.description.c_str(),
                   lp.plan.samples.size(), hello.cycle_s * 1e3);
    running = stream_samples(c, s, lp.plan.samples, hello.cycle_s, token, arc_segments(lp.plan));
  } else {
    const Timing timing = file_timing(a.speed, a.ramp_s, a.retime);
    const LoadedPath lp = load_path_file(a.path, hello.cycle_s, timing);
    if (!a.quiet)
      std::fprintf(stderr, "%s: %zu samples at %.4g ms%s%s\n", lp.description.c_str(),
                   lp.samples.size(), hello.cycle_s * 1e3, lp.retimed.empty() ? "" : "; ",
                   lp.retimed.c_str());
    running = stream_samples(c, s, lp.samples, hello.cycle_s, token);
  }
  if (!running && !s.ended) {
    std::signal(SIGINT, SIG_DFL);
    progress.done();
    std::fprintf(stderr, "weldpath: path not started: %s\n", s.error.c_str());
    return 1;
  }
  // Follow the run to its end; a late rejection (streamed paths) arrives as an ERROR first.
  while (!s.ended) {
    const Frame f = s.next(30000);
    if (f.type == MsgType::error && s.error.empty()) s.error = describe(f.as<proto::Error>());
    if (f.type == MsgType::run_end) {
      s.end = f.as<proto::StatusMessage>();
      s.ended = true;
    }
  }
  std::signal(SIGINT, SIG_DFL);
  progress.update(s.end);
  progress.done();
  print_run_end(s.end);
  if (!s.error.empty())
    std::fprintf(stderr, "weldpath: the path was stopped while streaming: %s\n", s.error.c_str());
  return s.end.status.last_stop == arcsym::firmware::StopReason::path_complete && s.error.empty()
             ? 0
             : 1;
}

}  // namespace weldpath
