#include "fault_campaign.hpp"

#include <linux/can/error.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "arcsym/firmware/cycle_loop.hpp"
#include "arcsym/firmware/weld_controller.hpp"
#include "arcsym/hal/sim/sim_drive_bus.hpp"
#include "arcsym/kinematics/initial_configuration.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"

namespace arcsym::faults {

using firmware::ControllerState;
using firmware::StopReason;

const char* to_string(FaultType t) {
  switch (t) {
    case FaultType::node_silent:
      return "node silent";
    case FaultType::tpdo_loss:
      return "TPDO loss";
    case FaultType::delayed_frames:
      return "delayed frames";
    case FaultType::emcy:
      return "EMCY";
    case FaultType::bus_off:
      return "bus-off";
    case FaultType::transport:
      return "transport gone";
    case FaultType::following_error:
      return "following error";
    case FaultType::host_disconnect:
      return "host disconnects";
    case FaultType::host_stops_reading:
      return "host stops reading";
    case FaultType::underrun:
      return "path underrun";
    case FaultType::count_:
      break;
  }
  return "?";
}

namespace {

/// Draws from the seed with the generator's output only (the standard fixes mt19937_64's
/// sequence; its distributions are the library's own), so a seed means the same run anywhere.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : g_(seed) {}
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(g_() >> 11) * 0x1.0p-53;
  }
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(g_() % n); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }

 private:
  std::mt19937_64 g_;
};

struct Fault {
  FaultType type = FaultType::tpdo_loss;
  std::uint64_t cycle = 0;  ///< injected before this cycle's exchange (1-based)
  std::size_t axis = 0;
  std::uint32_t param = 0;  ///< rate per million, delay cycles, EMCY code, cycles, feed rate in %
  bool fired = false;
};

/// The weld: samples in the base frame, made on demand (the host streams them).
struct Weld {
  bool pipe_bride = true;
  PipeBride path;
  double tau0 = 0.0;  ///< path parameter of the first sample
  Vec3 seam_dir = Vec3::UnitX();
  double seam_speed = 0.0;  ///< m/s
  std::uint32_t samples = 0;
  Pose placement;
  double dt = 0.004;
  double tau = 0.0;  ///< path parameter (pipe-bride) or arc length (seam) of the next sample
  std::uint32_t next = 0;

  /// Sample k, the speed ramped up from rest over the first second (as a real weld and
  /// weldctl's own feeder do, so the first cycles keep the acceleration limits).
  PathSample sample() {
    const double t = next * dt, ramp_s = 1.0;
    const double speed = t >= ramp_s ? 1.0 : 0.5 - 0.5 * std::cos(std::numbers::pi * t / ramp_s);
    PathSample s;
    if (pipe_bride) {
      s = pipe_bride_sample(path, tau0 + tau);
      s.twist *= speed;
      tau += speed * dt;
    } else {
      s = pipe_bride_sample(path, tau0);
      s.pose.p += tau * seam_dir;
      s.twist.setZero();
      s.twist.tail<3>() = speed * seam_speed * seam_dir;
      tau += speed * seam_speed * dt;
    }
    ++next;
    return to_base_frame(placement, s);
  }
};

std::string format(const char* fmt, auto... args) {
  char text[400];
  std::snprintf(text, sizeof text, fmt, args...);
  return text;
}

bool drive_side(FaultType t) {
  return t == FaultType::node_silent || t == FaultType::emcy || t == FaultType::bus_off ||
         t == FaultType::transport;
}

bool host_side(FaultType t) {
  return t == FaultType::host_disconnect || t == FaultType::host_stops_reading ||
         t == FaultType::underrun;
}

StopReason fault_reason(FaultType t) {
  switch (t) {
    case FaultType::node_silent:
      return StopReason::heartbeat_lost;
    case FaultType::emcy:
      return StopReason::drive_fault;
    default:
      return StopReason::bus_error;
  }
}

constexpr std::uint16_t kEmcyCodes[] = {0x2310, 0x3210, 0x4310, 0x5530, 0x7121, 0x8611, 0xFF00};

}  // namespace

