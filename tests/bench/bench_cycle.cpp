// arcsym_bench_cycle: one control cycle of the core (7-joint augmented chain: FK + Jacobian, LQ,
// eq. 5 null-space term, pose-error feedback, Euler step) against the references a robotics
// engineer would reach for, all in one process run:
//
//   arcsym        control_cycle(), Strategy::mid (the project's cycle; the ratio base)
//   kdl_pinv_nso  Orocos KDL: ChainFkSolverPos_recursive + ChainIkSolverVel_pinv_nso (whose
//                 CartToJnt runs ChainJntToJacSolver itself), same W, theta_bar, k, feedback, step
//   eigen_cod     the core's FK/Jacobian/pose error, then textbook eq. 5 with Eigen's
//                 CompleteOrthogonalDecomposition::pseudoInverse(): J+ t + (1 - J+ J) h
//   eigen_svd     the same with a JacobiSVD pseudo-inverse V S^-1 U^T
//   arcsym_six    control_cycle(), Strategy::none (the six-joint solve, no avoidance)
//
// Before any timing every variant's joint rates are checked against the core's on states along
// the pipe-bride path (arcsym_six against an Eigen LU solve of the same six-joint system); a
// difference above 1e-9 aborts the run: nobody measures a wrong answer. The core's chain_state
// (cos/sin of each row's twist cached in DhChain) must also give, bit for bit, what
// before.chain_state computes (dh_transform per row, as the core did before the cache).
//
// Timing: per-call samples (steady_clock around each call), variants interleaved round by round
// in rotating order so that machine noise falls on all of them alike; median, p99, p99.9, max and
// the ratio to `arcsym`, plus per-state minima (the work itself, OS noise removed) to tell
// input-dependent work from interrupts. Then Google Benchmark's own mean-per-call runs.
//
// Modes:
//   (default)                   check, per-call samples, Google Benchmark
//   --json PATH                 write the per-call figures (and histograms) as JSON
//   --hist PATH                 write a gnuplot data file of the per-call histograms
//   --rounds N --states N       sample sizes (default 600 rounds x 256 states per variant)
//   --no-gbench                 skip the Google Benchmark part
//   --callgrind VARIANT --cycles N        run N calls of one variant with callgrind
//                                         instrumentation on only around them
//   --callgrind-per-state VARIANT         one callgrind dump per state (instruction spread)
//   --list                      variant names
// Remaining arguments go to Google Benchmark (--benchmark_out=..., --benchmark_filter=...).
#include <benchmark/benchmark.h>
#include <valgrind/callgrind.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolvervel_pinv_nso.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/initial_configuration.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"
#include "cycle_before.hpp"

