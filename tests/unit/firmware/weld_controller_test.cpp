// The state machine and supervisor on simulated drives: a path to its end, and every stop
// reason the cycle can give, each with its reaction (controlled stop or quick stop); the
// approach supervised as the path is; a bus failure as a bus error, through the real cycle loop.
#include <gtest/gtest.h>

#include <cmath>

#include <linux/can/error.h>

#include <atomic>
#include <memory>
#include <numbers>
#include <vector>

#include "arcsym/firmware/cycle_loop.hpp"
#include "arcsym/firmware/weld_controller.hpp"
#include "arcsym/hal/sim/sim_drive_bus.hpp"
#include "arcsym/kinematics/initial_configuration.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"

namespace arcsym::firmware {

// cycle_loop.cpp reads weldctl's heap counter (heap_counter.cpp, which needs weldctl's
// -Wl,--wrap link); the tests give it one that nothing counts into.
std::atomic<std::uint64_t> g_heap_calls{0};

namespace {

constexpr double kPi = std::numbers::pi;

struct Rig {
  WeldctlConfig cfg;
  std::unique_ptr<WeldPathRing> ring = std::make_unique<WeldPathRing>();
  CommandMailbox mailbox;
  WeldLogRing log;
  std::unique_ptr<hal::sim::SimDriveBus> bus;
  std::unique_ptr<WeldController> ctl;
  hal::JointVector targets{};
  bool quick_stopped = false;
  Vec7 start = Vec7::Zero();
  std::vector<hal::JointVector> published;  ///< the targets of every cycle run
  std::vector<std::uint32_t> path_cycles;   ///< status().path_cycles after each

  explicit Rig(WeldctlConfig c = {}, double tau = 0.0) : cfg(c) {
    hal::sim::SimConfig sc;
    for (std::size_t i = 0; i < 6; ++i) sc.initial_rad[i] = cfg.cell.home(static_cast<int>(i));
    sc.cycle_ns = static_cast<std::int64_t>(cfg.controller.dt * 1e9);
    sc.tau_s = tau;
    bus = std::make_unique<hal::sim::SimDriveBus>(sc);
    EXPECT_EQ(bus->bring_up(), hal::BusStatus::Ok);
    ctl = std::make_unique<WeldController>(cfg, *ring, mailbox, log);
    hal::CycleFeedback fb;
    for (std::size_t i = 0; i < 6; ++i) targets[i] = cfg.cell.home(static_cast<int>(i));
    bus->cycle(targets, fb);
    ctl->enable(fb);
  }

  /// Queue `n` pipe-bride samples (or fewer marked last) and post start.
  void start_pipe_bride(std::uint32_t n, std::uint32_t declared_length, bool mark_last = true) {
    const PipeBride p;
    const Controller core = make_controller(controller_config(cfg));
    Vec7 seed;
    seed << kPi / 2, -kPi / 3, kPi, 0, kPi / 3, 0, 0;
    const IkResult ik = solve_initial_configuration(core, pipe_bride_sample(p, 0).pose, seed);
    ASSERT_TRUE(ik.converged);
    start = ik.theta;
    for (std::uint32_t k = 0; k < n; ++k) {
      RingSample s{pipe_bride_sample(p, k * cfg.controller.dt), k, mark_last && k + 1 == n};
      ASSERT_TRUE(ring->push(s));
    }
    ASSERT_TRUE(mailbox.post({Command::start, declared_length, 7, start}));
  }

  void run(int cycles) {
    for (int k = 0; k < cycles; ++k) {
      hal::CycleFeedback fb;
      bus->cycle(targets, fb);
      hal::FaultEvent ev;
      const bool have = bus->next_fault(ev);
      const TickOutput out = ctl->tick(fb, have ? &ev : nullptr);
      if (out.quick_stop) {
        bus->quick_stop();
        quick_stopped = true;
      }
      targets = out.targets;
      published.push_back(targets);
      path_cycles.push_back(ctl->status().path_cycles);
    }
  }

