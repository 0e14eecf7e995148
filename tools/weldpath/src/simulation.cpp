#include "simulation.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <thread>

#include <Eigen/QR>

#include "arcsym/kinematics/kinematics.hpp"
#include "pass_feeder.hpp"

namespace weldpath {

using arcsym::Vec6;
using arcsym::Vec7;

arcsym::Strategy parse_strategy(const std::string& s) {
  arcsym::Strategy out{};
  if (!arcsym::parse_strategy(s, out))
    throw std::runtime_error("unknown strategy '" + s + "' (none, mid, mean)");
  return out;
}

std::vector<std::string> strategy_names() {
  return {arcsym::kStrategyNames.begin(), arcsym::kStrategyNames.end()};
}

namespace {

constexpr long kMaxCycles = 100'000'000;  // 111 h of path at 4 ms: a typo guard, not a limit

int steps_per_turn(const WeldPath& path, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::runtime_error("cycle period must be > 0");
  const double n = path.duration() / dt;
  const double rounded = std::round(n);
  if (rounded < 1.0 || std::abs(n - rounded) > 1e-6)
    throw std::runtime_error("cycle period " + std::to_string(dt * 1e3) +
                             " ms does not divide the path duration " +
                             std::to_string(path.duration()) + " s into whole cycles");
  return static_cast<int>(rounded);
}

/// The first pose's configuration for controller c; throws when the pose is out of reach.
arcsym::IkResult start_configuration(const arcsym::Controller& c, const WeldPath& path,
                                     const SimulationOptions& o) {
  const arcsym::PathSample s0 = arcsym::to_base_frame(o.placement, path.sample(0.0));
  const arcsym::IkResult ik = arcsym::solve_initial_configuration(c, s0.pose, o.seed);
  if (!ik.converged && (ik.position_error > 1e-9 || ik.axis_error > 1e-9))
    throw std::runtime_error("start pose unreachable from the seed: position error " +
                             std::to_string(ik.position_error) + " m, axis error " +
                             std::to_string(ik.axis_error) + " rad after " +
                             std::to_string(ik.iterations) + " iterations");
  return ik;
}

/// The path's desired samples in the base frame, one per cycle of a turn (sample k at k dt):
/// every turn and every eq. 8 iteration meets the same ones, so they are taken once. With
/// threads > 1 the range is split between that many threads (each sample stands alone).
std::vector<arcsym::PathSample> sample_turn(const WeldPath& path, const arcsym::Pose& placement,
                                            int steps, double dt, int threads) {
  std::vector<arcsym::PathSample> out(static_cast<std::size_t>(steps));
  auto fill = [&](int begin, int end) {
    for (int k = begin; k < end; ++k)
      out[static_cast<std::size_t>(k)] =
          arcsym::to_base_frame(placement, path.sample(static_cast<double>(k) * dt));
  };
  const int parts = std::clamp(threads, 1, 8);
  if (parts == 1 || steps < 4096) {
    fill(0, steps);
    return out;
  }
  std::vector<std::thread> helpers;
  for (int i = 1; i < parts; ++i)
    helpers.emplace_back(fill, static_cast<int>(static_cast<long>(steps) * i / parts),
                         static_cast<int>(static_cast<long>(steps) * (i + 1) / parts));
  fill(0, static_cast<int>(steps / parts));
  for (std::thread& t : helpers) t.join();
  return out;
}

/// Mean of joints 1-6 over one turn (eq. 8; the rectangle rule is exact for the trapezoid of
/// a closed path since the last sample equals the first).
Vec6 mean_over_turn(const arcsym::Controller& c, const WeldPath& path, const SimulationOptions& o,
                    const std::vector<arcsym::PathSample>& samples) {
  const arcsym::IkResult ik = start_configuration(c, path, o);
  Vec7 theta = ik.theta;
  Vec6 sum = Vec6::Zero();
  for (const arcsym::PathSample& d : samples) {
    sum += theta.head<6>();
    theta = arcsym::control_cycle(c, theta, d).theta_next;
  }
  return sum / static_cast<double>(samples.size());
}

JointFigures figures(const std::vector<TrajectoryRow>& rows, std::size_t first, std::size_t last,
                     const arcsym::JointLimits& limits, double margin) {
  JointFigures f;
  f.min = rows[first].theta.head<6>();
  f.max = f.min;
  for (std::size_t i = first; i <= last; ++i) {
    f.min = f.min.cwiseMin(rows[i].theta.head<6>());
    f.max = f.max.cwiseMax(rows[i].theta.head<6>());
  }
  f.range = f.max - f.min;
  f.min_margin = (f.min - limits.min).cwiseMin(limits.max - f.max);
  f.cyclic_error = (rows[last].theta.head<6>() - rows[first].theta.head<6>()).cwiseAbs().maxCoeff();
  f.limits_respected = (f.min_margin.array() >= margin).all();
  f.start_s = rows[first].t;
  f.end_s = rows[last].t;
  return f;
}

/// Eq. 8 by fixed-point iteration from first_bar, accelerated by Anderson mixing when
/// o.mean_acceleration > 0. Reads the path, its turn's samples and cfg (whose theta_bar it sets
/// for each turn); fills r.mean_iterations and r.mean_converged; returns theta_Lambda.
Vec6 iterate_mean(const WeldPath& path, const SimulationOptions& o, arcsym::ControllerConfig cfg,
                  const std::vector<arcsym::PathSample>& samples, const Vec6& first_bar,
                  SimulationResult& r) {
  // Eq. 8 by fixed-point iteration: start from theta_R, run a turn, take its mean, repeat.
  Vec6 bar = first_bar;
  // Anderson mixing (o.mean_acceleration > 0): the next guess is the combination of the last
  // few images g(x) whose residuals g(x) - x cancel best in least squares, instead of the
  // last image alone. Stopping is the same test on the same quantity (|g(x) - x| below the
  // tolerance, g(x) the answer), so both converge to the fixed point to the same tolerance;
  // the mixing needs far fewer turns where the plain iteration contracts slowly.
  const int m = std::clamp(o.mean_acceleration, 0, 5);
  Vec6 xs[6], gs[6];  // the last m + 1 guesses and their images
  int stored = 0;
  double last_residual = std::numeric_limits<double>::infinity();
  for (int i = 1; i <= o.mean_max_iterations; ++i) {
    cfg.theta_bar = bar;
    const Vec6 next = mean_over_turn(arcsym::make_controller(cfg), path, o, samples);
    const double change = (next - bar).cwiseAbs().maxCoeff();
    r.mean_iterations = i;
    if (o.on_mean_iteration) o.on_mean_iteration(i, change);
    if (change < o.mean_tolerance || m == 0 || !std::isfinite(change)) {
      bar = next;
      if (change < o.mean_tolerance) {
        r.mean_converged = true;
        break;
      }
      continue;
    }
    // A residual that grew means the history describes the map badly here: start again.
    if (change > last_residual) stored = 0;
    last_residual = change;
    if (stored == m + 1) {
      for (int k = 1; k <= m; ++k) xs[k - 1] = xs[k], gs[k - 1] = gs[k];
      --stored;
    }
    xs[stored] = bar;
    gs[stored] = next;
    ++stored;
    if (stored < 2) {
      bar = next;
      continue;
    }
    // min |f_last - dF gamma|, f = g - x, dF's columns the differences of successive f.
    const int cols = stored - 1;
    Eigen::Matrix<double, 6, Eigen::Dynamic> dF(6, cols), dG(6, cols);
    for (int k = 0; k < cols; ++k) {
      dF.col(k) = (gs[k + 1] - xs[k + 1]) - (gs[k] - xs[k]);
      dG.col(k) = gs[k + 1] - gs[k];
    }
    const Vec6 f = gs[stored - 1] - xs[stored - 1];
    const Eigen::VectorXd gamma = dF.completeOrthogonalDecomposition().solve(f);
    const Vec6 mixed = gs[stored - 1] - dG * gamma;
    bar = mixed.allFinite() ? mixed : next;
  }
  return bar;
}

/// The final pass: o.turns turns of `steps` cycles from the start configuration, with cfg
/// (theta_bar settled). Reads the path (or its turn's samples) and o; fills r.start,
/// r.steps_per_turn, r.rows (one per cycle and the end) and the run's error and conditioning
/// figures. Returns the number of cycles.
std::size_t run_pass(const WeldPath& path, const SimulationOptions& o,
                     const arcsym::ControllerConfig& cfg, int steps,
                     const std::vector<arcsym::PathSample>& samples, SimulationResult& r) {
  const arcsym::Controller c = arcsym::make_controller(cfg);
  r.start = start_configuration(c, path, o);
  r.steps_per_turn = steps;
  const std::size_t cycles = static_cast<std::size_t>(steps) * o.turns;
  Vec7 theta = r.start.theta;
  // One cycle of the pass: desired sample d, row k filled with the state at the cycle's start.
  auto cycle = [&](std::size_t k, const arcsym::PathSample& d, TrajectoryRow& row) {
    const arcsym::CycleResult cr = arcsym::control_cycle(c, theta, d);
    row.t = static_cast<double>(k) * cfg.dt;
    row.theta = theta;
    row.p = cr.tool.p;
    row.q = cr.tool.R.col(2);
    r.max_position_error = std::max(r.max_position_error, cr.position_error);
    r.max_axis_error = std::max(r.max_axis_error, cr.axis_error);
    r.min_rcond = std::min(r.min_rcond, cr.rcond);
    r.near_singular_cycles += cr.status == arcsym::CycleStatus::near_singular;
    r.bad_input_cycles += cr.status == arcsym::CycleStatus::bad_input;
    theta = cr.theta_next;
  };
  const std::size_t per_turn = static_cast<std::size_t>(steps);
  if (o.threads > 1) {
    PassFeeder feeder(path, o.placement, cfg.dt, per_turn, samples.empty() ? nullptr : &samples,
                      r.rows, cycles + 1);
    for (std::size_t k = 0; k < cycles; ++k) cycle(k, feeder.sample(k), feeder.row(k));
    feeder.row(cycles);
    feeder.finish();
  } else {
    r.rows.resize(cycles + 1);
    for (std::size_t k = 0; k < cycles; ++k) {
      const std::size_t i = k % per_turn;
      cycle(k,
            samples.empty()
                ? arcsym::to_base_frame(o.placement, path.sample(static_cast<double>(i) * cfg.dt))
                : samples[i],
            r.rows[k]);
    }
  }
  {
    const arcsym::Pose end = arcsym::forward_kinematics(cfg.model.chain, theta);
    TrajectoryRow& row = r.rows[cycles];
    row.t = static_cast<double>(cycles) * cfg.dt;
    row.theta = theta;
    row.p = end.p;
    row.q = end.R.col(2);
  }

  return cycles;
}

/// The joint figures of the whole run and of each turn (a closed path's turns of `steps`
/// cycles, or the turns a ramped run's path names). Reads r.rows; fills r.whole and r.per_turn.
void turn_figures(const WeldPath& path, const SimulationOptions& o,
                  const arcsym::ControllerConfig& cfg, int steps, std::size_t cycles,
                  SimulationResult& r) {
  r.whole = figures(r.rows, 0, cycles, cfg.model.limits, o.limit_margin);
  // A pass holding several turns (a ramped pipe-bride run): each turn from where the previous
  // one ended, at the cycle nearest to where the path says it ends.
  const std::vector<double> ends = path.closed() ? std::vector<double>{} : path.turn_ends();
  std::size_t first = 0;
  for (const double end : ends) {
    const auto last = std::min(cycles, static_cast<std::size_t>(std::llround(end / cfg.dt)));
    if (last <= first) continue;
    r.per_turn.push_back(figures(r.rows, first, last, cfg.model.limits, o.limit_margin));
    first = last;
  }
  if (!ends.empty()) r.per_turn.back().ends_at_rest = path.ends_at_rest();
  for (int j = 0; ends.empty() && j < o.turns; ++j) {
    const std::size_t from = static_cast<std::size_t>(j) * steps;
    const std::size_t to = static_cast<std::size_t>(j + 1) * steps;
    // A turn that is the whole run has the run's figures (a pass over every row spared).
    r.per_turn.push_back(from == 0 && to == cycles
                             ? r.whole
                             : figures(r.rows, from, to, cfg.model.limits, o.limit_margin));
  }
}

}  // namespace

SimulationResult simulate(const WeldPath& path, const SimulationOptions& o) {
  if (o.turns < 1) throw std::runtime_error("turns must be >= 1");
  if (o.turns > 1 && !path.closed())
    throw std::runtime_error("the path is not closed: only one turn can be simulated");
  arcsym::ControllerConfig cfg = o.controller;
  if (!(cfg.allowable_deviation.array() > 0.0).all())
    throw std::runtime_error("allowable deviations must be > 0");
  const int steps = steps_per_turn(path, cfg.dt);
  if (static_cast<long>(steps) * o.turns > kMaxCycles)
    throw std::runtime_error("run too long: " + std::to_string(static_cast<long>(steps) * o.turns) +
                             " cycles");

  // The eq. 8 iteration runs the same turn many times: its samples are taken once.
  const std::vector<arcsym::PathSample> samples =
      cfg.strategy == arcsym::Strategy::mean
          ? sample_turn(path, o.placement, steps, cfg.dt, o.threads)
          : std::vector<arcsym::PathSample>{};
  SimulationResult r;
  r.strategy = cfg.strategy;
  const arcsym::Vec6 first_bar = o.theta_bar ? *o.theta_bar : cfg.model.theta_R;
  if (cfg.strategy == arcsym::Strategy::mid) cfg.theta_bar = first_bar;
  if (cfg.strategy == arcsym::Strategy::mean) {
    cfg.theta_bar = iterate_mean(path, o, cfg, samples, first_bar, r);
  }
  r.theta_bar = cfg.theta_bar;

  const std::size_t cycles = run_pass(path, o, cfg, steps, samples, r);
  turn_figures(path, o, cfg, steps, cycles, r);
  // Cyclic error of the whole run is that of its last turn, as summary.json defines it.
  r.whole.cyclic_error = r.per_turn.back().cyclic_error;
  return r;
}

std::uint64_t trajectory_checksum(const std::vector<TrajectoryRow>& rows) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](double v) {
    const auto bits = std::bit_cast<std::uint64_t>(v);
    for (int i = 0; i < 8; ++i) {
      h ^= (bits >> (8 * i)) & 0xffU;
      h *= 1099511628211ULL;
    }
  };
  for (const TrajectoryRow& row : rows) {
    mix(row.t);
    for (int i = 0; i < 7; ++i) mix(row.theta(i));
    for (int i = 0; i < 3; ++i) mix(row.p(i));
    for (int i = 0; i < 3; ++i) mix(row.q(i));
  }
  return h;
}

}  // namespace weldpath