namespace {

using namespace arcsym;
using Clock = std::chrono::steady_clock;
using Mat7x6 = Eigen::Matrix<double, 7, 6>;

constexpr double kAgreeTolerance = 1e-9;  // rad/s, max |rate difference|

// ---------------------------------------------------------------------------------------------
// States along the pipe-bride path: the closed loop run by the core itself, every stride-th cycle.

struct State {
  Vec7 theta;
  PathSample sample;
};

/// The configuration the pipe-bride turn starts from, solved for c's robot.
Vec7 start_theta(const Controller& c) {
  const PipeBride path;
  Vec7 seed;
  seed << std::numbers::pi / 2, -std::numbers::pi / 3, std::numbers::pi, 0, std::numbers::pi / 3, 0,
      0;
  const IkResult ik = solve_initial_configuration(c, pipe_bride_sample(path, 0).pose, seed);
  if (!ik.converged) {
    std::fprintf(stderr, "arcsym_bench_cycle: initial configuration did not converge\n");
    std::exit(2);
  }
  return ik.theta;
}

std::vector<State> path_states(const Controller& c, int count) {
  const PipeBride path;
  const int cycles = static_cast<int>(std::lround(path.period_s / c.config.dt));  // one turn
  const int stride = std::max(1, cycles / count);
  std::vector<State> out;
  out.reserve(static_cast<std::size_t>(count));
  Vec7 theta = start_theta(c);
  for (int k = 0; k < cycles && static_cast<int>(out.size()) < count; ++k) {
    const PathSample d = pipe_bride_sample(path, k * c.config.dt);
    if (k % stride == 0) out.push_back({theta, d});
    theta = control_cycle(c, theta, d).theta_next;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Orocos KDL, built from the same DH table (KDL's Frame::DH is standard DH, as ours).

KDL::Chain kdl_chain(const DhChain& chain, int joints) {
  KDL::Chain c;
  for (int i = 0; i < joints; ++i) {
    const DhRow& r = chain.rows()[static_cast<std::size_t>(i)];
    c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                              KDL::Frame::DH(r.a, r.alpha, r.b, r.theta_offset)));
  }
  return c;
}

/// Inputs in KDL's own types, prepared once (a KDL user holds KDL frames and JntArrays).
struct KdlState {
  KDL::JntArray q{7};
  KDL::Frame desired;
  KDL::Twist desired_twist;  // KDL order [v; omega]
};

struct KdlCycle {
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac;  // breakdown only: CartToJnt has its own
  std::unique_ptr<KDL::ChainIkSolverVel_pinv_nso> nso;
  KDL::JntArray weights{7}, opt_pos{7};
  double k = 1.0, gain = 0.0, dt = 0.0;
  // Outputs and scratch, allocated once.
  KDL::Frame frame;
  KDL::Jacobian J{7};
  KDL::JntArray qdot{7}, q_next{7};
  int status = 0;

  explicit KdlCycle(const Controller& c) : chain(kdl_chain(c.config.model.chain.dh(), 7)) {
    for (unsigned i = 0; i < 7; ++i) {
      weights(i) = c.objective.w(static_cast<int>(i));  // W_77 = 0: the virtual joint is free
      opt_pos(i) = c.objective.theta_bar(static_cast<int>(i));
    }
    k = c.objective.k;
    gain = c.gain;
    dt = c.config.dt;
    fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(chain);
    jac = std::make_unique<KDL::ChainJntToJacSolver>(chain);
    // eps: KDL truncates singular values below it (ours damps pivots below 1e-6); maxiter 150.
    nso = std::make_unique<KDL::ChainIkSolverVel_pinv_nso>(chain, opt_pos, weights, 1e-5, 150);
  }

  /// Rotation vector of R (log map) from KDL's quaternion: accurate for small angles, which is
  /// where a tracking error lives (KDL's GetRot() rounds angles below its epsilon to zero).
  static KDL::Vector log_map(const KDL::Rotation& R) {
    double x, y, z, w;
    R.GetQuaternion(x, y, z, w);
    if (w < 0.0) x = -x, y = -y, z = -z, w = -w;
    const double n = std::sqrt(x * x + y * y + z * z);
    const double s = n > 0.0 ? 2.0 * std::atan2(n, w) / n : 2.0;
    return KDL::Vector(s * x, s * y, s * z);
  }

  void cycle(const KdlState& in) {
    fk->JntToCart(in.q, frame);
    // e = [e_o; e_p]: e_o = log(R_d R^T), e_p = p_d - p; t = t_d + K e.
    const KDL::Vector eo = log_map(in.desired.M * frame.M.Inverse());
    const KDL::Vector ep = in.desired.p - frame.p;
    const KDL::Twist t(in.desired_twist.vel + gain * ep, in.desired_twist.rot + gain * eo);
    // KDL's null-space term is (1 - J+ J) * (-2 alpha g / A) W (q - q_opt), g = z (eq. 6),
    // A = |W (q - q_opt)|^2; ours is (1 - J+ J) * (-k) W (q - theta_bar). Same term when
    // alpha = k A / (2 g), bounded (A / g lies between 2 min w and 2 max w); set each call.
    double g = 0.0, A = 0.0;
    for (unsigned i = 0; i < 7; ++i) {
      const double d = in.q(i) - opt_pos(i);
      g += 0.5 * d * d * weights(i);
      A += d * d * weights(i) * weights(i);
    }
    nso->setAlpha(g > 0.0 ? k * A / (2.0 * g) : 0.0);
    status = nso->CartToJnt(in.q, t, qdot);
    for (unsigned i = 0; i < 7; ++i) q_next(i) = in.q(i) + dt * qdot(i);
  }
};

// ---------------------------------------------------------------------------------------------
// Textbook eq. 5 with an explicit pseudo-inverse, on the core's own Jacobian and pose error.

struct TextbookOut {
  Vec7 rate, theta_next;
};

template <class PseudoInverse>
TextbookOut textbook_cycle(const Controller& c, const State& st, PseudoInverse&& pinv) {
  const ChainState s = chain_state(c.config.model.chain, st.theta);
  const Twist t = st.sample.twist + c.gain * pose_error(s.tool, st.sample.pose);
  const Mat7x6 Jp = pinv(s.J);
  const Vec7 h = -c.objective.k * c.objective.w.cwiseProduct(st.theta - c.objective.theta_bar);
  TextbookOut o;
  o.rate = Jp * t + (Mat7::Identity() - Jp * s.J) * h;
  o.theta_next = st.theta + c.config.dt * o.rate;
  return o;
}

Mat7x6 cod_pinv(const Mat6x7& J) {
  const Eigen::CompleteOrthogonalDecomposition<Mat6x7> cod(J);
  return cod.pseudoInverse();
}

Mat7x6 svd_pinv(const Mat6x7& J) {
  const Eigen::JacobiSVD<Mat6x7> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec6 s = svd.singularValues();
  const double cut = 1e-12 * s(0);
  Vec6 sinv;
  for (int i = 0; i < 6; ++i) sinv(i) = s(i) > cut ? 1.0 / s(i) : 0.0;
  return svd.matrixV().leftCols<6>() * sinv.asDiagonal() * svd.matrixU().transpose();
}

// ---------------------------------------------------------------------------------------------
// The core's chain_state as it was before DhChain cached cos/sin of each row's constant twist:
// dh_transform(row, theta) per row, which takes cos and sin of alpha on every call. Kept as the
// "before" reference: check_agreement() proves the core's bits equal to it, and timing it beside
// part.arcsym.chain_state shows what the cache saves in the same run.

ChainState chain_state_uncached(const DhChain& chain, const Vec7& theta) {
  Vec3 origin[kChainJoints];
  Vec3 axis[kChainJoints];
  Pose T;
  for (int i = 0; i < kChainJoints; ++i) {
    origin[i] = T.p;
    axis[i] = T.R.col(2);
    const Pose A = dh_transform(chain.rows()[static_cast<std::size_t>(i)], theta(i));
    T.p += T.R * A.p;
    T.R = T.R * A.R;
  }
  ChainState s;
  s.tool = T;
  for (int i = 0; i < kChainJoints; ++i) {
    s.J.block<3, 1>(0, i) = axis[i];
    s.J.block<3, 1>(3, i) = axis[i].cross(T.p - origin[i]);
  }
  return s;
}

bool bit_identical(const ChainState& a, const ChainState& b) {
  return std::memcmp(a.tool.R.data(), b.tool.R.data(), sizeof(double) * 9) == 0 &&
         std::memcmp(a.tool.p.data(), b.tool.p.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(a.J.data(), b.J.data(), sizeof(double) * 42) == 0;
}

// ---------------------------------------------------------------------------------------------
// The benchmark world: configuration, states in every variant's types, outputs.

struct World {
  Controller mid, none;
  Controller mid_joints;          // mid on the same Puma written as a joint list (a URDF's form)
  std::vector<State> states;      // along the mid (augmented) run
  std::vector<State> six_states;  // along the none (six-joint) run
  std::vector<KdlState> kdl_states;
  std::unique_ptr<KdlCycle> kdl;
  // Sinks, so no call is optimised away.
  CycleResult out{};
  TextbookOut tb{};
  ChainState cs{};
  Vec6 e = Vec6::Zero();
  LqSolution<7> lq{};
  RateSolution rs{};
};

World make_world(int n_states) {
  World w;
  ControllerConfig cfg;
  cfg.strategy = Strategy::mid;
  w.mid = make_controller(cfg);
  ControllerConfig joints = cfg;
  joints.model.chain = to_joint_chain(cfg.model.chain.dh());
  w.mid_joints = make_controller(joints);
  cfg.strategy = Strategy::none;
  w.none = make_controller(cfg);
  w.states = path_states(w.mid, n_states);
  w.six_states = path_states(w.none, n_states);
  w.kdl = std::make_unique<KdlCycle>(w.mid);
  for (const State& s : w.states) {
    KdlState k;
    for (unsigned i = 0; i < 7; ++i) k.q(i) = s.theta(static_cast<int>(i));
    const Mat3& R = s.sample.pose.R;
    k.desired = KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2),
                                         R(2, 0), R(2, 1), R(2, 2)),
                           KDL::Vector(s.sample.pose.p(0), s.sample.pose.p(1), s.sample.pose.p(2)));
    const Twist& t = s.sample.twist;
    k.desired_twist = KDL::Twist(KDL::Vector(t(3), t(4), t(5)), KDL::Vector(t(0), t(1), t(2)));
    w.kdl_states.push_back(k);
  }
  return w;
}