  /// Largest |rate| and |acceleration| per joint of the published targets while approaching
  /// (the cycles before the first path cycle), from the rest before the start.
  void approach_motion(Vec6& max_rate, Vec6& max_accel) const {
    max_rate.setZero();
    max_accel.setZero();
    const double dt = cfg.controller.dt;
    Vec6 prev, rate = Vec6::Zero();
    for (int i = 0; i < 6; ++i) prev(i) = cfg.cell.home(i);
    for (std::size_t k = 0; k < published.size() && path_cycles[k] == 0; ++k) {
      Vec6 next;
      for (int i = 0; i < 6; ++i) next(i) = published[k][static_cast<std::size_t>(i)];
      const Vec6 r = (next - prev) / dt;
      max_rate = max_rate.cwiseMax(r.cwiseAbs());
      max_accel = max_accel.cwiseMax(((r - rate) / dt).cwiseAbs());
      rate = r;
      prev = next;
    }
  }

  /// The stop records the controller logged (the log is drained).
  std::vector<LogRecord> stops() {
    std::vector<LogRecord> out;
    LogRecord r;
    while (log.pop(r))
      if (r.kind == LogKind::stop) out.push_back(r);
    return out;
  }

  /// Run until idle or fault, at most `limit` cycles; returns cycles used.
  int run_until_rest(int limit) {
    for (int k = 0; k < limit; ++k) {
      run(1);
      const ControllerState s = ctl->status().state;
      if (s == ControllerState::idle || s == ControllerState::fault) return k + 1;
    }
    return limit;
  }

