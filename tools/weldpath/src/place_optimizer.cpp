#include "place_optimizer.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlopt.hpp>

#include "arcsym/kinematics/angles.hpp"

#include "cli_values.hpp"

namespace weldpath {

using arcsym::Vec6;

PlacementParams PlacementParams::from_array(const std::array<double, 6>& a) {
  return {a[0], a[1], a[2], a[3], a[4], a[5]};
}

arcsym::Vec7 paper_seed() {
  constexpr double pi = std::numbers::pi;
  arcsym::Vec7 s;
  s << pi / 2, -pi / 3, pi, 0.0, pi / 3, 0.0, 0.0;
  return s;
}

arcsym::Pose placement_pose(const PlacementParams& p) {
  return placement_from_values(p.x, p.y, p.z, p.yaw, p.roll, p.pitch);
}

PlacementBounds parse_bounds(const std::string& text) {
  static const char* names[6] = {"x", "y", "z", "yaw", "roll", "pitch"};
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) parts.push_back(item);
  if (parts.size() != 4 && parts.size() != 6)
    throw std::runtime_error(
        "--bounds: expected x0:x1,y0:y1,z0:z1,yaw0:yaw1[,roll0:roll1,pitch0:pitch1], got " +
        std::to_string(parts.size()) + " ranges");
  std::array<double, 6> lo{}, hi{};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    std::string r = parts[i];
    std::replace(r.begin(), r.end(), ':', ',');
    const std::vector<double> v = parse_numbers(r, 2, std::string("--bounds ") + names[i]);
    if (v[0] > v[1])
      throw std::runtime_error(std::string("--bounds ") + names[i] + ": lower bound above upper");
    lo[i] = v[0];
    hi[i] = v[1];
  }
  PlacementBounds b;
  b.lo = PlacementParams::from_array(lo);
  b.hi = PlacementParams::from_array(hi);
  b.tilt = parts.size() == 6;
  return b;
}

double placement_objective(const arcsym::ControllerConfig& c, const Vec6& theta_lambda) {
  return ((theta_lambda - c.model.theta_R).cwiseQuotient(c.allowable_deviation)).norm();
}

SimulationOptions placement_simulation_options(const PlaceOptions& o, const PlacementParams& p,
                                               double cycle_s, int turns, double mean_tolerance) {
  SimulationOptions s;
  s.controller = o.controller;
  s.controller.strategy = arcsym::Strategy::mean;
  s.controller.dt = cycle_s;
  s.turns = turns;
  s.placement = placement_pose(p);
  s.seed = o.seed;
  s.mean_max_iterations = o.mean_max_iterations;
  s.mean_tolerance = mean_tolerance;
  s.limit_margin = o.margin;
  return s;
}