struct Variant {
  std::string name;
  std::string what;
  bool headline;  // a full cycle (in the ratio table) or a part of one (breakdown)
  std::function<void(World&, std::size_t)> call;
};

std::vector<Variant> variants() {
  std::vector<Variant> v;
  v.push_back({"arcsym", "core control_cycle, 7-joint augmented (LQ + eq. 5 null space)", true,
               [](World& w, std::size_t i) {
                 w.out = control_cycle(w.mid, w.states[i].theta, w.states[i].sample);
                 benchmark::DoNotOptimize(w.out);
               }});
  v.push_back({"kdl_pinv_nso",
               "KDL FK + ChainIkSolverVel_pinv_nso (incl. its JntToJac) + feedback + step", true,
               [](World& w, std::size_t i) {
                 w.kdl->cycle(w.kdl_states[i]);
                 benchmark::DoNotOptimize(w.kdl->q_next.data.data());
                 benchmark::ClobberMemory();
               }});
  v.push_back({"eigen_cod",
               "core FK/J + Eigen CompleteOrthogonalDecomposition pseudoInverse, textbook eq. 5",
               true, [](World& w, std::size_t i) {
                 w.tb = textbook_cycle(w.mid, w.states[i], cod_pinv);
                 benchmark::DoNotOptimize(w.tb);
               }});
  v.push_back({"eigen_svd", "core FK/J + Eigen JacobiSVD pseudo-inverse, textbook eq. 5", true,
               [](World& w, std::size_t i) {
                 w.tb = textbook_cycle(w.mid, w.states[i], svd_pinv);
                 benchmark::DoNotOptimize(w.tb);
               }});
  v.push_back({"arcsym_joints",
               "core control_cycle, 7-joint augmented, the Puma as a joint list (URDF form)", true,
               [](World& w, std::size_t i) {
                 w.out = control_cycle(w.mid_joints, w.states[i].theta, w.states[i].sample);
                 benchmark::DoNotOptimize(w.out);
               }});
  v.push_back({"arcsym_six", "core control_cycle, Strategy::none (six-joint LQ, no avoidance)",
               true, [](World& w, std::size_t i) {
                 w.out = control_cycle(w.none, w.six_states[i].theta, w.six_states[i].sample);
                 benchmark::DoNotOptimize(w.out);
               }});
  // Breakdown of the two main contenders.
  v.push_back({"part.arcsym.chain_state", "core FK + Jacobian (7 DH transforms, 7 columns)", false,
               [](World& w, std::size_t i) {
                 w.cs = chain_state(w.mid.config.model.chain, w.states[i].theta);
                 benchmark::DoNotOptimize(w.cs);
               }});
  v.push_back({"part.arcsym.chain_state_joints",
               "core FK + Jacobian of the same chain as a joint list (7 origins, 7 axis rotations)",
               false, [](World& w, std::size_t i) {
                 w.cs = chain_state(w.mid_joints.config.model.chain, w.states[i].theta);
                 benchmark::DoNotOptimize(w.cs);
               }});
  v.push_back({"part.arcsym.pose_error", "core log-map pose error of the FK result", false,
               [](World& w, std::size_t i) {
                 w.e = pose_error(w.cs.tool, w.states[i].sample.pose);
                 benchmark::DoNotOptimize(w.e);
               }});
  v.push_back({"part.arcsym.lq_solve7", "core Householder LQ + forward substitution + null vector",
               false, [](World& w, std::size_t i) {
                 w.lq = lq_solve<7>(w.cs.J, w.states[i].sample.twist, 1e-6);
                 benchmark::DoNotOptimize(w.lq);
               }});
  v.push_back({"part.arcsym.resolve_augmented", "core eq. 5 (LQ + null-space term)", false,
               [](World& w, std::size_t i) {
                 w.rs = resolve_augmented(w.cs.J, w.states[i].sample.twist, w.states[i].theta,
                                          w.mid.objective, 1e-6);
                 benchmark::DoNotOptimize(w.rs);
               }});
  v.push_back({"part.kdl.fk", "KDL ChainFkSolverPos_recursive::JntToCart", false,
               [](World& w, std::size_t i) {
                 w.kdl->fk->JntToCart(w.kdl_states[i].q, w.kdl->frame);
                 benchmark::DoNotOptimize(w.kdl->frame);
               }});
  v.push_back(
      {"part.kdl.jac", "KDL ChainJntToJacSolver::JntToJac", false, [](World& w, std::size_t i) {
         w.kdl->jac->JntToJac(w.kdl_states[i].q, w.kdl->J);
         benchmark::DoNotOptimize(w.kdl->J.data.data());
         benchmark::ClobberMemory();
       }});
  v.push_back(
      {"part.kdl.cart_to_jnt", "KDL ChainIkSolverVel_pinv_nso::CartToJnt (JntToJac + SVD + nso)",
       false, [](World& w, std::size_t i) {
         w.kdl->nso->CartToJnt(w.kdl_states[i].q, w.kdl_states[i].desired_twist, w.kdl->qdot);
         benchmark::DoNotOptimize(w.kdl->qdot.data.data());
         benchmark::ClobberMemory();
       }});
  v.push_back({"before.chain_state",
               "chain_state before the cos/sin(alpha) cache (dh_transform per row; bit-identical)",
               false, [](World& w, std::size_t i) {
                 w.cs = chain_state_uncached(w.mid.config.model.chain.dh(), w.states[i].theta);
                 benchmark::DoNotOptimize(w.cs);
               }});
  // The cycle before the straight-line LQ, the virtual-joint shortcut and the core's own joint
  // sin/cos (cycle_before.cpp, with libm's sin and cos as it ran), so every run reports before
  // and after side by side; check_agreement() demands the same bits given the core's sin/cos, and
  // agreement within the tolerance with libm's.
  v.push_back({"before.arcsym",
               "control_cycle before the straight-line LQ and the core's sin/cos (libm's)", false,
               [](World& w, std::size_t i) {
                 w.out = arcsym_before::control_cycle(w.mid, w.states[i].theta, w.states[i].sample);
                 benchmark::DoNotOptimize(w.out);
               }});
  v.push_back({"before.chain_state_dh",
               "DH chain_state before the virtual-joint shortcut and the core's sin/cos", false,
               [](World& w, std::size_t i) {
                 w.cs =
                     arcsym_before::chain_state(w.mid.config.model.chain.dh(), w.states[i].theta);
                 benchmark::DoNotOptimize(w.cs);
               }});
  v.push_back({"before.lq_solve7", "lq_solve<7> before: loops over a runtime reflection index",
               false, [](World& w, std::size_t i) {
                 w.lq = arcsym_before::lq_solve7(w.cs.J, w.states[i].sample.twist, 1e-6);
                 benchmark::DoNotOptimize(w.lq);
               }});
  v.push_back({"timer_overhead",
               "two steady_clock::now() around nothing (included in every sample)", false,
               [](World&, std::size_t) { benchmark::ClobberMemory(); }});
  return v;
}