  ControllerState state() const { return ctl->status().state; }
  StopReason stop() const { return ctl->status().last_stop; }
};

TEST(WeldController, FollowsAPathToItsEndAndHolds) {
  Rig rig;
  rig.start_pipe_bride(2500, 2500);
  rig.run(1);
  EXPECT_EQ(rig.state(), ControllerState::running);
  const int used = rig.run_until_rest(20000);
  EXPECT_LT(used, 20000);
  EXPECT_EQ(rig.state(), ControllerState::idle);
  EXPECT_EQ(rig.stop(), StopReason::path_complete);
  EXPECT_EQ(rig.ctl->status().path_index, 2500u);
  EXPECT_LT(rig.ctl->status().max_position_error_m, 1e-6);
  EXPECT_FALSE(rig.quick_stopped);
  // Holding: the drives sit where the last command is, within one encoder count.
  rig.run(50);
  const auto& st = rig.ctl->status();
  for (int i = 0; i < 6; ++i) {
    const double count = 1.0 / hal::counts_per_radian(rig.cfg.cell.drives[i].encoder);
    EXPECT_NEAR(st.actual[i], st.theta[i], count) << "joint " << i + 1;
  }
}

TEST(WeldController, PublishesTheMarginsOfWhatItCommands) {
  // Every cycle of a run: the status's margin of each joint is its distance to the nearer limit
  // from the commanded position the status publishes beside it.
  WeldctlConfig cfg;
  Rig rig(cfg);
  rig.start_pipe_bride(300, 300);
  const JointLimits& l = cfg.cell.model.limits;
  for (int k = 0; k < 3000 && (k == 0 || rig.state() != ControllerState::idle); ++k) {
    rig.run(1);
    const ControllerStatus& st = rig.ctl->status();
    for (int i = 0; i < 6; ++i) {
      const double theta = st.theta[static_cast<std::size_t>(i)];
      ASSERT_EQ(st.margin[static_cast<std::size_t>(i)],
                std::min(theta - l.min(i), l.max(i) - theta))
          << "joint " << i + 1 << ", cycle " << k;
    }
  }
  EXPECT_EQ(rig.stop(), StopReason::path_complete) << to_string(rig.stop());
}

TEST(WeldController, StartIsRefusedUnlessIdle) {
  Rig rig;
  rig.start_pipe_bride(500, 500);
  rig.run(2);
  ASSERT_EQ(rig.state(), ControllerState::running);
  ASSERT_TRUE(rig.mailbox.post({Command::start, 10, 9, rig.start}));
  rig.run(1);
  EXPECT_EQ(rig.state(), ControllerState::running);
  LogRecord r;
  bool refused = false;
  while (rig.log.pop(r)) refused = refused || r.kind == LogKind::command_refused;
  EXPECT_TRUE(refused);
}

TEST(WeldController, OperatorStopRampsDownToIdle) {
  Rig rig;
  rig.start_pipe_bride(4000, 4000);
  rig.run(1500);
  ASSERT_EQ(rig.state(), ControllerState::running);
  ASSERT_TRUE(rig.mailbox.post({Command::stop, 0, 8, {}}));
  rig.run_until_rest(5000);
  EXPECT_EQ(rig.state(), ControllerState::idle);
  EXPECT_EQ(rig.stop(), StopReason::operator_stop);
  EXPECT_FALSE(rig.quick_stopped);
}

struct ReasonCase {
  const char* name;
  StopReason expected;
  bool quick;
};

class StopReasons : public ::testing::TestWithParam<ReasonCase> {};

TEST_P(StopReasons, EachReasonHasItsReaction) {
  const ReasonCase c = GetParam();
  WeldctlConfig cfg;
  double tau = 0.0;
  std::uint32_t pushed = 3000, declared = 3000;
  bool last = true;
  switch (c.expected) {
    case StopReason::joint_limit: {
      // Joint 1 boxed in to +-2 mrad around the path's start (and the robot starting there): the
      // path moves it further within a second.
      Rig probe;
      probe.start_pipe_bride(1, 1);
      const double m = cfg.supervision.limit_margin_rad + 0.002;
      cfg.controller.allowable_deviation = half_ranges(cfg.cell.model.limits);  // W stays
      cfg.cell.model.limits.min(0) = probe.start(0) - m;
      cfg.cell.model.limits.max(0) = probe.start(0) + m;
      cfg.cell.home = probe.start.head<6>();
      break;
    }
    case StopReason::velocity_limit:
    case StopReason::acceleration_limit: {
      // The path's own motion, so the robot starts at the path's start (no approach; the
      // approach's checks have tests of their own).
      Rig probe;
      probe.start_pipe_bride(1, 1);
      cfg.cell.home = probe.start.head<6>();
      if (c.expected == StopReason::velocity_limit)
        cfg.supervision.max_velocity.setConstant(1e-3);
      else
        cfg.supervision.max_acceleration.setConstant(1e-3);
      break;
    }
    case StopReason::singularity:
      cfg.controller.min_rcond = 0.99;
      break;
    case StopReason::following_error:
      tau = 0.5;  // sluggish drives
      cfg.supervision.max_following_error_rad = 1e-4;
      break;
    case StopReason::path_underrun:
      declared = 5000;
      last = false;
      break;
    default:
      break;
  }
  Rig rig(cfg, tau);
  rig.start_pipe_bride(pushed, declared, last);
  if (c.expected == StopReason::bad_sample) {
    // Replace the queue with one poisoned sample after a few good ones.
    rig.ring->clear();
    PathSample s = pipe_bride_sample(PipeBride{}, 0.0);
    for (std::uint32_t k = 0; k < 10; ++k) ASSERT_TRUE(rig.ring->push({s, k, false}));
    s.pose.p.x() = std::numeric_limits<double>::quiet_NaN();
    ASSERT_TRUE(rig.ring->push({s, 10, false}));
  }
  rig.run(400);  // approach plus a little path
  if (c.expected == StopReason::drive_fault) rig.bus->inject_fault(2, 0x8611, 0x21);
  if (c.expected == StopReason::heartbeat_lost) rig.bus->inject_heartbeat_loss(4);
  rig.run_until_rest(20000);
  EXPECT_EQ(rig.stop(), c.expected) << c.name << ": got " << to_string(rig.stop());
  EXPECT_EQ(rig.state(), c.quick ? ControllerState::fault : ControllerState::idle) << c.name;
  EXPECT_EQ(rig.quick_stopped, c.quick) << c.name;
  // The command never left the band.
  const JointBand band = command_band(cfg.cell.model.limits, cfg.supervision.limit_margin_rad);
  for (int i = 0; i < 6; ++i) {
    EXPECT_GE(rig.ctl->status().theta[i], band.lo(i) - 1e-12) << c.name;
    EXPECT_LE(rig.ctl->status().theta[i], band.hi(i) + 1e-12) << c.name;
  }
  if (c.expected == StopReason::drive_fault) {
    EXPECT_EQ(rig.ctl->status().fault_node, 3);
    EXPECT_EQ(rig.ctl->status().fault_code, 0x8611);
  }
  if (c.expected == StopReason::heartbeat_lost) {
    EXPECT_EQ(rig.ctl->status().fault_node, 5);
  }
  if (c.expected == StopReason::velocity_limit || c.expected == StopReason::acceleration_limit) {
    EXPECT_GT(rig.ctl->status().path_cycles, 0u) << c.name << ": not the path's own motion";
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllReasons, StopReasons,
    ::testing::Values(ReasonCase{"joint_limit", StopReason::joint_limit, false},
                      ReasonCase{"velocity", StopReason::velocity_limit, false},
                      ReasonCase{"acceleration", StopReason::acceleration_limit, false},
                      ReasonCase{"singularity", StopReason::singularity, false},
                      ReasonCase{"underrun", StopReason::path_underrun, false},
                      ReasonCase{"bad_sample", StopReason::bad_sample, false},
                      ReasonCase{"following", StopReason::following_error, true},
                      ReasonCase{"drive_fault", StopReason::drive_fault, true},
                      ReasonCase{"heartbeat", StopReason::heartbeat_lost, true}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace arcsym::firmware

namespace arcsym::firmware {
namespace {

// --- The approach (the cosine move from where the drives are to the path's start) is
// supervised as the path is: joint band, velocity, acceleration.

TEST(Approach, FasterThanTheVelocityLimitStopsDuringTheApproach) {
  // The approach peaks at approach_speed (0.5 rad/s) on joint 6, which moves furthest; the
  // limits allow 0.3 (a configuration file may not say so, but the cycle must not rely on it).
  WeldctlConfig cfg;
  cfg.supervision.max_velocity.setConstant(0.3);
  Rig rig(cfg);
  rig.start_pipe_bride(500, 500);
  const std::uint32_t planned = approach_cycles(cfg, cfg.cell.home, rig.start.head<6>());
  rig.run_until_rest(20000);
  const ControllerStatus& st = rig.ctl->status();
  EXPECT_EQ(rig.stop(), StopReason::velocity_limit) << to_string(rig.stop());
  EXPECT_EQ(rig.state(), ControllerState::idle);  // a controlled stop
  EXPECT_FALSE(rig.quick_stopped);
  EXPECT_EQ(st.path_cycles, 0u) << "the stop came after the approach";
  EXPECT_GT(st.approach_cycles, 0u);
  EXPECT_LT(st.approach_cycles, planned);
  // No published command moved a joint faster than its limit (the offending one was held back).
  Vec6 rate, accel;
  rig.approach_motion(rate, accel);
  for (int i = 0; i < 6; ++i)
    EXPECT_LE(rate(i), cfg.supervision.max_velocity(i) + 1e-9) << "joint " << i + 1;
  // The log says it happened during the approach.
  bool logged = false;
  for (const LogRecord& r : rig.stops())
    logged = logged || (static_cast<StopReason>(r.a) == StopReason::velocity_limit &&
                        r.phase == RunPhase::approach);
  EXPECT_TRUE(logged);
}

TEST(Approach, ToAStartOutsideTheJointBandStopsAtTheBand) {
  // Joint 1 moves from 1.571 (home) down to about 0.978 (the pipe-bride start); its band now
  // ends at 1.2, so the approach would carry it out of the band.
  WeldctlConfig cfg;
  cfg.controller.allowable_deviation = half_ranges(cfg.cell.model.limits);  // W stays the cell's
  cfg.cell.model.limits.min(0) = 1.2 - cfg.supervision.limit_margin_rad;
  Rig rig(cfg);
  rig.start_pipe_bride(500, 500);
  ASSERT_LT(rig.start(0), 1.2);
  rig.run_until_rest(20000);
  const ControllerStatus& st = rig.ctl->status();
  EXPECT_EQ(rig.stop(), StopReason::joint_limit) << to_string(rig.stop());
  EXPECT_EQ(rig.state(), ControllerState::idle);
  EXPECT_EQ(st.path_cycles, 0u);
  double lowest = 1e9;
  for (const hal::JointVector& t : rig.published) lowest = std::min(lowest, t[0]);
  EXPECT_GE(lowest, 1.2 - 1e-12) << "joint 1 was commanded out of its band";
  bool logged = false;
  for (const LogRecord& r : rig.stops())
    logged = logged || (static_cast<StopReason>(r.a) == StopReason::joint_limit &&
                        r.phase == RunPhase::approach);
  EXPECT_TRUE(logged);
}

TEST(Approach, TakesNoLongerThanItsLimitsNeed) {
  // The cosine profile over n cycles peaks at pi D / (2 T) in speed and pi^2 D / (2 T^2) in
  // acceleration, T = n dt. approach_cycles() gives the shortest n within both: one cycle less
  // would exceed the approach speed on the joint that moves furthest or some joint's
  // acceleration limit. A long move on joint 6 is speed-bound; short ones are acceleration-bound.
  const WeldctlConfig cfg;
  const double dt = cfg.controller.dt;
  const auto within = [&](const Vec6& d, double t) {
    if (std::numbers::pi * d.maxCoeff() / (2.0 * t) > cfg.supervision.approach_speed + 1e-12)
      return false;
    for (int i = 0; i < 6; ++i)
      if (std::numbers::pi * std::numbers::pi * d(i) / (2.0 * t * t) >
          cfg.supervision.max_acceleration(i) + 1e-12)
        return false;
    return true;
  };
  for (const Vec6& d :
       {(Vec6() << 0, 0, 0, 0, 0, 1.0).finished(), (Vec6() << 0.01, 0, 0, 0, 0, 0).finished(),
        (Vec6() << 0, 0, 0, 0, 0, 0.002).finished(),
        (Vec6() << 0.05, -0.03, 0.02, 0, 0.01, 0).finished()}) {
    const std::uint32_t n = approach_cycles(cfg, cfg.cell.home, cfg.cell.home + d);
    ASSERT_GT(n, 1u);
    const Vec6 dist = d.cwiseAbs();
    EXPECT_TRUE(within(dist, n * dt)) << d.transpose() << ": " << n << " cycles";
    EXPECT_FALSE(within(dist, (n - 1) * dt)) << d.transpose() << ": " << n << " cycles";
  }
}

TEST(Approach, AStartOnTheBandsEdgeIsInsideIt) {
  // The band is closed: a start exactly at its lower edge on joint 1 is approached, not refused.
  Rig probe;
  probe.start_pipe_bride(1, 1);
  const double edge = probe.start(0);
  WeldctlConfig cfg;
  const double margin = cfg.supervision.limit_margin_rad;
  double lo = edge - margin;  // the limit whose band edge (limit + margin) is the start, to the bit
  for (int k = 0; k < 8 && lo + margin != edge; ++k)
    lo = std::nextafter(lo, lo + margin < edge ? 1e9 : -1e9);
  ASSERT_EQ(lo + margin, edge);
  cfg.controller.allowable_deviation = half_ranges(cfg.cell.model.limits);  // W stays the cell's
  cfg.cell.model.limits.min(0) = lo;
  Rig rig(cfg);
  rig.start_pipe_bride(1, 1);
  ASSERT_EQ(rig.start(0), edge);
  const std::uint32_t planned = approach_cycles(cfg, cfg.cell.home, rig.start.head<6>());
  rig.run_until_rest(20000);
  EXPECT_EQ(rig.ctl->status().approach_cycles, planned) << to_string(rig.stop());
}

TEST(Approach, ShortMoveStaysWithinTheAccelerationLimits) {
  // 2 mrad to go on joint 6: at 0.5 rad/s peak the cosine would take two cycles and accelerate
  // at about 60 rad/s^2; the approach is stretched to the acceleration limit instead, and the
  // (now supervised) approach reaches the path.
  Rig probe;
  probe.start_pipe_bride(1, 1);
  WeldctlConfig cfg;
  cfg.cell.home = probe.start.head<6>();
  cfg.cell.home(5) += 0.002;
  Rig rig(cfg);
  rig.start_pipe_bride(250, 250);
  rig.run_until_rest(20000);
  EXPECT_EQ(rig.stop(), StopReason::path_complete) << to_string(rig.stop());
  EXPECT_GT(rig.ctl->status().approach_cycles, 2u);
  Vec6 rate, accel;
  rig.approach_motion(rate, accel);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(rate(i), cfg.supervision.approach_speed + 1e-9) << "joint " << i + 1;
    EXPECT_LE(accel(i), cfg.supervision.max_acceleration(i)) << "joint " << i + 1;
  }
}

TEST(Approach, FromDrivesParkedWithinTheMarginMovesBackIntoTheBand) {
  // Joint 1 rests 0.03 rad inside its limit's margin (outside the band); the approach moves it
  // down, back into the band, and the path runs.
  WeldctlConfig cfg;
  cfg.controller.allowable_deviation = half_ranges(cfg.cell.model.limits);  // W stays the cell's
  cfg.cell.model.limits.max(0) = cfg.cell.home(0) + 0.02;
  Rig rig(cfg);
  rig.start_pipe_bride(250, 250);
  rig.run_until_rest(20000);
  EXPECT_EQ(rig.stop(), StopReason::path_complete) << to_string(rig.stop());
}

TEST(Supervisor, AJointOutsideTheBandMayOnlyMoveBackTowardsIt) {
  const SupervisionLimits s;
  JointBand band;
  band.lo.setConstant(-1.0);
  band.hi.setConstant(1.0);
  const double dt = 0.004;
  Vec6 prev = Vec6::Zero();
  prev(0) = 1.02;  // parked in the margin
  Vec6 in = prev, out = prev, hold = prev;
  in(0) -= 0.001;
  out(0) += 0.001;
  const Vec6 moving = (in - prev) / dt;  // already on its way in (0.25 rad/s)
  EXPECT_EQ(check_motion(s, band, prev, moving, in, dt), StopReason::none);
  EXPECT_EQ(check_motion(s, band, prev, Vec6::Zero(), out, dt), StopReason::joint_limit);
  EXPECT_EQ(check_motion(s, band, prev, Vec6::Zero(), hold, dt), StopReason::joint_limit);
  // From inside, leaving the band is a joint limit as ever.
  Vec6 inside = Vec6::Zero(), across = Vec6::Zero();
  inside(1) = 0.9995;
  across(1) = 1.0005;
  EXPECT_EQ(check_motion(s, band, inside, Vec6::Zero(), across, dt), StopReason::joint_limit);
  // A controlled stop of a joint outside the band holds it there: no jump back to the edge.
  Vec6 theta = prev, rate = Vec6::Zero();
  rate(0) = -0.01;
  controlled_stop_step(band, 2.0, dt, theta, rate);
  EXPECT_NEAR(theta(0), 1.02, 1e-3);
  rate.setZero();
  rate(0) = 0.1;  // moving further out: stopped where it is
  theta = prev;
  controlled_stop_step(band, 2.0, dt, theta, rate);
  EXPECT_DOUBLE_EQ(theta(0), 1.02);
  EXPECT_EQ(rate(0), 0.0);
}

TEST(Supervisor, AStopRampThatLandsOnTheBandsEdgeKeepsItsRate) {
  // The band is closed: a ramp step that ends exactly on its edge has not crossed it, so the
  // joint keeps the ramp's rate (values exact in binary: 1.0 - 1.0 * 0.5 = 0.5 = the edge).
  JointBand band{Vec6::Constant(-2.0), Vec6::Constant(2.0)};
  band.lo(0) = 0.5;
  Vec6 theta = Vec6::Zero(), rate = Vec6::Zero();
  theta(0) = 1.0;
  rate(0) = -1.5;  // decel 1 rad/s^2 over dt 0.5 s: -1.0 rad/s after the step
  EXPECT_FALSE(controlled_stop_step(band, 1.0, 0.5, theta, rate));
  EXPECT_EQ(theta(0), 0.5);
  EXPECT_EQ(rate(0), -1.0);
  // The next step would cross it: held at the edge, at rest.
  EXPECT_TRUE(controlled_stop_step(band, 1.0, 0.5, theta, rate));
  EXPECT_EQ(theta(0), 0.5);
  EXPECT_EQ(rate(0), 0.0);
}

TEST(Supervisor, RatesAndAccelerationsAreBoundedInBothDirections) {
  SupervisionLimits s;
  s.max_velocity.setConstant(2.0);
  s.max_acceleration.setConstant(10.0);
  JointBand band;
  band.lo.setConstant(-3.0);
  band.hi.setConstant(3.0);
  const double dt = 0.004;
  const Vec6 prev = Vec6::Zero();
  for (const double sign : {1.0, -1.0}) {
    // 2.5 rad/s on joint 4, either way, from a joint already moving at it: a velocity limit.
    Vec6 next = prev, rate = Vec6::Zero();
    next(3) = sign * 2.5 * dt;
    rate(3) = sign * 2.5;
    EXPECT_EQ(check_motion(s, band, prev, rate, next, dt), StopReason::velocity_limit) << sign;
    // 1.5 rad/s from rest in one cycle: 375 rad/s^2, an acceleration limit, either way.
    next(3) = sign * 1.5 * dt;
    EXPECT_EQ(check_motion(s, band, prev, Vec6::Zero(), next, dt), StopReason::acceleration_limit)
        << sign;
    // 1.5 rad/s kept: within both bounds.
    rate(3) = sign * 1.5;
    EXPECT_EQ(check_motion(s, band, prev, rate, next, dt), StopReason::none) << sign;
  }
}

// --- A bus-level failure is a bus error (quick stop), not a drive fault.

TEST(BusError, TheCyclesTransportFailureEventIsABusErrorNamingNoDrive) {
  Rig rig;
  rig.start_pipe_bride(3000, 3000);
  rig.run(100);
  ASSERT_EQ(rig.state(), ControllerState::running);
  hal::CycleFeedback fb;
  rig.bus->cycle(rig.targets, fb);
  const hal::FaultEvent ev = transport_failure_event(0);
  const TickOutput out = rig.ctl->tick(fb, &ev);
  const ControllerStatus& st = rig.ctl->status();
  EXPECT_TRUE(out.quick_stop);
  EXPECT_EQ(st.state, ControllerState::fault);
  EXPECT_EQ(st.last_stop, StopReason::bus_error) << to_string(st.last_stop);
  EXPECT_EQ(st.fault_node, 0);  // no drive
  EXPECT_EQ(st.fault_code, 0);  // no CAN error class: the transport
  const std::vector<LogRecord> stops = rig.stops();
  ASSERT_EQ(stops.size(), 1u);
  EXPECT_EQ(static_cast<StopReason>(stops[0].a), StopReason::bus_error);
  EXPECT_EQ(stops[0].phase, RunPhase::approach);
}

TEST(BusError, ABusOffErrorFrameIsABusErrorWithItsClass) {
  Rig rig;
  hal::CycleFeedback fb;
  rig.bus->cycle(rig.targets, fb);
  // As the CANopen master queues it: the bus as a whole, the error class in detail.
  const hal::FaultEvent ev{hal::FaultKind::BusError, 0xFF, 0, 0, 0, CAN_ERR_BUSOFF, 0};
  rig.ctl->tick(fb, &ev);
  EXPECT_EQ(rig.state(), ControllerState::fault);
  EXPECT_EQ(rig.stop(), StopReason::bus_error) << to_string(rig.stop());
  EXPECT_EQ(rig.ctl->status().fault_node, 0);
  EXPECT_EQ(rig.ctl->status().fault_code, CAN_ERR_BUSOFF);
  // A drive's own fault keeps its node: still a drive fault.
  EXPECT_EQ(fault_stop_reason({hal::FaultKind::Emcy, 2, 3, 0x8611, 0x21, 0, 0}),
            StopReason::drive_fault);
  EXPECT_EQ(fault_stop_reason({hal::FaultKind::NmtState, 2, 3, 0, 0, 4, 0}),
            StopReason::drive_fault);
  EXPECT_EQ(fault_stop_reason({hal::FaultKind::HeartbeatLost, 4, 5, 0, 0, 0, 0}),
            StopReason::heartbeat_lost);
}

/// The simulated drives behind a transport that fails from the given cycle on.
class FailingTransport final : public hal::DriveBus {
 public:
  FailingTransport(hal::sim::SimDriveBus& drives, std::uint64_t fail_from)
      : drives_(drives), fail_from_(fail_from) {}
  hal::BusStatus bring_up() override { return drives_.bring_up(); }
  hal::BusStatus cycle(const hal::JointVector& t, hal::CycleFeedback& out) override {
    const hal::BusStatus s = drives_.cycle(t, out);
    return ++cycles_ >= fail_from_ ? hal::BusStatus::TransportError : s;
  }
  hal::BusStatus quick_stop() override {
    ++quick_stops;
    return drives_.quick_stop();
  }
  hal::BusStatus disable() override { return drives_.disable(); }
  void set_arc(const hal::ArcCommand& c) override { drives_.set_arc(c); }
  bool next_fault(hal::FaultEvent& out) override { return drives_.next_fault(out); }
  hal::BusCounters counters() const override { return drives_.counters(); }
  int quick_stops = 0;

 private:
  hal::sim::SimDriveBus& drives_;
  std::uint64_t fail_from_;
  std::uint64_t cycles_ = 0;
};

TEST(BusError, ATransportErrorInTheCycleLoopIsABusError) {
  Rig rig;
  rig.start_pipe_bride(3000, 3000);
  FailingTransport bus(*rig.bus, 200);
  StatusBoard board;
  CycleLoop loop(bus, *rig.ctl, board, 100'000);  // 0.1 ms: the sim's time runs per cycle
  const std::atomic<bool> quit{false};
  loop.run(quit, 300);
  ControllerStatus st;
  ASSERT_TRUE(board.read(st));
  EXPECT_EQ(st.state, ControllerState::fault);
  EXPECT_EQ(st.last_stop, StopReason::bus_error) << to_string(st.last_stop);
  EXPECT_EQ(st.fault_node, 0);
  EXPECT_EQ(st.fault_code, 0);
  EXPECT_EQ(st.approach_cycles, 199u);  // cycle 200 failed, in the approach
  EXPECT_EQ(bus.quick_stops, 1);        // once, on entering fault
}

}  // namespace
}  // namespace arcsym::firmware