namespace {

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

/// Per joint, the 2 pi branch (a shift of -2..2 turns) with the widest margin over all of r's
/// checked turns, ties going to the one whose theta_bar lies nearest theta_R. Returns the shifts
/// in turns.
Vec6 widest_branches(const SimulationResult& r, const PlaceOptions& o) {
  const arcsym::JointLimits& lim = o.controller.model.limits;
  constexpr double two_pi = 2.0 * std::numbers::pi;
  Vec6 branch_shift = Vec6::Zero();
  for (int i = 0; i < 6; ++i) {
    double best_margin = -std::numeric_limits<double>::infinity(), best_dist = 0.0;
    for (int k = -2; k <= 2; ++k) {
      const double sh = k * two_pi;
      double m = std::numeric_limits<double>::infinity();
      for (const JointFigures& f : r.per_turn)
        m = std::min({m, f.min(i) + sh - lim.min(i), lim.max(i) - (f.max(i) + sh)});
      const double dist = std::abs(r.theta_bar(i) + sh - o.controller.model.theta_R(i));
      if (m > best_margin + 1e-12 || (std::abs(m - best_margin) <= 1e-12 && dist < best_dist)) {
        best_margin = m;
        best_dist = dist;
        branch_shift(i) = k;
      }
    }
  }
  return branch_shift;
}

/// The figures of r on the branches e.branch_shift: theta_Lambda and the objective, the margins
/// per joint and per turn, the cyclic errors, the tracking errors, the conditioning, the turns
/// inside limits - margin, the last turn's mean. Reads e.branch_shift; fills the rest of e's
/// figures.
void fill_figures(const SimulationResult& r, const PlaceOptions& o, double margin,
                  PlacementEvaluation& e) {
  const arcsym::JointLimits& lim = o.controller.model.limits;
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const Vec6 shift = e.branch_shift * two_pi;
  e.theta_lambda = r.theta_bar + shift;
  e.objective = placement_objective(o.controller, e.theta_lambda);
  e.joint_min_margin = Vec6::Constant(std::numeric_limits<double>::infinity());
  for (const JointFigures& f : r.per_turn) {
    const Vec6 m = (f.min + shift - lim.min).cwiseMin(lim.max - (f.max + shift));
    e.joint_min_margin = e.joint_min_margin.cwiseMin(m);
    e.cyclic_errors.push_back(f.cyclic_error);
    e.turn_min_margins.push_back(m.minCoeff());
  }
  e.min_margin = e.joint_min_margin.minCoeff();
  e.max_position_error = r.max_position_error;
  e.max_axis_error = r.max_axis_error;
  e.min_rcond = r.min_rcond;
  while (e.turns_within_limits < static_cast<int>(e.turn_min_margins.size()) &&
         e.turn_min_margins[static_cast<std::size_t>(e.turns_within_limits)] >= margin)
    ++e.turns_within_limits;
  const std::size_t steps = static_cast<std::size_t>(r.steps_per_turn);
  const std::size_t first = r.rows.size() - 1 - steps;
  Vec6 sum = Vec6::Zero();
  for (std::size_t k = first; k < first + steps; ++k) sum += r.rows[k].theta.head<6>();
  e.last_turn_mean = sum / static_cast<double>(steps) + shift;
}

/// Judges e's figures against the stage's bounds (margin and cyclic tolerance as the stage
/// demands them; verify: the fine cycle's tracking bounds): violations, each >= 0 and about 1
/// per "order of magnitude" or per 0.1 rad, become the penalty and the reasons. Reads e's
/// figures and r's convergence; fills e.feasible, e.penalty, e.value and e.reason.
void judge(const SimulationResult& r, const PlaceOptions& o, bool verify, double margin,
           double cyclic_tolerance, PlacementEvaluation& e) {
  double v = 0.0;
  std::vector<std::string> why;
  if (!r.mean_converged) {
    v += 1.0;
    why.push_back("theta_Lambda iteration did not converge in " +
                  std::to_string(r.mean_iterations) + " iterations");
  }
  if (e.min_margin < margin) {
    v += (margin - e.min_margin) / 0.1;
    int joint = 0;
    e.joint_min_margin.minCoeff(&joint);
    why.push_back("joint " + std::to_string(joint + 1) +
                  fmt(" comes within %.1f deg of a limit (margin %.1f deg); ",
                      e.min_margin * arcsym::kDegPerRad, margin * arcsym::kDegPerRad) +
                  std::to_string(e.turns_within_limits) + " turn(s) inside");
  }
  double worst_cyclic = 0.0;
  for (std::size_t j = 1; j < e.cyclic_errors.size(); ++j)
    worst_cyclic = std::max(worst_cyclic, e.cyclic_errors[j]);
  if (worst_cyclic > cyclic_tolerance) {
    v += std::log10(worst_cyclic / cyclic_tolerance);
    why.push_back(fmt("not cyclic from turn 2 (cyclic error up to %.2g rad)", worst_cyclic));
  }
  const double pos_bound = verify ? o.verify_max_position_error : o.search_max_position_error;
  const double axis_bound = verify ? o.verify_max_axis_error : o.search_max_axis_error;
  if (e.max_position_error > pos_bound) {
    v += std::log10(e.max_position_error / pos_bound);
    why.push_back(fmt("tip error %.2g m above %.2g m", e.max_position_error, pos_bound));
  }
  if (e.max_axis_error > axis_bound) {
    v += std::log10(e.max_axis_error / axis_bound);
    why.push_back(fmt("axis error %.2g rad above %.2g rad", e.max_axis_error, axis_bound));
  }
  if (e.min_rcond < o.rcond_floor) {
    v += std::log10(o.rcond_floor / std::max(e.min_rcond, 1e-300));
    why.push_back(fmt("conditioning %.2g below the floor %.2g", e.min_rcond, o.rcond_floor));
  }
  e.feasible = why.empty();
  e.penalty = e.feasible ? 0.0 : kInfeasibleStep + v;
  e.value = (o.objective == PlaceObjective::margin ? -e.min_margin : e.objective) + e.penalty;
  for (std::size_t i = 0; i < why.size(); ++i) e.reason += (i ? "; " : "") + why[i];
}

}  // namespace