// ---------------------------------------------------------------------------------------------
// Agreement check: every variant against the core, on every state, before anything is timed.

bool check_agreement(World& w) {
  double worst_kdl = 0, worst_cod = 0, worst_svd = 0, worst_six = 0, worst_step = 0;
  double worst_joints = 0;
  int kdl_errors = 0;
  for (std::size_t i = 0; i < w.states.size(); ++i) {
    const State& s = w.states[i];
    const CycleResult ref = control_cycle(w.mid, s.theta, s.sample);
    w.kdl->cycle(w.kdl_states[i]);
    if (w.kdl->status < 0) ++kdl_errors;
    const TextbookOut cod = textbook_cycle(w.mid, s, cod_pinv);
    const TextbookOut svd = textbook_cycle(w.mid, s, svd_pinv);
    for (int j = 0; j < 7; ++j) {
      worst_kdl =
          std::max(worst_kdl, std::abs(ref.rate(j) - w.kdl->qdot(static_cast<unsigned>(j))));
      worst_step = std::max(worst_step,
                            std::abs(ref.theta_next(j) - w.kdl->q_next(static_cast<unsigned>(j))));
    }
    worst_joints = std::max(
        worst_joints,
        (ref.rate - control_cycle(w.mid_joints, s.theta, s.sample).rate).cwiseAbs().maxCoeff());
    worst_cod = std::max(worst_cod, (ref.rate - cod.rate).cwiseAbs().maxCoeff());
    worst_svd = std::max(worst_svd, (ref.rate - svd.rate).cwiseAbs().maxCoeff());
    worst_step = std::max(worst_step, (ref.theta_next - cod.theta_next).cwiseAbs().maxCoeff());
    worst_step = std::max(worst_step, (ref.theta_next - svd.theta_next).cwiseAbs().maxCoeff());
  }
  for (const State& s : w.six_states) {
    const CycleResult r = control_cycle(w.none, s.theta, s.sample);
    const ChainState cs = chain_state(w.none.config.model.chain, s.theta);
    const Twist t = s.sample.twist + w.none.gain * pose_error(cs.tool, s.sample.pose);
    const Vec6 x = Mat6(cs.J.leftCols<6>()).fullPivLu().solve(t);
    worst_six = std::max(worst_six, (r.rate.head<6>() - x).cwiseAbs().maxCoeff());
    worst_six = std::max(worst_six, std::abs(r.rate(6)));
  }
  // The core (cached cos/sin of alpha) must give the bits of the uncached computation, on the
  // path and on random configurations.
  int cache_mismatch = 0;
  for (const State& s : w.states)
    cache_mismatch += !bit_identical(chain_state(w.mid.config.model.chain, s.theta),
                                     chain_state_uncached(w.mid.config.model.chain.dh(), s.theta));
  std::uint64_t x = 0x9E3779B97F4A7C15ull;
  for (int trial = 0; trial < 10000; ++trial) {
    Vec7 q;
    for (int j = 0; j < 7; ++j) {
      x ^= x << 13, x ^= x >> 7, x ^= x << 17;  // xorshift64
      q(j) = (static_cast<double>(x >> 11) * 0x1.0p-53 * 2.0 - 1.0) * 3.5;
    }
    cache_mismatch += !bit_identical(chain_state(w.mid.config.model.chain, q),
                                     chain_state_uncached(w.mid.config.model.chain.dh(), q));
  }
  // The core must give the bits of the code it replaced (cycle_before.cpp): whole cycles along
  // the path and from random configurations, and the LQ alone on their Jacobians.
  int before_mismatch = 0;
  auto same_cycle = [](const CycleResult& a, const CycleResult& b) {
    return std::memcmp(a.theta_next.data(), b.theta_next.data(), sizeof(double) * 7) == 0 &&
           std::memcmp(a.rate.data(), b.rate.data(), sizeof(double) * 7) == 0 &&
           std::memcmp(a.tool.R.data(), b.tool.R.data(), sizeof(double) * 9) == 0 &&
           std::memcmp(a.tool.p.data(), b.tool.p.data(), sizeof(double) * 3) == 0 &&
           std::memcmp(&a.rcond, &b.rcond, sizeof(double)) == 0 &&
           std::memcmp(&a.axis_error, &b.axis_error, sizeof(double)) == 0 &&
           std::memcmp(&a.position_error, &b.position_error, sizeof(double)) == 0 &&
           a.status == b.status;
  };
  // The old code as it ran (libm's sin and cos) against the core: the trig change alone, which
  // moves the last bits, within the tolerance.
  // On the path the absolute tolerance applies; the random configurations include near-singular
  // ones whose rates are large, so there the difference is taken relative to |rate|.
  double worst_trig_rate = 0.0, worst_trig_step = 0.0, worst_trig_relative = 0.0;
  int trig_differs = 0, trig_checks = 0;
  auto compare_trig = [&](const CycleResult& core, const CycleResult& libm, bool on_path) {
    const double d = (core.rate - libm.rate).cwiseAbs().maxCoeff();
    if (on_path) worst_trig_rate = std::max(worst_trig_rate, d);
    worst_trig_relative = std::max(worst_trig_relative, d / std::max(1.0, core.rate.norm()));
    worst_trig_step =
        std::max(worst_trig_step, (core.theta_next - libm.theta_next).cwiseAbs().maxCoeff());
    trig_differs += !same_cycle(core, libm);
    ++trig_checks;
  };
  using arcsym_before::Trig;
  for (const State& s : w.states) {
    const CycleResult core = control_cycle(w.mid, s.theta, s.sample);
    before_mismatch +=
        !same_cycle(core, arcsym_before::control_cycle(w.mid, s.theta, s.sample, Trig::core));
    compare_trig(core, arcsym_before::control_cycle(w.mid, s.theta, s.sample, Trig::libm), true);
  }
  for (int trial = 0; trial < 10000; ++trial) {
    Vec7 q;
    for (int j = 0; j < 7; ++j) {
      x ^= x << 13, x ^= x >> 7, x ^= x << 17;
      q(j) = (static_cast<double>(x >> 11) * 0x1.0p-53 * 2.0 - 1.0) * 3.5;
    }
    const State& s = w.states[static_cast<std::size_t>(trial) % w.states.size()];
    const CycleResult core = control_cycle(w.mid, q, s.sample);
    before_mismatch +=
        !same_cycle(core, arcsym_before::control_cycle(w.mid, q, s.sample, Trig::core));
    compare_trig(core, arcsym_before::control_cycle(w.mid, q, s.sample, Trig::libm), false);
    before_mismatch +=
        !bit_identical(chain_state(w.mid.config.model.chain, q),
                       arcsym_before::chain_state(w.mid.config.model.chain.dh(), q, Trig::core));
    const Mat6x7 J = chain_state(w.mid.config.model.chain, q).J;
    const LqSolution<7> a = lq_solve<7>(J, s.sample.twist, 1e-6);
    const LqSolution<7> b = arcsym_before::lq_solve7(J, s.sample.twist, 1e-6);
    before_mismatch += std::memcmp(a.x.data(), b.x.data(), sizeof(double) * 7) != 0 ||
                       std::memcmp(a.null.data(), b.null.data(), sizeof(double) * 7) != 0 ||
                       a.rcond != b.rcond || a.min_pivot != b.min_pivot || a.damped != b.damped;
  }
  std::printf(
      "agreement on %zu pipe-bride states (max |rate - arcsym rate|, rad/s; tolerance %g):\n",
      w.states.size(), kAgreeTolerance);
  std::printf("  kdl_pinv_nso %.3g   eigen_cod %.3g   eigen_svd %.3g   theta_next %.3g\n",
              worst_kdl, worst_cod, worst_svd, worst_step);
  std::printf("  arcsym_six vs Eigen FullPivLU on the same six-joint system: %.3g\n", worst_six);
  std::printf("  arcsym_joints (the Puma as a joint list) vs arcsym (DH table): %.3g\n",
              worst_joints);
  std::printf(
      "  core vs before.* (the code it replaced, given the core's joint sin/cos): %d of %zu "
      "checks not bit-identical\n",
      before_mismatch, w.states.size() + 40000);
  std::printf(
      "  core vs before.arcsym with libm's sin/cos (the trig change alone): %d of %d cycles "
      "differ in bits; on the path max |rate diff| %.3g rad/s; everywhere max |rate diff| / "
      "max(1, |rate|) %.3g, max |theta_next diff| %.3g rad\n",
      trig_differs, trig_checks, worst_trig_rate, worst_trig_relative, worst_trig_step);
  const bool ok =
      kdl_errors == 0 && cache_mismatch == 0 && before_mismatch == 0 &&
      worst_kdl <= kAgreeTolerance && worst_cod <= kAgreeTolerance &&
      worst_svd <= kAgreeTolerance && worst_six <= kAgreeTolerance &&
      worst_joints <= kAgreeTolerance && worst_trig_rate <= kAgreeTolerance &&
      worst_trig_relative <= kAgreeTolerance &&
      std::isfinite(worst_kdl + worst_cod + worst_svd + worst_six + worst_joints + worst_trig_rate);
  std::printf(
      "  core chain_state (cached cos/sin alpha): %d of %zu states not bit-identical to the "
      "uncached before.chain_state\n",
      cache_mismatch, w.states.size() + 10000);
  if (cache_mismatch) std::printf("  (the core's cached twists change the bits: fix the core)\n");
  if (kdl_errors) std::printf("  KDL CartToJnt returned an error on %d states\n", kdl_errors);
  return ok;
}

