#include "place_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include "arcsym/kinematics/angles.hpp"

#include "arcsym/cell/cell_configs.hpp"
#include "cell_option.hpp"
#include "cli_values.hpp"
#include "plots.hpp"

namespace weldpath {

namespace {

template <typename V>
nlohmann::json array_of(const V& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

nlohmann::json params_json(const PlacementParams& p) {
  return {{"x", p.x}, {"y", p.y}, {"z", p.z}, {"yaw", p.yaw}, {"roll", p.roll}, {"pitch", p.pitch}};
}

std::string placement_text(const PlacementParams& p, bool tilt) {
  char buf[200];
  if (tilt)
    std::snprintf(buf, sizeof buf, "%.6g,%.6g,%.6g,%.6g,%.6g,%.6g", p.x, p.y, p.z, p.yaw, p.roll,
                  p.pitch);
  else
    std::snprintf(buf, sizeof buf, "%.6g,%.6g,%.6g,%.6g", p.x, p.y, p.z, p.yaw);
  return buf;
}

nlohmann::json evaluation_json(const PlacementEvaluation& e, const PlaceOptions& o) {
  nlohmann::json j;
  j["cycle_ms"] = e.cycle_s * 1e3;
  j["reachable"] = e.reachable;
  j["feasible"] = e.feasible;
  j["reason"] = e.reason;
  j["theta_lambda_rad"] = array_of(e.theta_lambda);
  j["branch_shift_2pi"] = array_of(e.branch_shift);
  j["last_turn_mean_rad"] = array_of(e.last_turn_mean);
  j["objective"] = e.objective;
  j["penalty"] = e.penalty;
  j["value"] = e.value;
  j["mean_iterations"] = e.mean_iterations;
  j["mean_converged"] = e.mean_converged;
  j["min_limit_margin_rad"] = e.min_margin;
  j["joint_min_limit_margin_rad"] = array_of(e.joint_min_margin);
  j["turns_checked"] = o.check_turns;
  j["turns_within_limits"] = e.turns_within_limits;
  j["cyclic_error_rad"] = e.cyclic_errors;
  j["turn_min_limit_margin_rad"] = e.turn_min_margins;
  j["max_position_error_m"] = e.max_position_error;
  j["max_axis_error_rad"] = e.max_axis_error;
  j["min_rcond"] = e.min_rcond;
  j["wall_time_s"] = e.wall_time_s;
  return j;
}

/// objective.csv: x, y, objective (NaN where unreachable), value, feasible; and the picture.
void write_heat_map(const std::vector<PlacementEvaluation>& grid, int nx, const PlaceResult& r,
                    const PlaceOptions& o, const std::string& dir) {
  const std::string csv = dir + "/objective.csv";
  {
    std::ofstream f(csv);
    if (!f) throw std::runtime_error("cannot write " + csv);
    f << "x,y,objective,value,feasible,min_margin_rad,turns_within_limits\n";
    for (std::size_t i = 0; i < grid.size(); ++i) {
      const PlacementEvaluation& e = grid[i];
      char line[256];
      std::snprintf(line, sizeof line, "%.9g,%.9g,%s,%.9g,%d,%.9g,%d\n", e.params.x, e.params.y,
                    e.reachable ? std::to_string(e.objective).c_str() : "NaN", e.value,
                    e.feasible ? 1 : 0, e.reachable ? e.min_margin : 0.0, e.turns_within_limits);
      f << line;
    }
  }
  const PlacementParams& b = r.best.params;
  char title[300];
  std::snprintf(title, sizeof title,
                "|W^{1/2}(theta_Lambda - theta_R)| at z = %.3f m, yaw = %.1f deg (%.0f ms cycle);"
                " x: infeasible (margin %.1f deg, %d turns)",
                b.z, b.yaw * arcsym::kDegPerRad, o.search_cycle_s * 1e3,
                o.margin * arcsym::kDegPerRad, o.check_turns);
  std::ostringstream g;
  g << "set terminal pngcairo size 1000,820 font 'Sans,10'\n"
    << "set output " << gnuplot_quote(dir + "/objective.png") << "\n"
    << "set datafile separator ','\nset datafile missing 'NaN'\n"
    << "set title " << gnuplot_quote(title) << " noenhanced\n"
    << "set xlabel 'x of the part frame in the base frame [m]'\n"
    << "set ylabel 'y [m]'\nset cblabel 'objective'\nset size ratio -1\n"
    << "set palette rgbformulae 33,13,10\nset key below\n"
    << "dx = " << (o.bounds.hi.x - o.bounds.lo.x) / std::max(1, nx - 1) / 2.0 << "\n"
    << "dy = "
    << (o.bounds.hi.y - o.bounds.lo.y) / std::max(1, static_cast<int>(grid.size()) / nx - 1) / 2.0
    << "\n"
    << "set style fill solid 1.0 noborder\n"
    << "set xrange [" << o.bounds.lo.x << "-dx:" << o.bounds.hi.x << "+dx]\n"
    << "set yrange [" << o.bounds.lo.y << "-dy:" << o.bounds.hi.y << "+dy]\n"
    << "plot " << gnuplot_quote(csv)
    << " every ::1 using 1:2:(dx):(dy):3 with boxxyerror fc palette notitle, " << gnuplot_quote(csv)
    << " every ::1 using 1:2:($5 == 0 && $3 == $3 ? 1 : 1/0) with points pt 2 ps 1.2 lc rgb "
       "'black' title 'infeasible', "
    << gnuplot_quote(csv)
    << " every ::1 using 1:2:($3 != $3 ? 1 : 1/0) with points pt 6 ps 1.2 lc rgb 'gray50' title "
       "'unreachable', "
    << "'-' using 1:2 with points pt 3 ps 3 lw 2 lc rgb 'white' title 'best', "
    << "'-' using 1:2 with points pt 8 ps 2.5 lw 2 lc rgb 'magenta' title 'paper (0, 0)'\n"
    << b.x << "," << b.y << "\ne\n0,0\ne\n";
  run_gnuplot(g.str(), dir + "/objective.png");
}

void write_history(const PlaceResult& r, const std::string& dir) {
  std::ofstream f(dir + "/history.csv");
  if (!f) throw std::runtime_error("cannot write " + dir + "/history.csv");
  f << "evaluation,x,y,z,yaw,roll,pitch,objective,value,feasible,min_margin_rad,turns_within_"
       "limits,reason\n";
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    const PlacementEvaluation& e = r.history[i];
    std::string reason = e.reason;
    std::replace(reason.begin(), reason.end(), ',', ';');
    char line[400];
    std::snprintf(line, sizeof line, "%zu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.9g,%d,",
                  i + 1, e.params.x, e.params.y, e.params.z, e.params.yaw, e.params.roll,
                  e.params.pitch, e.objective, e.value, e.feasible ? 1 : 0, e.min_margin,
                  e.turns_within_limits);
    f << line << reason << "\n";
  }
}

void print_deg(const char* label, const arcsym::Vec6& v) {
  std::printf("  %-26s", label);
  for (int i = 0; i < 6; ++i) std::printf(" %8.2f", v(i) * arcsym::kDegPerRad);
  std::printf("\n");
}

}  // namespace

std::unique_ptr<WeldPath> load_place_path(const std::string& name) {
  if (name == "pipe-bride") return make_pipe_bride();
  if (std::filesystem::exists(name))
    throw std::runtime_error("path files are not readable yet ('" + name +
                             "'); built-in: pipe-bride");
  throw std::runtime_error("unknown path '" + name + "' (built-in: pipe-bride)");
}

nlohmann::json placement_json(const PlaceResult& r, const PlaceOptions& o,
                              const std::string& path_name, const std::string& cell_name) {
  const PlacementEvaluation& v = r.verified;
  nlohmann::json j;
  j["path"] = path_name;
  if (!cell_name.empty()) j["cell"] = cell_name;
  j["placement"] = params_json(r.best.params);
  j["placement_arg"] = placement_text(r.best.params, o.bounds.tilt);
  j["placement_convention"] =
      "part frame in the robot base frame: origin (x, y, z) [m], R = Rz(yaw) Ry(pitch) Rx(roll) "
      "[rad]";
  j["strategy"] = std::string(arcsym::strategy_name(arcsym::Strategy::mean));
  // The headline figures are the verified ones (fine cycle).
  j["theta_lambda_rad"] = array_of(v.theta_lambda);
  j["theta_R_rad"] = array_of(o.controller.model.theta_R);
  j["objective"] = v.objective;
  j["objective_definition"] = "|W^1/2 (theta_Lambda - theta_R)|, W_ii = 1/dev_i^2";
  j["searched_for"] = o.objective == PlaceObjective::margin
                          ? "margin: the widest smallest joint-limit margin over the checked turns"
                          : "distance: the smallest objective (eq. 11)";
  j["allowable_deviation_rad"] = array_of(o.controller.allowable_deviation);
  j["feasible"] = v.feasible;
  j["reason"] = v.reason;
  j["margin_required_rad"] = o.margin;
  j["min_limit_margin_rad"] = v.min_margin;
  j["joint_min_limit_margin_rad"] = array_of(v.joint_min_margin);
  j["turns_checked"] = o.check_turns;
  j["turns_within_limits"] = v.turns_within_limits;
  j["cyclic_error_rad"] = v.cyclic_errors;
  j["verify"] = evaluation_json(v, o);
  j["search"] = evaluation_json(r.best, o);
  j["evaluations"] = r.evaluations;
  j["verify_attempts"] = r.verify_attempts;
  j["max_evals"] = o.max_evals;
  j["algorithm"] = r.algorithm;
  j["bounds"] = {
      {"lo", params_json(o.bounds.lo)}, {"hi", params_json(o.bounds.hi)}, {"tilt", o.bounds.tilt}};
  j["search_cycle_ms"] = o.search_cycle_s * 1e3;
  j["search_mixing"] = o.search_mean_acceleration;
  j["verify_cycle_ms"] = o.verify_cycle_s * 1e3;
  j["rcond_floor"] = o.rcond_floor;
  j["k_null"] = o.controller.k_null;
  j["cyclic_tolerance_rad"] = o.cyclic_tolerance;
  j["wall_time_s"] = r.wall_time_s;
  return j;
}

void add_place_command(CLI::App& app, PlaceArgs& a) {
  CLI::App* s = app.add_subcommand(
      "place", "search the part's placement for a repeatable mean-joint weld (eq. 11)");
  s->add_option("--path", a.path, "path: pipe-bride")->capture_default_str();
  add_cell_option(s, a.cell);
  s->add_option("--out", a.out, "output directory")->required();
  s->add_option("--margin", a.margin, "joint-limit margin every turn must keep [rad]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  s->add_option("--max-evals", a.max_evals, "bound on search evaluations (simulations)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  s->add_option("--bounds", a.bounds,
                "search box x0:x1,y0:y1,z0:z1,yaw0:yaw1[,roll0:roll1,pitch0:pitch1] [m, rad] "
                "(default -0.3:0.3,-0.3:0.3,-0.3:0.3,-3.1416:3.1416)");
  s->add_flag("--tilt", a.tilt, "also search roll and pitch (in +-tilt-range)");
  s->add_option("--tilt-range", a.tilt_range, "roll/pitch bound with --tilt [rad]")
      ->check(CLI::Range(0.0, 1.6))
      ->capture_default_str();
  s->add_option("--start", a.start,
                "first start point x,y,z,yaw[,roll,pitch] (default: the paper's)")
      ->capture_default_str();
  s->add_option("--turns", a.turns, "consecutive turns each candidate must keep within limits")
      ->check(CLI::Range(2, 100))
      ->capture_default_str();
  s->add_option("--search-cycle-ms", a.search_cycle_ms, "cycle of the search's simulations [ms]")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  s->add_option("--verify-cycle-ms", a.verify_cycle_ms, "cycle of the final check [ms]")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  s->add_option("--k-null", a.k_null,
                "null-space gain k of h = -k grad z for every run (as simulate --k-null; a cell "
                "with wide limits has small weights W and may need a larger k)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  s->add_option("--rcond-floor", a.rcond_floor, "conditioning floor along the whole run")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  s->add_option("--max-tip-error", a.max_tip_error,
                "tracking bound of the verify run [m] (the search's: 1e-3)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  s->add_option("--max-axis-error", a.max_axis_error, "tracking bound of the verify run [rad]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  s->add_option("--lattice", a.lattice, "pre-scan points per searched coordinate")
      ->check(CLI::Range(1, 20))
      ->capture_default_str();
  s->add_option("--heatmap", a.heatmap, "heat map cells per axis (0: no objective.png)")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  s->add_option(
       "--jobs", a.jobs,
       "threads for the pre-scan and heat map (0: up to 4); the result does not depend on it")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  s->add_option("--objective", a.objective,
                "what the search minimises on feasible placements: distance (eq. 11, "
                "|W^1/2 (theta_Lambda - theta_R)|, the paper's) or margin (the placement with the "
                "widest smallest joint-limit margin over the checked turns)")
      ->check(CLI::IsMember({"distance", "margin"}))
      ->capture_default_str();
  s->add_option("--search-mixing", a.search_mixing,
                "Anderson mixing depth of each candidate's eq. 8 iteration in the search (0: "
                "the plain iteration, as before; the fine-cycle check always iterates plainly)")
      ->check(CLI::Range(0, 5))
      ->capture_default_str();
  s->add_flag("--quiet", a.quiet, "no progress on stderr");
  s->add_flag("--progress", a.progress,
              "a progress bar with the time left on stderr even when it is not a terminal");
}

namespace {

/// The search's options from the command line and the cell (its controller, its home as the IK
/// seed). Throws std::runtime_error on a bad --bounds or --start.
PlaceOptions place_options(const PlaceArgs& a, const arcsym::cell::Cell& cell) {
  PlaceOptions o;
  arcsym::cell::apply_cell(cell, o.controller);
  o.seed = home_seed(cell);
  o.margin = a.margin;
  o.search_mean_acceleration = a.search_mixing;
  o.objective = a.objective == "margin" ? PlaceObjective::margin : PlaceObjective::distance;
  o.max_evals = a.max_evals;
  o.check_turns = a.turns;
  o.search_cycle_s = a.search_cycle_ms * 1e-3;
  o.verify_cycle_s = a.verify_cycle_ms * 1e-3;
  o.rcond_floor = a.rcond_floor;
  o.controller.k_null = a.k_null;
  o.verify_max_position_error = a.max_tip_error;
  o.verify_max_axis_error = a.max_axis_error;
  o.lattice_points = a.lattice;
  if (!a.bounds.empty()) o.bounds = parse_bounds(a.bounds);
  if (a.tilt && !o.bounds.tilt) {
    o.bounds.lo.roll = o.bounds.lo.pitch = -a.tilt_range;
    o.bounds.hi.roll = o.bounds.hi.pitch = a.tilt_range;
    o.bounds.tilt = true;
  }
  {
    const std::size_t n =
        static_cast<std::size_t>(std::count(a.start.begin(), a.start.end(), ',')) + 1;
    const std::vector<double> v =
        parse_numbers(a.start, n == 6 ? 6 : 4, "--start x,y,z,yaw[,roll,pitch]");
    o.start = {v[0], v[1], v[2], v[3], n == 6 ? v[4] : 0.0, n == 6 ? v[5] : 0.0};
  }
  o.jobs = a.jobs > 0 ? a.jobs
                      : static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1U, 4U));
  return o;
}

/// The search's progress on stderr: on a terminal (tty) a bar rewritten in place with the time
/// left in the phase; in a log a line per 10 evaluations, per phase and per improvement.
/// Evaluations finish on several threads, hence the lock.
std::function<void(const std::string&, int, int, double, double)> progress_reporter(bool tty) {
  struct Progress {
    std::mutex m;
    std::string phase;
    double best_shown = 1e300;
    std::chrono::steady_clock::time_point phase_start;
    int phase_first = 0;
  };
  auto state = std::make_shared<Progress>();
  return [tty, state](const std::string& phase, int n, int budget, double best, double value) {
    std::lock_guard<std::mutex> lock(state->m);
    const auto now = std::chrono::steady_clock::now();
    const bool new_phase = phase != state->phase;
    // The search's two phases share one budget: its clock starts at the first evaluation.
    if (new_phase && !(phase == "nelder-mead" && state->phase == "lattice")) {
      state->phase_start = now;
      state->phase_first = n - 1;
    }
    if (tty) {
      const double elapsed = std::chrono::duration<double>(now - state->phase_start).count();
      const int done = n - state->phase_first;
      const double left = done > 0 ? elapsed / done * std::max(0, budget - n) : 0.0;
      constexpr int kWidth = 24;
      const int filled = budget > 0 ? std::clamp(kWidth * n / budget, 0, kWidth) : kWidth;
      char bar[kWidth + 1];
      for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
      bar[kWidth] = '\0';
      std::fprintf(stderr, "\rplace: %-11s [%s] %4d/%-4d best %9.4f  about %4.0f s left  ",
                   phase.c_str(), bar, n, budget, best, left);
    } else if (new_phase || n % 10 == 0 || best < state->best_shown) {
      std::fprintf(stderr, "place: %-11s %4d/%-4d best %10.4f  last %10.4f\n", phase.c_str(), n,
                   budget, best, value);
    }
    std::fflush(stderr);
    state->phase = phase;
    state->best_shown = std::min(state->best_shown, best);
  };
}

/// The answer on stdout: the placement, the search, the verified figures, the command that
/// repeats the run weldctl makes and the files written (the heat map's when with_grid).
void print_answer(const PlaceArgs& a, const PlaceOptions& o, const PlaceResult& r,
                  const std::string& path_name, const std::string& cell_name, bool with_grid) {
  const PlacementEvaluation& v = r.verified;
  const PlacementParams& b = r.best.params;
  std::printf("%s on %s: best placement x %.4f m, y %.4f m, z %.4f m, yaw %.2f deg",
              path_name.c_str(), cell_name.c_str(), b.x, b.y, b.z, b.yaw * arcsym::kDegPerRad);
  if (o.bounds.tilt)
    std::printf(", roll %.2f deg, pitch %.2f deg", b.roll * arcsym::kDegPerRad,
                b.pitch * arcsym::kDegPerRad);
  std::printf("\n  %d evaluations (%s) at %.3g ms, verified at %.3g ms (candidate %d); %.1f s\n",
              r.evaluations, r.algorithm.c_str(), a.search_cycle_ms, a.verify_cycle_ms,
              r.verify_attempts, r.wall_time_s);
  print_deg("theta_Lambda [deg]", v.theta_lambda);
  print_deg("theta_R [deg]", o.controller.model.theta_R);
  print_deg("min limit margin [deg]", v.joint_min_margin);
  std::printf("  objective |W^1/2 (theta_Lambda - theta_R)| %.4f (search %.4f)\n", v.objective,
              r.best.objective);
  std::printf("  minimum joint-limit margin %.2f deg (required %.2f deg)\n",
              v.min_margin * arcsym::kDegPerRad, o.margin * arcsym::kDegPerRad);
  std::printf("  consecutive turns within limits: %d of %d\n", v.turns_within_limits,
              o.check_turns);
  std::printf("  cyclic error per turn [rad]:");
  for (double c : v.cyclic_errors) std::printf(" %.2g", c);
  std::printf("\n  max tip error %.3g m, max axis error %.3g rad, min rcond %.3g\n",
              v.max_position_error, v.max_axis_error, v.min_rcond);
  if (v.feasible)
    std::printf("  feasible: yes\n");
  else
    std::printf("  feasible: NO: %s\n", v.reason.c_str());
  // The run weldctl makes with the mean strategy: theta_Lambda given (on the branches judged
  // here), not iterated again from the start (the start solve is not 2 pi-equivariant, so an
  // iteration may settle a joint one turn away).
  std::string bar;
  for (int i = 0; i < 6; ++i) {
    char num[32];
    std::snprintf(num, sizeof num, "%s%.17g", i ? "," : "", v.theta_lambda(i));
    bar += num;
  }
  std::printf(
      "  check (the run weldctl makes): weldpath simulate%s%s --strategy mean --turns %d --margin "
      "%g --k-null %g --placement %s --theta-bar %s --mean-iterations 0 --out DIR\n",
      a.cell.empty() ? "" : " --cell ", a.cell.c_str(), o.check_turns, o.margin,
      o.controller.k_null, placement_text(r.best.params, o.bounds.tilt).c_str(), bar.c_str());
  std::printf("  wrote %s/{placement.json,history.csv%s}\n", a.out.c_str(),
              !with_grid ? "" : ",objective.csv,objective.png");
}

}  // namespace

int run_place(const PlaceArgs& a) {
  const arcsym::cell::Cell cell = load_cell(a.cell);
  const std::unique_ptr<WeldPath> path = load_place_path(a.path);
  PlaceOptions o = place_options(a, cell);
  const bool tty = a.progress || isatty(fileno(stderr)) != 0;
  if (!a.quiet) o.on_progress = progress_reporter(tty);

  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec) throw std::runtime_error("cannot create " + a.out + ": " + ec.message());

  // The heat map is made around the answer while the answer is verified; if the verification
  // settles on another candidate it is made again around that one.
  std::vector<PlacementEvaluation> grid;
  PlacementParams grid_at;
  if (a.heatmap > 0)
    o.during_verify = [&](const PlacementParams& at) {
      grid = objective_grid(*path, o, at, a.heatmap, a.heatmap);
      grid_at = at;
    };
  PlaceResult r = optimise_placement(*path, o);
  if (a.heatmap > 0 && (grid.empty() || grid_at.array() != r.best.params.array()))
    grid = objective_grid(*path, o, r.best.params, a.heatmap, a.heatmap);
  if (o.on_progress && tty) std::fprintf(stderr, "\n");
  {
    std::ofstream f(a.out + "/placement.json");
    if (!f) throw std::runtime_error("cannot write " + a.out + "/placement.json");
    f << placement_json(r, o, path->name(), cell.name).dump(2) << "\n";
  }
  write_history(r, a.out);
  if (!grid.empty()) write_heat_map(grid, a.heatmap, r, o, a.out);
  print_answer(a, o, r, path->name(), cell.name, !grid.empty());
  return r.verified.feasible ? 0 : 3;
}

}  // namespace weldpath