PlacementEvaluation evaluate_placement(const WeldPath& path, const PlaceOptions& o,
                                       const PlacementParams& p, Stage stage,
                                       const Vec6* first_guess) {
  const bool verify = stage == Stage::verify;
  const double margin = verify ? o.margin : o.margin + o.search_margin_slack;
  const double cyclic_tolerance = verify ? o.cyclic_tolerance : 0.1 * o.cyclic_tolerance;
  PlacementEvaluation e;
  e.params = p;
  e.cycle_s = verify ? o.verify_cycle_s : o.search_cycle_s;
  const auto t0 = std::chrono::steady_clock::now();
  SimulationResult r;
  try {
    SimulationOptions so = placement_simulation_options(
        o, p, e.cycle_s, o.check_turns, verify ? o.verify_mean_tolerance : o.search_mean_tolerance);
    if (first_guess) so.theta_bar = *first_guess;
    if (!verify) so.mean_acceleration = o.search_mean_acceleration;
    r = simulate(path, so);
  } catch (const std::runtime_error& ex) {
    e.reason = std::string("unreachable: ") + ex.what();
    e.value = e.penalty = kUnreachablePenalty;
    e.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return e;
  }
  e.reachable = true;
  e.mean_converged = r.mean_converged;
  e.mean_iterations = r.mean_iterations;
  e.branch_shift = widest_branches(r, o);
  fill_figures(r, o, margin, e);
  if (!std::isfinite(e.objective) || !std::isfinite(e.min_margin) || r.bad_input_cycles > 0) {
    e.value = e.penalty = kUnreachablePenalty;
    e.reason = "the simulation produced non-finite joint values";
    return e;
  }
  judge(r, o, verify, margin, cyclic_tolerance, e);
  e.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

namespace {

/// Evaluates `points` on up to `jobs` threads; slot i holds point i's result, so the output does
/// not depend on the thread count or scheduling.
std::vector<PlacementEvaluation> evaluate_batch(
    const WeldPath& path, const PlaceOptions& o, const std::vector<PlacementParams>& points,
    const std::function<void(const PlacementEvaluation&)>& done) {
  std::vector<PlacementEvaluation> out(points.size());
  std::atomic<std::size_t> next{0};
  std::mutex m;
  auto work = [&] {
    for (std::size_t i = next++; i < points.size(); i = next++) {
      out[i] = evaluate_placement(path, o, points[i], Stage::search);
      std::lock_guard<std::mutex> lock(m);
      if (done) done(out[i]);
    }
  };
  const int n = std::clamp(o.jobs, 1, 64);
  std::vector<std::thread> threads;
  for (int t = 1; t < n; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  return out;
}

/// Searched coordinates: those with a non-empty range.
std::vector<int> active_dims(const PlacementBounds& b) {
  std::vector<int> d;
  const auto lo = b.lo.array(), hi = b.hi.array();
  for (int i = 0; i < 6; ++i)
    if (hi[static_cast<std::size_t>(i)] > lo[static_cast<std::size_t>(i)]) d.push_back(i);
  return d;
}

PlacementParams clamp_to(const PlacementBounds& b, const PlacementParams& p) {
  auto a = p.array();
  const auto lo = b.lo.array(), hi = b.hi.array();
  for (std::size_t i = 0; i < 6; ++i) a[i] = std::clamp(a[i], lo[i], hi[i]);
  return PlacementParams::from_array(a);
}

/// Lexicographic on (value, order of evaluation): the first of equal values wins.
bool better(const PlacementEvaluation& a, const PlacementEvaluation& b) {
  return a.value < b.value;
}

/// The indices of history, best first (equal values in the order of evaluation).
std::vector<std::size_t> best_first(const std::vector<PlacementEvaluation>& history) {
  std::vector<std::size_t> order(history.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return better(history[a], history[b]); });
  return order;
}

/// Appends evals to res.history in order; the first that beats best_value becomes res.best (and
/// its value best_value), and so on.
void record(const std::vector<PlacementEvaluation>& evals, PlaceResult& res, double& best_value) {
  for (const PlacementEvaluation& e : evals) {
    res.history.push_back(e);
    if (e.value < best_value) {
      best_value = e.value;
      res.best = e;
    }
  }
}

/// The search's first points: the start (clamped to the box) and a lattice of cell centres, n
/// points per searched coordinate (dims) with 1 + n^d at most half of o.max_evals, n at most
/// o.lattice_points. Fills n with the lattice's points per coordinate.
std::vector<PlacementParams> lattice(const PlaceOptions& o, const std::vector<int>& dims, int& n) {
  const auto lo = o.bounds.lo.array(), hi = o.bounds.hi.array();
  std::vector<PlacementParams> points{clamp_to(o.bounds, o.start)};
  n = std::max(1, o.lattice_points);
  const int d = static_cast<int>(dims.size());
  auto lattice_size = [d](int k) { return std::pow(static_cast<double>(k), d); };
  while (n > 1 && 1.0 + lattice_size(n) > std::max(1.0, o.max_evals / 2.0)) --n;
  if (n > 1 || d == 0) {
    const long count = static_cast<long>(lattice_size(n));
    for (long idx = 0; idx < count && d > 0; ++idx) {
      auto a = o.bounds.lo.array();
      long rest = idx;
      for (int k = 0; k < d; ++k) {
        const auto i = static_cast<std::size_t>(dims[static_cast<std::size_t>(k)]);
        const long cell = rest % n;
        rest /= n;
        a[i] = lo[i] + (static_cast<double>(cell) + 0.5) / n * (hi[i] - lo[i]);
      }
      points.push_back(PlacementParams::from_array(a));
    }
  }
  return points;
}

/// Step 1: evaluates the lattice's points (on o.jobs threads) and records them in point order in
/// res.history, res.best and best_value. The progress comes from the threads in completion order.
void search_lattice(const WeldPath& path, const PlaceOptions& o,
                    const std::vector<PlacementParams>& points, PlaceResult& res,
                    double& best_value) {
  int done_count = 0;
  double best_seen = std::numeric_limits<double>::infinity();
  const std::vector<PlacementEvaluation> evals =
      evaluate_batch(path, o, points, [&](const PlacementEvaluation& e) {
        ++done_count;
        best_seen = std::min(best_seen, e.value);
        if (o.on_progress) o.on_progress("lattice", done_count, o.max_evals, best_seen, e.value);
      });
  record(evals, res, best_value);
}

/// One bounded Nelder-Mead run (NLopt LN_NELDERMEAD) over the searched coordinates dims of the
/// box, from start (its other coordinates held), with its first step half a lattice cell (n
/// points per coordinate) and at most budget evaluations, each reported to done. Returns its
/// evaluations in order. Runs share nothing, so they may run at once.
std::vector<PlacementEvaluation> nelder_mead(
    const WeldPath& path, const PlaceOptions& o, const std::vector<int>& dims, int n,
    const std::array<double, 6>& start, int budget,
    const std::function<void(const PlacementEvaluation&)>& done) {
  const int d = static_cast<int>(dims.size());
  const auto lo = o.bounds.lo.array(), hi = o.bounds.hi.array();
  std::vector<PlacementEvaluation> evals;
  nlopt::opt opt(nlopt::LN_NELDERMEAD, static_cast<unsigned>(d));
  std::vector<double> lb(static_cast<std::size_t>(d)), ub(lb), x0(lb), step(lb), xtol(lb);
  for (int k = 0; k < d; ++k) {
    const auto i = static_cast<std::size_t>(dims[static_cast<std::size_t>(k)]);
    const auto ks = static_cast<std::size_t>(k);
    lb[ks] = lo[i];
    ub[ks] = hi[i];
    x0[ks] = start[i];
    step[ks] = (hi[i] - lo[i]) / (2.0 * n);
    xtol[ks] = 1e-4;  // 0.1 mm, 0.1 mrad
  }
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_initial_step(step);
  opt.set_xtol_abs(xtol);
  opt.set_ftol_abs(1e-7);
  opt.set_maxeval(budget);
  struct Ctx {
    const WeldPath* path;
    const PlaceOptions* o;
    const std::vector<int>* dims;
    std::array<double, 6> base;
    std::vector<PlacementEvaluation>* evals;
    std::function<void(const PlacementEvaluation&)> done;
  } ctx{&path, &o, &dims, start, &evals, done};
  opt.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) -> double {
        auto* c = static_cast<Ctx*>(data);
        auto a = c->base;
        for (std::size_t k = 0; k < x.size(); ++k)
          a[static_cast<std::size_t>((*c->dims)[k])] = x[k];
        c->evals->push_back(
            evaluate_placement(*c->path, *c->o, PlacementParams::from_array(a), Stage::search));
        c->done(c->evals->back());
        return c->evals->back().value;
      },
      &ctx);
  double f = 0.0;
  try {
    opt.optimize(x0, f);
  } catch (const nlopt::roundoff_limited&) {
    // NM stalls on a penalty plateau: the best point so far stands.
  } catch (const nlopt::forced_stop&) {
  }
  return evals;
}