// ---------------------------------------------------------------------------------------------
// Per-call samples.

struct Stats {
  double min = 0, p50 = 0, p90 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
  double state_min_median = 0, state_min_max = 0;  // per-state minima: median and max over states
  std::size_t n = 0;
};

double quantile(const std::vector<std::uint32_t>& sorted, double q) {
  const std::size_t i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size() - 1, i == 0 ? 0 : i - 1)];
}

struct Sampled {
  std::vector<std::uint32_t> samples;    // ns per call
  std::vector<std::uint32_t> state_min;  // ns, per state, min over rounds
  Stats stats;
};

std::vector<Sampled> sample_all(World& w, const std::vector<Variant>& vs, int rounds) {
  const std::size_t n_states = w.states.size();
  std::vector<Sampled> out(vs.size());
  for (Sampled& s : out) {
    s.samples.reserve(static_cast<std::size_t>(rounds) * n_states);
    s.state_min.assign(n_states, UINT32_MAX);
  }
  // Warm-up: caches, branch predictors, lazy binding, KDL's first-call paths.
  for (int r = 0; r < 3; ++r)
    for (const Variant& v : vs)
      for (std::size_t i = 0; i < n_states; ++i) v.call(w, i);
  // breakdown parts use w.cs of the state they are given; refresh it per state for pose_error
  for (int r = 0; r < rounds; ++r) {
    for (std::size_t k = 0; k < vs.size(); ++k) {
      const std::size_t vi = (k + static_cast<std::size_t>(r)) % vs.size();
      const Variant& v = vs[vi];
      Sampled& s = out[vi];
      for (std::size_t i = 0; i < n_states; ++i) {
        const auto t0 = Clock::now();
        v.call(w, i);
        const auto t1 = Clock::now();
        const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
        const auto u = static_cast<std::uint32_t>(std::min<long long>(ns, UINT32_MAX));
        s.samples.push_back(u);
        s.state_min[i] = std::min(s.state_min[i], u);
      }
    }
  }
  for (Sampled& s : out) {
    std::vector<std::uint32_t> sorted = s.samples;
    std::sort(sorted.begin(), sorted.end());
    Stats& st = s.stats;
    st.n = sorted.size();
    st.min = sorted.front();
    st.p50 = quantile(sorted, 0.50);
    st.p90 = quantile(sorted, 0.90);
    st.p99 = quantile(sorted, 0.99);
    st.p999 = quantile(sorted, 0.999);
    st.max = sorted.back();
    double sum = 0;
    for (std::uint32_t x : sorted) sum += x;
    st.mean = sum / static_cast<double>(sorted.size());
    std::vector<std::uint32_t> m = s.state_min;
    std::sort(m.begin(), m.end());
    st.state_min_median = quantile(m, 0.5);
    st.state_min_max = m.back();
  }
  return out;
}

