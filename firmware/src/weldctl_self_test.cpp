#include "weldctl_self_test.hpp"

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <thread>

#include "arcsym/firmware/weld_controller.hpp"
#include "arcsym/kinematics/initial_configuration.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"
#include "weldctl_bus.hpp"

namespace arcsym::firmware {

void print_self_test_failure(const char* reason) {
  char line[400];
  std::snprintf(line, sizeof line, "weldctl: self-test failed: %s", reason);
  for (char* c = line; *c; ++c)
    if (static_cast<unsigned char>(*c) < 0x20) *c = ' ';
  std::printf("%s\n", line);
  std::fflush(stdout);
}

namespace app {

namespace {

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

}  // namespace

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

bool pipe_bride_start(const WeldctlConfig& cfg, Vec7& out) {
  const Controller core = make_controller(controller_config(cfg));
  Vec7 seed;
  seed << cfg.cell.home, 0.0;
  const IkResult ik = solve_initial_configuration(
      core, to_base_frame(cfg.placement, pipe_bride_sample(PipeBride{}, 0.0)).pose, seed);
  out = ik.theta;
  return ik.converged;
}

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

}  // namespace app
}  // namespace arcsym::firmware