/// The Nelder-Mead runs' starts: the best (at most three) reachable points of history, best
/// first.
std::vector<std::size_t> nelder_mead_starts(const std::vector<PlacementEvaluation>& history) {
  const int starts = 3;
  std::vector<std::size_t> chosen;
  for (std::size_t i : best_first(history)) {
    if (static_cast<int>(chosen.size()) == starts) break;
    if (history[i].value >= kUnreachablePenalty) break;
    chosen.push_back(i);
  }
  return chosen;
}

/// Step 2: bounded Nelder-Mead on the penalised value from the best distinct lattice points,
/// best first, while the budget lasts. The runs one after the other give run ci the budget left
/// over by the runs before it, shared evenly among the runs still to come. They are started at
/// once (on o.jobs threads) with the budgets they get when every earlier run spends its whole
/// share, which is what usually happens; a run whose budget turns out different (an earlier one
/// stopped early) is run again with the right one. Either way the history is what the serial
/// loop made. Reads res.history (the lattice's); records the runs' evaluations in res.history,
/// res.best and best_value, and names them in res.algorithm.
void search_nelder_mead(const WeldPath& path, const PlaceOptions& o, const std::vector<int>& dims,
                        int n, PlaceResult& res, double& best_value) {
  const int d = static_cast<int>(dims.size());
  // Progress of the runs below, from whichever thread finished an evaluation.
  std::mutex progress_mutex;
  int nm_done = static_cast<int>(res.history.size());
  double nm_best = best_value;
  const std::function<void(const PlacementEvaluation&)> progress =
      [&](const PlacementEvaluation& e) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        ++nm_done;
        nm_best = std::min(nm_best, e.value);
        if (o.on_progress) o.on_progress("nelder-mead", nm_done, o.max_evals, nm_best, e.value);
      };
  const std::vector<std::size_t> chosen = nelder_mead_starts(res.history);
  nlopt::srand(20240601);  // NM draws nothing at random; fixed anyway
  auto run_from = [&](std::size_t ci, int budget) {
    return nelder_mead(path, o, dims, n, res.history[chosen[ci]].params.array(), budget, progress);
  };
  const std::size_t runs = chosen.size();
  std::vector<int> guess(runs, 0);
  {
    int left = o.max_evals - static_cast<int>(res.history.size());
    for (std::size_t ci = 0; ci < runs && left > 0; ++ci) {
      guess[ci] = left / static_cast<int>(runs - ci);
      if (guess[ci] >= d + 2) left -= guess[ci];
    }
  }
  std::vector<std::vector<PlacementEvaluation>> speculative(runs);
  {
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t ci = next++; ci < runs; ci = next++)
        if (guess[ci] >= d + 2) speculative[ci] = run_from(ci, guess[ci]);
    };
    const int threads = std::clamp(o.jobs, 1, static_cast<int>(std::max<std::size_t>(runs, 1)));
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
  }
  int run = 0;
  for (std::size_t ci = 0; ci < runs; ++ci) {
    const int left = o.max_evals - static_cast<int>(res.history.size());
    if (left <= 0) break;
    const int budget = left / static_cast<int>(runs - ci);
    if (budget < d + 2) continue;
    record(budget == guess[ci] ? std::move(speculative[ci]) : run_from(ci, budget), res,
           best_value);
    ++run;
  }
  res.algorithm += " + NLopt LN_NELDERMEAD x" + std::to_string(run);
}