/// Log-spaced histogram: 20 bins per decade from 10 ns to 10 ms.
struct Histogram {
  static constexpr double lo = 10.0;
  static constexpr int per_decade = 20;
  static constexpr int bins = 6 * per_decade;
  static double edge(int b) { return lo * std::pow(10.0, static_cast<double>(b) / per_decade); }
  static std::vector<std::uint64_t> of(const std::vector<std::uint32_t>& xs) {
    std::vector<std::uint64_t> h(bins, 0);
    for (std::uint32_t x : xs) {
      const double v = std::max(1.0, static_cast<double>(x));
      int b = static_cast<int>(std::floor(std::log10(v / lo) * per_decade));
      h[static_cast<std::size_t>(std::clamp(b, 0, bins - 1))]++;
    }
    return h;
  }
};

std::string read_first_line(const char* path, const char* key) {
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key, 0) == 0) {
      const auto c = line.find(':');
      return c == std::string::npos ? line : line.substr(line.find_first_not_of(" \t", c + 1));
    }
  return "";
}

// ---------------------------------------------------------------------------------------------
// Closed loop: one whole pipe-bride turn at the controller's period (70,000 cycles at 4 ms, the
// run weldpath simulate times), each cycle's theta_next the next cycle's theta, the samples
// taken beforehand. The per-call samples time independent calls between timer reads; here every
// cycle waits for the one before, as in simulate and in the firmware, so what one cycle leaves
// in the store queue or in memory for the next counts too.

struct ClosedLoop {
  std::string name;
  std::string what;
  int cycles = 0;
  int repetitions = 0;
  double min_ns = 0, median_ns = 0;  // per cycle, over the repetitions
};

using CycleFn = CycleResult (*)(const Controller&, const Vec7&, const PathSample&);