SeedResult run_seed(std::uint64_t seed, bool verbose) {
  SeedResult res;
  res.seed = seed;
  Draw draw(seed);

  firmware::WeldctlConfig cfg;
  const double dt = cfg.controller.dt;
  const Controller core = make_controller(controller_config(cfg));

  // The weld: the pipe-bride at a random speed and start, or a straight seam (a sampled file
  // path) from a point of it; the start must be reachable, as the intake demands.
  Weld weld;
  weld.dt = dt;
  weld.placement = cfg.placement;
  weld.pipe_bride = draw.chance(0.7);
  weld.path.period_s = draw.uniform(56.0, 280.0);
  weld.samples = 300 + draw.below(3200);
  Vec7 start = Vec7::Zero();
  Vec7 seed_theta;
  seed_theta << cfg.cell.home, 0.0;
  bool reachable = false;
  for (int attempt = 0; attempt < 8 && !reachable; ++attempt) {
    weld.tau0 = attempt == 7 ? 0.0 : draw.uniform(0.0, weld.path.period_s);
    const IkResult ik =
        solve_initial_configuration(core, weld.sample().pose, seed_theta);  // sample 0
    weld.next = 0;
    weld.tau = 0.0;
    reachable = ik.converged;
    start = ik.theta;
  }
  if (!weld.pipe_bride) {
    const double a = draw.uniform(0.0, 2.0 * std::numbers::pi);
    weld.seam_dir = Vec3(std::cos(a), std::sin(a), draw.uniform(-0.3, 0.3)).normalized();
    weld.seam_speed = draw.uniform(0.002, 0.01);
  }
  res.weld = weld.pipe_bride ? format("pipe-bride, %u samples, period %.1f s, start %.2f s",
                                      weld.samples, weld.path.period_s, weld.tau0)
                             : format("seam, %u samples, %.1f mm/s from the pipe-bride at %.2f s",
                                      weld.samples, weld.seam_speed * 1e3, weld.tau0);

  // The rig: the real controller and cycle exchange on simulated drives.
  hal::sim::SimConfig sc;
  for (std::size_t i = 0; i < 6; ++i) {
    sc.joints[i] = cfg.cell.drives[i].encoder;
    sc.node_ids[i] = cfg.cell.drives[i].node_id;
    sc.initial_rad[i] = cfg.cell.home(static_cast<int>(i));
  }
  sc.cycle_ns = static_cast<std::int64_t>(dt * 1e9 + 0.5);
  sc.consumer_heartbeat_ms = cfg.bus.timing.heartbeat_timeout_ms;
  auto ring = std::make_unique<firmware::WeldPathRing>();
  auto log = std::make_unique<firmware::WeldLogRing>();
  firmware::CommandMailbox mailbox;
  auto bus = std::make_unique<hal::sim::SimDriveBus>(sc);
  if (bus->bring_up() != hal::BusStatus::Ok) {
    res.ok = false;
    res.failure = "bring-up failed";
    return res;
  }
  firmware::WeldController ctl(cfg, *ring, mailbox, *log);
  {
    hal::CycleFeedback fb0;
    bus->cycle(sc.initial_rad, fb0);
    ctl.enable(fb0);
  }
  firmware::CycleExchange exchange(*bus, ctl);

  // The schedule of faults, over the run as planned (approach, then the path).
  const std::uint32_t approach = firmware::approach_cycles(cfg, cfg.cell.home, start.head<6>());
  const std::uint64_t planned = approach + weld.samples + 2;
  std::vector<Fault> faults;
  const std::uint32_t n_faults = draw.chance(0.1) ? 0 : 1 + draw.below(3);
  for (std::uint32_t f = 0; f < n_faults; ++f) {
    Fault x;
    x.type = static_cast<FaultType>(draw.below(kFaultTypes));
    x.cycle = 1 + draw.below(static_cast<std::uint32_t>(planned + planned / 10));
    x.axis = draw.below(6);
    switch (x.type) {
      case FaultType::tpdo_loss:
        x.param = 10'000 + draw.below(490'000);
        break;
      case FaultType::delayed_frames:
        x.param = 1 + draw.below(hal::sim::SimDriveBus::kMaxDelayCycles);
        break;
      case FaultType::emcy:
        x.param = kEmcyCodes[draw.below(std::size(kEmcyCodes))];
        break;
      case FaultType::host_stops_reading:
        x.param = 10 + draw.below(500);  // cycles until the intake's send buffer is full
        break;
      case FaultType::underrun:
        x.param = 30 + draw.below(66);  // samples per 100 cycles
        break;
      default:
        break;
    }
    ++res.faults[static_cast<std::size_t>(x.type)];
    faults.push_back(x);
  }
  std::sort(faults.begin(), faults.end(),
            [](const Fault& a, const Fault& b) { return a.cycle < b.cycle; });
  if (verbose) {
    std::printf("seed %llu: %s, approach %u cycles\n", static_cast<unsigned long long>(seed),
                res.weld.c_str(), approach);
    for (const Fault& x : faults)
      std::printf("  cycle %llu: %s (axis %zu, %u)\n", static_cast<unsigned long long>(x.cycle),
                  to_string(x.type), x.axis, x.param);
  }

  // The host: streams the weld into the ring ahead of the cycle, at most `lead` samples ahead
  // (how far the host and the intake's flow control keep the ring filled), START once that much
  // is loaded.
  const std::uint32_t lead = 50 + draw.below(firmware::WeldPathRing::capacity() / 2);
  res.weld += format(", streamed %u samples ahead", lead);
  std::uint32_t fed = 0;
  double feed_rate = 2.0, feed_credit = 0.0;  // samples per cycle
  std::int64_t feed_ends_at = -1;             // cycle the stream ends (host gone)
  bool feeding = true;
  const auto feed = [&](double budget) {
    std::uint32_t pushed = 0;
    while (feeding && fed < weld.samples && pushed < budget && ring->size() < lead) {
      const bool last = fed + 1 == weld.samples;
      ring->push({weld.sample(), fed, last});
      ++fed;
      ++pushed;
    }
  };
  feed(lead);
  mailbox.post({firmware::Command::start, weld.samples, 1, start});

  // What the checks remember.
  const firmware::JointBand band =
      firmware::command_band(cfg.cell.model.limits, cfg.supervision.limit_margin_rad);
  const firmware::SupervisionLimits& lim = cfg.supervision;
  Vec6 prev_t, prev_rate = Vec6::Zero();
  for (int i = 0; i < 6; ++i) prev_t(i) = exchange.targets()[static_cast<std::size_t>(i)];
  ControllerState prev_state = ctl.status().state;
  std::int64_t stop_started = -1, stop_bound = 0;
  std::int64_t fault_at = -1;
  std::int64_t hard_due = -1;  ///< cycle by which a drive-side fault must have put it in fault
  FaultType first_hard = FaultType::count_;
  std::int64_t first_hard_cycle = -1;
  std::int64_t first_following_cause = -1;  ///< stall or delay: may cause following error
  std::int64_t first_host_cause = -1;
  bool host_stop_posted = false;
  std::vector<firmware::LogRecord> stops;
  const std::uint32_t hb_cycles =
      static_cast<std::uint32_t>(std::ceil(cfg.bus.timing.heartbeat_timeout_ms * 1e-3 / dt)) + 1;

  const auto fail = [&](std::uint64_t k, const std::string& what) {
    if (!res.ok) return;
    res.ok = false;
    res.failure = format("cycle %llu: %s", static_cast<unsigned long long>(k), what.c_str());
  };

  const std::uint64_t cap = approach + 3ULL * weld.samples + 2000;
  std::uint64_t quiet_until = 0;
  std::uint64_t k = 0;
  for (k = 1; k <= cap && res.ok; ++k) {
    // Faults due before this cycle.
    for (Fault& x : faults) {
      if (x.fired || x.cycle != k) continue;
      x.fired = true;
      const auto kk = static_cast<std::int64_t>(k);
      switch (x.type) {
        case FaultType::node_silent:
          bus->inject_heartbeat_loss(x.axis);
          break;
        case FaultType::tpdo_loss:
          bus->set_tpdo_loss(x.param, seed * 7919 + k);
          break;
        case FaultType::delayed_frames:
          bus->set_feedback_delay(x.param);
          if (first_following_cause < 0) first_following_cause = kk;
          break;
        case FaultType::emcy:
          bus->inject_fault(x.axis, static_cast<std::uint16_t>(x.param), 0x01);
          break;
        case FaultType::bus_off:
          bus->inject_bus_error(CAN_ERR_BUSOFF);
          break;
        case FaultType::transport:
          bus->fail_transport();
          break;
        case FaultType::following_error:
          bus->inject_stall(x.axis);
          if (first_following_cause < 0) first_following_cause = kk;
          break;
        case FaultType::host_disconnect:
          feeding = false;
          break;
        case FaultType::host_stops_reading:
          if (feed_ends_at < 0) feed_ends_at = kk + x.param;
          break;
        case FaultType::underrun:
          feed_rate = std::min(feed_rate, x.param / 100.0);
          break;
        case FaultType::count_:
          break;
      }
      if (host_side(x.type) && first_host_cause < 0) first_host_cause = kk;
      if (drive_side(x.type) && fault_at < 0) {
        const std::int64_t due = kk + (x.type == FaultType::node_silent ? hb_cycles : 0);
        if (hard_due < 0 || due < hard_due) {
          hard_due = due;
          first_hard = x.type;
          first_hard_cycle = kk;
        }
      }
      quiet_until = std::max<std::uint64_t>(quiet_until, k + hb_cycles + 5);
    }
    if (feed_ends_at >= 0 && static_cast<std::int64_t>(k) >= feed_ends_at) feeding = false;
    // The intake, its streaming client gone before the last sample, stops the run (host lost)
    // as soon as the mailbox takes it, rather than letting the ring run dry.
    if (!feeding && fed < weld.samples && !host_stop_posted &&
        ctl.status().state == ControllerState::running)
      host_stop_posted =
          mailbox.post({firmware::Command::stop, 0, 2, Vec7::Zero(), StopReason::host_lost});
    feed_credit = std::min(feed_credit + feed_rate, 64.0);
    const std::uint32_t before = fed;
    feed(std::floor(feed_credit));
    feed_credit -= fed - before;

    exchange.step(static_cast<std::int64_t>(k) * sc.cycle_ns);
    const firmware::ControllerStatus& st = ctl.status();
    firmware::LogRecord r;
    while (log->pop(r))
      if (r.kind == firmware::LogKind::stop) {
        stops.push_back(r);
        if (r.a < kReasons) ++res.stops[r.a];
      }

    // Commands: band, velocity, acceleration (while the drives follow), held in fault.
    Vec6 t;
    for (int i = 0; i < 6; ++i) t(i) = exchange.targets()[static_cast<std::size_t>(i)];
    const Vec6 rate = (t - prev_t) / dt;
    for (int i = 0; i < 6; ++i) {
      const double out_now = std::max(band.lo(i) - t(i), t(i) - band.hi(i));
      const double out_prev = std::max(band.lo(i) - prev_t(i), prev_t(i) - band.hi(i));
      if (out_now > 0.0 && out_now >= out_prev)
        fail(k, format("joint %d commanded %.6f rad, %.3g rad beyond its band [%.6f, %.6f]", i + 1,
                       t(i), out_now, band.lo(i), band.hi(i)));
      if (out_now <= 0.0) res.min_band_margin_rad = std::min(res.min_band_margin_rad, -out_now);
      const double vr = std::abs(rate(i)) / lim.max_velocity(i);
      res.max_velocity_ratio = std::max(res.max_velocity_ratio, vr);
      if (vr > 1.0 + 1e-9)
        fail(k, format("joint %d commanded at %.4f rad/s, beyond its limit %.4f", i + 1, rate(i),
                       lim.max_velocity(i)));
    }
    const bool following = st.state != ControllerState::fault;
    if (following && prev_state != ControllerState::fault) {
      for (int i = 0; i < 6; ++i) {
        const double ar = std::abs(rate(i) - prev_rate(i)) / dt / lim.max_acceleration(i);
        res.max_accel_ratio = std::max(res.max_accel_ratio, ar);
        if (ar > 1.0 + 1e-9)
          fail(k, format("joint %d commanded an acceleration of %.4f rad/s^2 (state %s), beyond "
                         "its limit %.4f",
                         i + 1, (rate(i) - prev_rate(i)) / dt, firmware::to_string(st.state),
                         lim.max_acceleration(i)));
      }
    }
    if (prev_state == ControllerState::fault && st.state == ControllerState::fault && t != prev_t)
      fail(k, "the commands moved while in fault");
    if (prev_state == ControllerState::fault && st.state != ControllerState::fault)
      fail(k, format("left fault for %s without a reset", firmware::to_string(st.state)));

    // Stops: a controlled stop comes to rest within its bound; a fault quick-stops the drives.
    if (st.state == ControllerState::stopping && prev_state != ControllerState::stopping) {
      stop_started = static_cast<std::int64_t>(k);
      const double v = prev_rate.cwiseAbs().maxCoeff();
      stop_bound =
          static_cast<std::int64_t>(std::ceil(v / (lim.stop_deceleration * dt) + 1e-9)) + 2;
    }
    if (stop_started >= 0 && st.state != ControllerState::stopping) {
      const std::int64_t used = static_cast<std::int64_t>(k) - stop_started;
      res.max_stop_ratio =
          std::max(res.max_stop_ratio, static_cast<double>(used) / static_cast<double>(stop_bound));
      if (st.state != ControllerState::idle && st.state != ControllerState::fault)
        fail(k, format("a controlled stop ended in state %s", firmware::to_string(st.state)));
      stop_started = -1;
    }
    if (stop_started >= 0 && static_cast<std::int64_t>(k) - stop_started > stop_bound)
      fail(k, format("a controlled stop still not at rest after %lld cycles",
                     static_cast<long long>(stop_bound)));
    if (prev_state == ControllerState::fault && fault_at == static_cast<std::int64_t>(k) - 1) {
      for (std::size_t i = 0; i < 6; ++i) {
        const hal::canopen::Cia402State s = bus->axis_state(i);
        if (s != hal::canopen::Cia402State::QuickStopActive &&
            s != hal::canopen::Cia402State::Fault)
          fail(k, format("drive %zu not quick-stopped a cycle after the fault (state %d)", i + 1,
                         static_cast<int>(s)));
      }
    }
    if (st.state == ControllerState::fault && fault_at < 0) {
      fault_at = static_cast<std::int64_t>(k);
      if (hard_due >= 0) {
        res.max_detect_cycles =
            std::max(res.max_detect_cycles, static_cast<std::uint32_t>(k - first_hard_cycle));
      }
    }
    if (hard_due >= 0 && fault_at < 0 && static_cast<std::int64_t>(k) > hard_due)
      fail(k, format("%s at cycle %lld not in fault by cycle %lld", to_string(first_hard),
                     static_cast<long long>(first_hard_cycle), static_cast<long long>(hard_due)));

    prev_t = t;
    prev_rate = st.state == ControllerState::fault ? Vec6::Zero() : rate;
    prev_state = st.state;
    const bool at_rest = st.state == ControllerState::idle || st.state == ControllerState::fault;
    const bool all_fired =
        std::all_of(faults.begin(), faults.end(), [](const Fault& x) { return x.fired; });
    if (at_rest && k > approach && (all_fired || st.state == ControllerState::fault) &&
        k > quiet_until)
      break;
  }
  res.cycles = k;
  const firmware::ControllerStatus& st = ctl.status();
  if (res.ok && st.state != ControllerState::idle && st.state != ControllerState::fault)
    fail(k, format("the run did not end: state %s after %llu cycles", firmware::to_string(st.state),
                   static_cast<unsigned long long>(k)));

  // The reasons: every stop logged has a cause in the schedule (or is the supervisor refusing a
  // command), the fault named is the first one that took effect.
  for (const firmware::LogRecord& r : stops) {
    if (!res.ok) break;
    const auto why = static_cast<StopReason>(r.a);
    const auto at = static_cast<std::int64_t>(r.cycle);
    switch (why) {
      case StopReason::path_complete:
        if (st.path_index != weld.samples)
          fail(r.cycle,
               format("path complete after %u of %u samples", st.path_index, weld.samples));
        break;
      case StopReason::path_underrun:
      case StopReason::host_lost:
        if (first_host_cause < 0 || at < first_host_cause)
          fail(r.cycle, format("%s while the host was streaming ahead", firmware::to_string(why)));
        break;
      case StopReason::operator_stop:
      case StopReason::none:
        fail(r.cycle, format("stop reason %s with no cause", firmware::to_string(why)));
        break;
      case StopReason::following_error:
        if (first_following_cause < 0 || at < first_following_cause)
          fail(r.cycle, "following error with no stalled axis or delayed feedback");
        break;
      case StopReason::drive_fault:
      case StopReason::heartbeat_lost:
      case StopReason::bus_error:
        if (first_hard_cycle < 0 || at < first_hard_cycle)
          fail(r.cycle, format("%s with no drive-side fault", firmware::to_string(why)));
        else if (why != fault_reason(first_hard) &&
                 !(first_following_cause >= 0 && first_following_cause <= at))
          fail(r.cycle, format("stop reason %s, but the first fault was %s",
                               firmware::to_string(why), to_string(first_hard)));
        else if (why == StopReason::bus_error &&
                 st.fault_code != (first_hard == FaultType::bus_off ? CAN_ERR_BUSOFF : 0))
          fail(r.cycle, format("bus error reported with code 0x%x for %s", st.fault_code,
                               to_string(first_hard)));
        else if (why != StopReason::bus_error && st.fault_node == 0)
          fail(r.cycle, format("%s reported without its node", firmware::to_string(why)));
        break;
      default:  // the supervisor refusing a command: joint limit, velocity, ..., singularity
        break;
    }
  }
  if (res.ok && fault_at >= 0 &&
      std::none_of(stops.begin(), stops.end(), [&](const firmware::LogRecord& r) {
        return static_cast<StopReason>(r.a) == st.last_stop;
      }))
    fail(k, format("in fault, but no stop record names %s", firmware::to_string(st.last_stop)));
  if (res.ok && stops.empty() && st.state == ControllerState::idle && st.path_index == 0 &&
      st.last_token != 0)
    fail(k, "the run ended without a stop record");
  return res;
}

}  // namespace arcsym::faults