/// The placements step 3 checks at the fine cycle, as indices of history: the best search point,
/// then the next best distinct feasible ones (o.verify_candidates in all, at least one).
std::vector<std::size_t> verify_candidates(const std::vector<PlacementEvaluation>& history,
                                           const PlaceOptions& o) {
  const std::vector<std::size_t> order = best_first(history);
  std::vector<std::size_t> candidates{order.front()};
  for (std::size_t i : order) {
    if (static_cast<int>(candidates.size()) >= std::max(1, o.verify_candidates)) break;
    const PlacementEvaluation& e = history[i];
    if (!e.feasible) break;
    bool distinct = true;
    for (std::size_t c : candidates)
      distinct = distinct && history[c].params.array() != e.params.array();
    if (distinct) candidates.push_back(i);
  }
  return candidates;
}

/// Step 3: the answer at the fine cycle: the best search point, or, when the fine cycle finds it
/// infeasible (it sits on a constraint), the next best distinct feasible ones; when none is
/// feasible, the search's best with its fine-cycle figures. o.during_verify (the heat map around
/// the answer) runs beside it on the search's best point, which is the answer unless the check
/// moves it; its exception is rethrown here. Reads res.history and res.best; fills res.best,
/// res.verified and res.verify_attempts.
void verify_answer(const WeldPath& path, const PlaceOptions& o, double best_value,
                   PlaceResult& res) {
  const std::vector<std::size_t> candidates = verify_candidates(res.history, o);
  const PlacementEvaluation first = res.best;
  std::exception_ptr side_error;
  std::thread side;
  if (o.during_verify)
    side = std::thread([&] {
      try {
        o.during_verify(first.params);
      } catch (...) {
        side_error = std::current_exception();
      }
    });
  struct Join {
    std::thread& t;
    ~Join() {
      if (t.joinable()) t.join();
    }
  } join{side};
  for (std::size_t c : candidates) {
    const PlacementEvaluation& cand = res.history[c];
    if (o.on_progress)
      o.on_progress("verify", res.verify_attempts + 1, static_cast<int>(candidates.size()),
                    best_value, cand.value);
    PlacementEvaluation v =
        evaluate_placement(path, o, cand.params, Stage::verify, &cand.theta_lambda);
    ++res.verify_attempts;
    if (res.verify_attempts == 1 || v.feasible) {
      res.best = cand;
      res.verified = v;
    }
    if (v.feasible) break;
  }
  if (!res.verified.feasible) {
    res.best = first;  // none verified: report the search's best and its fine-cycle figures
    res.verified = evaluate_placement(path, o, first.params, Stage::verify, &first.theta_lambda);
  }
  if (side.joinable()) side.join();
  if (side_error) std::rethrow_exception(side_error);
}

}  // namespace

