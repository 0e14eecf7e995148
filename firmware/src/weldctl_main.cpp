// weldctl: the cycle executive. Start-up (may allocate): configuration, bus-load check, drive
// bring-up, memory lock, threads. Then the hard-timed cycle on its own SCHED_FIFO thread, the
// path intake and the log writer on ordinary threads, until SIGINT/SIGTERM or --cycles.
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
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
};

void usage(FILE* f) {
  std::fputs(
      "usage: weldctl --config FILE [--check-config] [--sim] [--cycles N]\n"
      "       weldctl --bench-cycle [--config FILE] [--period-us P] [--duration-s S]\n"
      "               [--cpu C] [--priority N] [--json OUT]\n"
      "  --config FILE    weldctl.toml (controller, limits, supervision, bus, server, ...)\n"
      "  --check-config   validate the file and the bus load, then exit\n"
      "  --sim            in-process simulated drives instead of the configured CAN interface\n"
      "  --cycles N       stop after N cycles (default: run until SIGINT/SIGTERM)\n"
      "  --record FILE    write the executed trajectory (commanded and actual joints) as CSV\n"
      "  --exit-after-run exit once a path run has ended (tests, the demo)\n"
      "  --bench-cycle    timing run: the real cycle following a streamed pipe-bride path on\n"
      "                   simulated drives; histograms of wake-up latency and compute time\n",
      f);
}

bool parse_args(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const char* s = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "weldctl: error: %s needs a value\n", name);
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
        std::fprintf(stderr, "weldctl: error: %s: '%s' is not a number\n", name, v);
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
        std::fprintf(stderr, "weldctl: error: --period-us must be in [100, 100000]\n");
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
    } else if (!std::strcmp(s, "--json")) {
      if (!(a.json = value(s))) return false;
    } else if (!std::strcmp(s, "-h") || !std::strcmp(s, "--help")) {
      usage(stdout);
      std::exit(0);
    } else {
      std::fprintf(stderr, "weldctl: error: unknown argument '%s' (see weldctl --help)\n", s);
      return false;
    }
  }
  if (!a.config && !a.bench) {
    std::fprintf(stderr, "weldctl: error: --config FILE is required (see weldctl --help)\n");
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!parse_args(argc, argv, args)) return 2;

  WeldctlConfig cfg;
  if (args.config) {
    ConfigResult r = load_config_file(args.config);
    if (!r.ok) {
      std::fprintf(stderr, "weldctl: configuration rejected: %s\n", r.error.c_str());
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

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return run_weldctl(cfg, opts, g_quit);
}
