// weldctl: the cycle executive. Start-up (may allocate): configuration, bus-load check, drive
// bring-up, memory lock, threads. Then the hard-timed cycle on its own SCHED_FIFO thread, the
// path intake and the log writer on ordinary threads, until SIGINT/SIGTERM or --cycles.
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "arcsym/firmware/config_file.hpp"
#include "arcsym/firmware/cycle_loop.hpp"
#include "arcsym/firmware/realtime_setup.hpp"
#include "arcsym/firmware/weldctl_app.hpp"
#include "arcsym/hal/bus_load.hpp"
#include "arcsym/hal/sim/sim_drive_bus.hpp"
#include "arcsym/hal/socketcan/socketcan_drive_bus.hpp"

using namespace arcsym;
using namespace arcsym::firmware;

namespace {

std::atomic<bool> g_quit{false};
extern "C" void on_signal(int) {
  g_quit.store(true);
}

struct Args {
  const char* config = nullptr;
  bool check_config = false;
  bool sim = false;
  std::uint64_t cycles = 0;
  bool bench = false;
  double period_us = 0.0;
  double duration_s = 10.0;
  int cpu = -2;       // -2: from the configuration
  int priority = -1;  // -1: from the configuration
  const char* json = nullptr;
  const char* record = nullptr;
  bool exit_after_run = false;
  double self_test_s = 0.0;           // > 0: --self-test
  double self_test_deadline_s = 0.0;  // > 0: --self-test-deadline
};

/// The last command-line error, for the self-test's verdict line.
char g_arg_error[256] = "";

/// Prints a command-line error and keeps its text; returns false.
__attribute__((format(printf, 1, 2))) bool arg_error(const char* fmt, ...) {
  std::va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(g_arg_error, sizeof g_arg_error, fmt, ap);
  va_end(ap);
  std::fprintf(stderr, "weldctl: error: %s\n", g_arg_error);
  return false;
}

/// --self-test anywhere on the command line (for the verdict line of an early failure).
bool self_test_asked(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--self-test")) return true;
  return false;
}

void usage(FILE* f) {
  std::fputs(
      "usage: weldctl --config FILE [--check-config] [--sim] [--cycles N]\n"
      "       weldctl --config FILE [--sim] --self-test [SECONDS]\n"
      "       weldctl --bench-cycle [--config FILE] [--period-us P] [--duration-s S]\n"
      "               [--cpu C] [--priority N] [--json OUT]\n"
      "  --config FILE    weldctl.toml (controller, limits, supervision, bus, server, ...)\n"
      "  --check-config   validate the file and the bus load, then exit\n"
      "  --sim            in-process simulated drives instead of the configured CAN interface\n"
      "  --cycles N       stop after N cycles (default: run until SIGINT/SIGTERM; a run in\n"
      "                   progress is stopped first, reason shutdown)\n"
      "  --record FILE    write the executed trajectory (commanded and actual joints) as CSV\n"
      "  --exit-after-run exit once a path run has ended (tests, the demo)\n"
      "  --self-test [SECONDS]\n"
      "                   post-update health check (default 2 s, 0.1 to 60): bring the drives up\n"
      "                   as a normal run does, then without the path intake move them from where\n"
      "                   they are to the pipe-bride start at the configured placement, follow\n"
      "                   the streamed pipe-bride for SECONDS, stop, and wait for idle, within a\n"
      "                   deadline. Prints one line 'weldctl: self-test passed: ...' (exit 0) or\n"
      "                   'weldctl: self-test failed: REASON' on stdout; exit 5 if the controller\n"
      "                   entered fault, 6 for any other self-test failure (2, 3, 4 as ever)\n"
      "  --self-test-deadline S\n"
      "                   the self-test's deadline in seconds (1 to 3600) instead of its own\n"
      "  --bench-cycle    timing run: the real cycle following a streamed pipe-bride path on\n"
      "                   simulated drives; histograms of wake-up latency and compute time\n",
      f);
}

bool parse_args(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const char* s = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        arg_error("%s needs a value", name);
        return nullptr;
      }
      return argv[++i];
    };
    auto number = [&](const char* name, double& out) {
      const char* v = value(name);
      if (!v) return false;
      char* end = nullptr;
      out = std::strtod(v, &end);
      if (end == v || *end != '\0') {
        arg_error("%s: '%s' is not a number", name, v);
        return false;
      }
      return true;
    };
    double d = 0.0;
    if (!std::strcmp(s, "--config")) {
      if (!(a.config = value(s))) return false;
    } else if (!std::strcmp(s, "--check-config")) {
      a.check_config = true;
    } else if (!std::strcmp(s, "--sim")) {
      a.sim = true;
    } else if (!std::strcmp(s, "--cycles")) {
      if (!number(s, d) || d < 1) return false;
      a.cycles = static_cast<std::uint64_t>(d);
    } else if (!std::strcmp(s, "--bench-cycle")) {
      a.bench = true;
    } else if (!std::strcmp(s, "--period-us")) {
      if (!number(s, a.period_us) || a.period_us < 100 || a.period_us > 100000) {
        arg_error("--period-us must be in [100, 100000]");
        return false;
      }
    } else if (!std::strcmp(s, "--duration-s")) {
      if (!number(s, a.duration_s) || a.duration_s <= 0) return false;
    } else if (!std::strcmp(s, "--cpu")) {
      if (!number(s, d)) return false;
      a.cpu = static_cast<int>(d);
    } else if (!std::strcmp(s, "--priority")) {
      if (!number(s, d) || d < 1 || d > 99) return false;
      a.priority = static_cast<int>(d);
    } else if (!std::strcmp(s, "--record")) {
      if (!(a.record = value(s))) return false;
    } else if (!std::strcmp(s, "--exit-after-run")) {
      a.exit_after_run = true;
    } else if (!std::strcmp(s, "--self-test")) {
      a.self_test_s = 2.0;
      // The value is optional: a following word that is a number is it.
      if (i + 1 < argc) {
        char* end = nullptr;
        const double v = std::strtod(argv[i + 1], &end);
        if (end != argv[i + 1] && *end == '\0') {
          a.self_test_s = v;
          ++i;
        }
      }
      if (!(a.self_test_s >= 0.1 && a.self_test_s <= 60.0)) {
        arg_error("--self-test SECONDS must be in [0.1, 60]");
        return false;
      }
    } else if (!std::strcmp(s, "--self-test-deadline")) {
      if (!number(s, d) || d < 1 || d > 3600) return false;
      a.self_test_deadline_s = d;
    } else if (!std::strcmp(s, "--json")) {
      if (!(a.json = value(s))) return false;
    } else if (!std::strcmp(s, "-h") || !std::strcmp(s, "--help")) {
      usage(stdout);
      std::exit(0);
    } else {
      arg_error("unknown argument '%s' (see weldctl --help)", s);
      return false;
    }
  }
  if (!a.config && !a.bench) {
    arg_error("--config FILE is required (see weldctl --help)");
    return false;
  }
  if (a.self_test_s > 0.0 && (a.bench || a.check_config || a.cycles || a.exit_after_run)) {
    arg_error(
        "--self-test does not go with --bench-cycle, --check-config, --cycles or "
        "--exit-after-run");
    return false;
  }
  if (a.self_test_deadline_s > 0.0 && !(a.self_test_s > 0.0)) {
    arg_error("--self-test-deadline goes with --self-test only");
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!parse_args(argc, argv, args)) {
    if (self_test_asked(argc, argv)) {
      char why[300];
      std::snprintf(why, sizeof why, "bad command line: %s",
                    g_arg_error[0] ? g_arg_error : "see weldctl --help");
      print_self_test_failure(why);
    }
    return 2;
  }

  WeldctlConfig cfg;
  if (args.config) {
    ConfigResult r = load_config_file(args.config);
    if (!r.ok) {
      std::fprintf(stderr, "weldctl: configuration rejected: %s\n", r.error.c_str());
      if (args.self_test_s > 0.0)
        print_self_test_failure(("configuration rejected: " + r.error).c_str());
      return 2;
    }
    cfg = r.config;
  }
  if (args.bench || args.sim) cfg.bus.interface = "sim";
  if (args.period_us > 0) cfg.controller.dt = args.period_us * 1e-6;
  if (args.cpu != -2) cfg.cpu = args.cpu;
  if (args.priority > 0) cfg.priority = args.priority;

  AppOptions opts;
  opts.max_cycles = args.cycles;
  opts.check_only = args.check_config;
  opts.bench = args.bench;
  opts.bench_duration_s = args.duration_s;
  opts.json_out = args.json ? args.json : "";
  opts.record_csv = args.record ? args.record : "";
  opts.exit_after_run = args.exit_after_run;
  opts.self_test_s = args.self_test_s;
  opts.self_test_deadline_s = args.self_test_deadline_s;

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return run_weldctl(cfg, opts, g_quit);
}