ClosedLoop closed_loop(const std::string& name, const std::string& what, const Controller& c,
                       CycleFn cycle, int repetitions) {
  const PipeBride path;
  const int cycles = static_cast<int>(std::lround(path.period_s / c.config.dt));
  std::vector<PathSample> samples(static_cast<std::size_t>(cycles));
  for (int k = 0; k < cycles; ++k)
    samples[static_cast<std::size_t>(k)] = pipe_bride_sample(path, k * c.config.dt);
  const Vec7 start = start_theta(c);
  std::vector<double> ns;
  double sink = 0.0;
  for (int r = 0; r <= repetitions; ++r) {  // the first is a warm-up
    const auto t0 = Clock::now();
    Vec7 theta = start;
    for (const PathSample& d : samples) theta = cycle(c, theta, d).theta_next;
    const auto t1 = Clock::now();
    sink += theta(0);
    if (r > 0) ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / cycles);
  }
  if (!std::isfinite(sink)) std::printf("(closed loop %s: non-finite joints)\n", name.c_str());
  std::sort(ns.begin(), ns.end());
  return {name, what, cycles, repetitions, ns.front(), ns[ns.size() / 2]};
}

CycleResult before_cycle(const Controller& c, const Vec7& theta, const PathSample& d) {
  return arcsym_before::control_cycle(c, theta, d);
}

std::vector<ClosedLoop> closed_loops(const World& w, int repetitions) {
  return {
      closed_loop("arcsym", "control_cycle(), Strategy::mid", w.mid, &control_cycle, repetitions),
      closed_loop("before.arcsym", "the replaced cycle (cycle_before.cpp, libm sin/cos)", w.mid,
                  &before_cycle, repetitions),
      closed_loop("arcsym_joints", "control_cycle() on the Puma as a joint list", w.mid_joints,
                  &control_cycle, repetitions)};
}

// ---------------------------------------------------------------------------------------------
// Google Benchmark: mean per call, one benchmark per variant, states cycled.

World* g_world = nullptr;

void register_gbench(const std::vector<Variant>& vs) {
  for (const Variant& v : vs) {
    if (v.name == "timer_overhead") continue;
    benchmark::RegisterBenchmark(v.name.c_str(), [v](benchmark::State& st) {
      World& w = *g_world;
      const std::size_t n = w.states.size();
      std::size_t i = 0;
      for (auto _ : st) {
        v.call(w, i);
        if (++i == n) i = 0;
      }
      st.SetItemsProcessed(st.iterations());
    });
  }
}