PlaceResult optimise_placement(const WeldPath& path, const PlaceOptions& o) {
  if (o.max_evals < 1) throw std::runtime_error("--max-evals must be >= 1");
  if (o.check_turns < 2) throw std::runtime_error("at least 2 turns must be checked");
  const auto t0 = std::chrono::steady_clock::now();
  PlaceResult res;
  const std::vector<int> dims = active_dims(o.bounds);
  const int d = static_cast<int>(dims.size());
  double best_value = std::numeric_limits<double>::infinity();
  // 1. The start (the paper's placement unless told otherwise) and a lattice of cell centres.
  int n = 1;
  search_lattice(path, o, lattice(o, dims, n), res, best_value);
  res.algorithm = "lattice " + std::to_string(n) + "^" + std::to_string(d);
  // 2. Nelder-Mead from the best lattice points while the budget lasts.
  if (d > 0 && static_cast<int>(res.history.size()) < o.max_evals)
    search_nelder_mead(path, o, dims, n, res, best_value);
  res.evaluations = static_cast<int>(res.history.size());
  if (!res.best.reachable) {
    throw std::runtime_error("no placement in the searched box can run the path (" +
                             std::to_string(res.evaluations) +
                             " evaluated; at the start: " + res.history.front().reason + ")");
  }
  // 3. The answer checked at the fine cycle.
  verify_answer(path, o, best_value, res);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

std::vector<PlacementEvaluation> objective_grid(const WeldPath& path, const PlaceOptions& o,
                                                const PlacementParams& at, int nx, int ny) {
  std::vector<PlacementParams> points;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      PlacementParams p = at;
      p.x = nx == 1 ? at.x : o.bounds.lo.x + (o.bounds.hi.x - o.bounds.lo.x) * i / (nx - 1);
      p.y = ny == 1 ? at.y : o.bounds.lo.y + (o.bounds.hi.y - o.bounds.lo.y) * j / (ny - 1);
      points.push_back(p);
    }
  int count = 0;
  const int total = static_cast<int>(points.size());
  return evaluate_batch(path, o, points, [&](const PlacementEvaluation& e) {
    ++count;
    if (o.on_progress) o.on_progress("heat map", count, total, e.value, e.value);
  });
}

}  // namespace weldpath