int usage() {
  std::fprintf(stderr,
               "usage: arcsym_bench_cycle [--json PATH] [--hist PATH] [--rounds N] [--states N]\n"
               "                          [--no-gbench] [--callgrind VARIANT --cycles N]\n"
               "                          [--callgrind-per-state VARIANT] [--list]\n"
               "                          [Google Benchmark flags]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path, hist_path, callgrind_variant, per_state_variant;
  int rounds = 600, n_states = 256;
  long cycles = 100000;
  bool gbench = true, list = false;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "arcsym_bench_cycle: %s needs a value\n", a.c_str());
        std::exit(usage());
      }
      return argv[++i];
    };
    if (a == "--json")
      json_path = value();
    else if (a == "--hist")
      hist_path = value();
    else if (a == "--rounds")
      rounds = std::atoi(value().c_str());
    else if (a == "--states")
      n_states = std::atoi(value().c_str());
    else if (a == "--cycles")
      cycles = std::atol(value().c_str());
    else if (a == "--callgrind")
      callgrind_variant = value();
    else if (a == "--callgrind-per-state")
      per_state_variant = value();
    else if (a == "--no-gbench")
      gbench = false;
    else if (a == "--list")
      list = true;
    else if (a == "--help" || a == "-h")
      return usage();
    else
      rest.push_back(argv[i]);
  }
  if (rounds < 1 || n_states < 8 || cycles < 1) return usage();

  const std::vector<Variant> vs = variants();
  if (list) {
    for (const Variant& v : vs) std::printf("%-30s %s\n", v.name.c_str(), v.what.c_str());
    return 0;
  }
  World w = make_world(n_states);
  g_world = &w;
  // Parts after chain_state read w.cs: give them a valid Jacobian to start from.
  w.cs = chain_state(w.mid.config.model.chain, w.states[0].theta);

  if (!check_agreement(w)) {
    std::fprintf(stderr,
                 "arcsym_bench_cycle: ABORT: the variants do not compute the same joint rates "
                 "(tolerance %g rad/s); nothing is timed\n",
                 kAgreeTolerance);
    return 3;
  }

  auto find = [&](const std::string& name) -> const Variant* {
    for (const Variant& v : vs)
      if (v.name == name) return &v;
    std::fprintf(stderr, "arcsym_bench_cycle: unknown variant '%s' (see --list)\n", name.c_str());
    std::exit(2);
  };
  if (!callgrind_variant.empty()) {
    const Variant* v = find(callgrind_variant);
    const std::size_t n = w.states.size();
    for (std::size_t i = 0; i < n; ++i) v->call(w, i);  // warm: lazy binding is not the cycle
    CALLGRIND_START_INSTRUMENTATION;
    CALLGRIND_ZERO_STATS;
    std::size_t i = 0;
    for (long c = 0; c < cycles; ++c) {
      v->call(w, i);
      if (++i == n) i = 0;
    }
    CALLGRIND_DUMP_STATS_AT(callgrind_variant.c_str());
    CALLGRIND_STOP_INSTRUMENTATION;
    std::printf("callgrind: %ld calls of %s over %zu states\n", cycles, v->name.c_str(), n);
    return 0;
  }
  if (!per_state_variant.empty()) {
    const Variant* v = find(per_state_variant);
    const std::size_t n = w.states.size();
    for (std::size_t i = 0; i < n; ++i) v->call(w, i);
    CALLGRIND_START_INSTRUMENTATION;
    for (std::size_t i = 0; i < n; ++i) {
      CALLGRIND_ZERO_STATS;
      v->call(w, i);
      CALLGRIND_DUMP_STATS_AT("state");
    }
    CALLGRIND_STOP_INSTRUMENTATION;
    std::printf("callgrind: one dump per state, %zu states of %s\n", n, v->name.c_str());
    return 0;
  }

  std::printf("per-call samples: %d rounds x %zu states per variant, interleaved\n", rounds,
              w.states.size());
  const std::vector<Sampled> sampled = sample_all(w, vs, rounds);
  const Stats& base = sampled[0].stats;
  double overhead = 0;
  for (std::size_t k = 0; k < vs.size(); ++k)
    if (vs[k].name == "timer_overhead") overhead = sampled[k].stats.p50;

  std::printf("\n%-30s %9s %9s %9s %9s %10s %9s %11s %11s\n", "variant (ns per call)", "median",
              "p99", "p99.9", "max", "max/med", "ratio", "state-min", "st-max/st-med");
  for (std::size_t k = 0; k < vs.size(); ++k) {
    const Stats& s = sampled[k].stats;
    std::printf("%-30s %9.0f %9.0f %9.0f %9.0f %10.2f %9.2f %5.0f..%-5.0f %11.2f\n",
                vs[k].name.c_str(), s.p50, s.p99, s.p999, s.max, s.max / s.p50, s.p50 / base.p50,
                s.state_min_median, s.state_min_max, s.state_min_max / s.state_min_median);
  }
  std::printf(
      "(every sample includes the timer pair, median %.0f ns: timer_overhead row;\n"
      " state-min: per state, the fastest of its %d calls, median..max over states)\n",
      overhead, rounds);
  std::printf("ratio = variant median / arcsym median; net of the timer: ");
  for (std::size_t k = 1; k < vs.size() && vs[k].headline; ++k)
    std::printf("%s %.2f  ", vs[k].name.c_str(),
                (sampled[k].stats.p50 - overhead) / (base.p50 - overhead));
  std::printf("\n");

  const std::vector<ClosedLoop> loops = closed_loops(w, 15);
  std::printf("\nclosed loop: one pipe-bride turn, each cycle fed the one before's theta_next\n");
  std::printf("%-30s %9s %9s %9s %9s\n", "variant (ns per cycle)", "cycles", "min", "median",
              "ratio");
  for (const ClosedLoop& l : loops)
    std::printf("%-30s %9d %9.1f %9.1f %9.2f\n", l.name.c_str(), l.cycles, l.min_ns, l.median_ns,
                l.median_ns / loops[0].median_ns);
  std::printf("(median and min over %d turns; a turn's 70,000 cycles at 4 ms are 280 s of weld)\n",
              loops[0].repetitions);

  nlohmann::json j;
  j["benchmark"] = "arcsym_bench_cycle";
  j["unit"] = "ns";
  j["rounds"] = rounds;
  j["states"] = w.states.size();
  j["agreement_tolerance_rad_s"] = kAgreeTolerance;
  j["timer_overhead_ns"] = overhead;
  std::string load;
  std::getline(std::ifstream("/proc/loadavg"), load);
  j["machine"] = {{"model_name", read_first_line("/proc/cpuinfo", "model name")},
                  {"loadavg_at_end", load}};
  j["histogram"] = {
      {"kind", "log10"}, {"lo_ns", Histogram::lo}, {"bins_per_decade", Histogram::per_decade}};
  for (std::size_t k = 0; k < vs.size(); ++k) {
    const Stats& s = sampled[k].stats;
    nlohmann::json v = {
        {"name", vs[k].name},
        {"what", vs[k].what},
        {"headline", vs[k].headline},
        {"n", s.n},
        {"min", s.min},
        {"median", s.p50},
        {"p90", s.p90},
        {"p99", s.p99},
        {"p99_9", s.p999},
        {"max", s.max},
        {"mean", s.mean},
        {"state_min_median", s.state_min_median},
        {"state_min_max", s.state_min_max},
        {"ratio_to_arcsym_median", s.p50 / base.p50},
        {"ratio_to_arcsym_median_net_of_timer", (s.p50 - overhead) / (base.p50 - overhead)},
        {"histogram", Histogram::of(sampled[k].samples)}};
    j["variants"].push_back(v);
  }
  for (const ClosedLoop& l : loops)
    j["closed_loop"].push_back({{"name", l.name},
                                {"what", l.what},
                                {"cycles", l.cycles},
                                {"repetitions", l.repetitions},
                                {"min_ns_per_cycle", l.min_ns},
                                {"median_ns_per_cycle", l.median_ns},
                                {"real_time_factor", w.mid.config.dt * 1e9 / l.median_ns}});
  if (!json_path.empty()) {
    std::ofstream(json_path) << j.dump(2) << "\n";
    std::printf("wrote %s\n", json_path.c_str());
  }
  if (!hist_path.empty()) {
    // Columns: bin lower edge [ns], then one fraction-of-calls column per headline variant.
    std::ofstream h(hist_path);
    h << "ns";
    std::vector<std::vector<std::uint64_t>> hs;
    for (std::size_t k = 0; k < vs.size(); ++k)
      if (vs[k].headline) {
        h << " " << vs[k].name;
        hs.push_back(Histogram::of(sampled[k].samples));
      }
    h << "\n";
    for (int b = 0; b < Histogram::bins; ++b) {
      h << Histogram::edge(b);
      for (const auto& x : hs) {
        std::uint64_t total = 0;
        for (std::uint64_t c : x) total += c;
        h << " "
          << static_cast<double>(x[static_cast<std::size_t>(b)]) / static_cast<double>(total);
      }
      h << "\n";
    }
    std::printf("wrote %s\n", hist_path.c_str());
  }

  if (gbench) {
    std::printf("\nGoogle Benchmark (mean per call, states cycled):\n");
    std::fflush(stdout);
    register_gbench(vs);
    int gargc = static_cast<int>(rest.size());
    benchmark::Initialize(&gargc, rest.data());
    if (benchmark::ReportUnrecognizedArguments(gargc, rest.data())) return 2;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
  }
  return 0;
}
