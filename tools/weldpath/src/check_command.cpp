#include "check_command.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "arcsym/firmware/config_file.hpp"
#include "arcsym/firmware/path_validator.hpp"
#include "arcsym/kinematics/angles.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"
#include "arcsym/urdf/urdf_chain.hpp"
#include "cell_option.hpp"
#include "cli_values.hpp"
#include "path_advice.hpp"
#include "path_files.hpp"
#include "program_file.hpp"
#include "program_path.hpp"
#include "simulation.hpp"
#include "turn_report.hpp"

namespace weldpath {

namespace {

namespace fw = arcsym::firmware;

void print_row(const char* label, const arcsym::Vec6& v, double scale, const char* fmt = " %8.2f") {
  std::printf("  %-26s", label);
  for (int i = 0; i < 6; ++i) std::printf(fmt, v(i) * scale);
  std::printf("\n");
}

/// Turns of a closed path that stay inside the limits minus the margin, by the offline
/// simulation; also theta_Lambda for the mean strategy.
struct TurnsReport {
  int possible = 0;
  int tried = 0;
  arcsym::Vec6 theta_bar = arcsym::Vec6::Zero();
};

/// `given_bar`: theta-bar is the configuration's (weldctl runs the mean strategy with the
/// theta_Lambda it is given), not iterated.
TurnsReport turns_possible(const WeldPath& path, const fw::WeldctlConfig& cfg, int max_turns,
                           bool given_bar) {
  SimulationOptions o;
  o.controller = fw::controller_config(cfg);
  if (given_bar) {
    o.theta_bar = o.controller.theta_bar;
    o.mean_max_iterations = 0;
  }
  o.turns = max_turns;
  o.placement = cfg.placement;
  o.seed.head<6>() = cfg.cell.home;
  o.limit_margin = cfg.supervision.limit_margin_rad;
  const SimulationResult r = simulate(path, o);
  TurnsReport t;
  t.tried = max_turns;
  t.theta_bar = r.theta_bar;
  for (const JointFigures& f : r.per_turn) {
    if (!f.limits_respected) break;
    ++t.possible;
  }
  return t;
}

}  // namespace

void add_check_command(CLI::App& app, CheckArgs& a) {
  CLI::App* s =
      app.add_subcommand("check", "validate and dry-run a weld path offline, as weldctl would");
  s->add_option("path", a.path,
                "pipe-bride, a CSV file (t,px,py,pz,qx,qy,qz), an APT-CL file or a weld program "
                "(.toml, docs/programs.md)")
      ->required();
  auto* cell = s->add_option(
      "--cell", a.cell, "cell file: robot, torch, drives (default: the built-in Puma 560 cell)");
  s->add_option("--config", a.config,
                "weldctl.toml: judge with weldctl's own configuration (its cell, supervision, "
                "placement, home, cycle and strategy; the other options here are then ignored)")
      ->excludes(cell);
  s->add_option("--cycle-ms", a.cycle_ms, "control cycle [ms]")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  s->add_option(
      "--placement", a.placement,
      "part frame in the base frame: x,y,z,yaw[,roll,pitch] [m, rad] or a placement.json");
  s->add_option("--strategy", a.strategy, "none | mid | mean")
      ->check(CLI::IsMember(strategy_names()))
      ->capture_default_str();
  s->add_option("--margin", a.margin, "joint-limit margin [rad] (default: weldctl's, 0.05)");
  s->add_option("--speed", a.speed, "APT-CL travel speed [m/s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  s->add_option("--ramp-s", a.ramp_s,
                "speed ramps at start and end [s] (default: pipe-bride 0, files 0.5)");
  s->add_flag(
      "--retime", a.retime,
      "a file shorter than its ramps: run it slowed down until they fit (default: refuse it)");
  s->add_option("--period", a.period_s, "pipe-bride: one turn [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  s->add_option("--turns", a.turns, "pipe-bride: turns in the run")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  s->add_option("--max-turns", a.max_turns, "closed paths: turns to try for 'turns possible'")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
}

namespace {

/// The configuration the path is judged with: weldctl's own (--config) or the one the options
/// make from the cell. Throws std::runtime_error on a configuration weldctl would refuse.
fw::WeldctlConfig check_config(const CheckArgs& a) {
  fw::WeldctlConfig cfg;
  if (!a.config.empty()) {
    fw::ConfigResult r = fw::load_config_file(a.config, &arcsym::urdf::read_urdf_chain);
    if (!r.ok) throw std::runtime_error(r.error);
    cfg = std::move(r.config);
  } else {
    fw::apply_cell(load_cell(a.cell), cfg);
    cfg.controller.dt = a.cycle_ms * 1e-3;
    cfg.controller.strategy = parse_strategy(a.strategy);
    if (a.margin >= 0.0) cfg.supervision.limit_margin_rad = a.margin;
    if (!a.placement.empty()) cfg.placement = parse_placement_arg(a.placement).pose;
  }
  return cfg;
}

/// The path under check: the parametric pipe-bride as weldctl generates it, or a file's samples
/// (a weld program with its plan), and one turn of it when it is closed.
struct CheckedPath {
  bool pipe = false;  ///< the pipe-bride (its samples are generated while validating)
  arcsym::PipeBrideRun run;
  std::vector<PathPoint> samples;  ///< a file's or a program's samples
  std::string what;                ///< its description
  PathTiming timing_of;            ///< for the fix of a rejected path
  std::optional<LoadedProgram> program;
  std::string retimed;                    ///< what --retime did to a file, for the verdict
  std::unique_ptr<WeldPath> closed_path;  ///< one turn of it, for the turns report
  long count = 0;                         ///< samples in the run
};

/// Loads a.path at the cycle dt with cfg's cell and placement into c. Throws
/// std::runtime_error when it cannot be read or timed.
void load_checked_path(const CheckArgs& a, const fw::WeldctlConfig& cfg, double dt,
                       CheckedPath& c) {
  c.pipe = a.path == "pipe-bride";
  c.run.path.period_s = a.period_s;
  c.run.turns = a.turns;
  c.run.ramp_s = a.ramp_s >= 0.0 ? a.ramp_s : 0.0;
  c.timing_of = PathTiming{dt, c.run.ramp_s, 0.0};
  if (c.pipe) {
    const double steps = c.run.path.period_s / dt;
    if (std::abs(steps - std::round(steps)) > 1e-6 ||
        std::abs(c.run.ramp_s / dt - std::round(c.run.ramp_s / dt)) > 1e-6)
      throw std::runtime_error("--period and --ramp-s must be whole numbers of cycles");
    c.count = c.run.ramp_s > 0.0
                  ? std::lround((c.run.turns * c.run.path.period_s + c.run.ramp_s) / dt)
                  : std::lround(steps) * c.run.turns;
    c.closed_path = make_pipe_bride(c.run.path);
    c.what = "pipe-bride, " + turns_of_text(c.run.turns, c.run.path.period_s, c.run.ramp_s);
  } else if (is_program_file(a.path)) {
    c.program = load_program(a.path, plan_context(cfg.cell, cfg.placement, dt));
    c.samples = c.program->plan.samples;
    c.count = static_cast<long>(c.samples.size());
    c.what = c.program->description;
    c.timing_of.ramp_s = c.program->program.ramp_s;
  } else {
    const Timing timing = file_timing(a.speed, a.ramp_s, a.retime);
    LoadedPath lp = load_path_file(a.path, dt, timing);
    c.samples = std::move(lp.samples);
    c.count = static_cast<long>(c.samples.size());
    c.what = lp.description;
    c.retimed = lp.retimed;
    c.timing_of.ramp_s = lp.ramp_s;
    c.timing_of.file_s = lp.file_s;
    auto sp = make_sampled_path(c.samples, dt, a.path);
    if (sp->closed()) c.closed_path = std::move(sp);
  }
}

/// Runs the path through the validator v (begun at weldctl's home) as weldctl's intake would:
/// the pipe-bride's samples complete, a file's samples then finish. Stops at a rejection.
void validate(const CheckedPath& c, double dt, fw::PathValidator& v) {
  fw::RingSample rs;
  if (c.pipe) {
    const long steps = std::lround(c.run.path.period_s / dt);
    for (long k = 0; k < c.count && !v.rejected(); ++k) {
      const arcsym::PathSample s =
          c.run.ramp_s > 0.0
              ? arcsym::pipe_bride_run_sample(c.run, static_cast<double>(k) * dt)
              : arcsym::pipe_bride_sample(c.run.path, static_cast<double>(k % steps) * dt);
      v.push_complete(s, rs);
    }
  } else {
    for (const PathPoint& p : c.samples) {
      if (v.rejected()) break;
      v.push({p.p, p.q}, rs);
    }
    if (!v.rejected()) v.finish(rs);
  }
}

/// The report on stdout: the path, the start, the validated figures, a program's timeline, the
/// turns possible and the verdict (with a fix when rejected). Returns the exit status: 0
/// accepted, 1 rejected.
int print_check_report(const CheckedPath& c, const fw::WeldctlConfig& cfg, double dt,
                       const fw::PathValidator& v, const TurnsReport& turns) {
  const double cycle_ms = dt * 1e3;
  const std::string strategy(arcsym::strategy_name(cfg.controller.strategy));
  std::printf(
      "check: %s on %s\n  %ld samples at %.4g ms (%.2f s), strategy %s, margin %.3g rad\n",
      c.what.c_str(), cfg.cell.name.c_str(), c.count, cycle_ms, static_cast<double>(c.count) * dt,
      strategy.c_str(), cfg.supervision.limit_margin_rad);
  const fw::ValidationFigures& f = v.figures();
  if (v.started()) {
    std::printf("  reachable: yes (start configuration from weldctl's home pose)\n");
    print_row("start theta [deg]", v.start_theta().head<6>(), arcsym::kDegPerRad);
  } else if (v.rejected()) {
    std::printf("  reachable: NO\n");
  }
  if (f.samples > 0) {
    std::printf("  over %u validated samples:\n", f.samples);
    print_row("min limit margin [deg]", f.min_margin, arcsym::kDegPerRad);
    print_row("max joint rate [deg/s]", f.max_rate, arcsym::kDegPerRad);
    print_row("  limit [deg/s]", cfg.supervision.max_velocity, arcsym::kDegPerRad);
    print_row("max joint accel [deg/s2]", f.max_acceleration, arcsym::kDegPerRad, " %8.1f");
    print_row("  limit [deg/s2]", cfg.supervision.max_acceleration, arcsym::kDegPerRad, " %8.1f");
    std::printf(
        "  max tip error %.3g m, axis error %.3g rad, min rcond %.3g; largest step %.3g m, "
        "%.3g rad\n",
        f.max_position_error, f.max_axis_error, f.min_rcond, f.max_position_step, f.max_axis_step);
  }
  if (c.program) {
    std::printf("  timeline:\n");
    print_timeline(*c.program, dt, "    ");
  }
  if (c.closed_path)
    std::printf("  turns possible within the limits minus the margin: %d of %d tried%s\n",
                turns.possible, turns.tried,
                c.pipe ? " (turns at full speed, no ramps)" : "");
  else if (v.rejected())
    std::printf(
        "  turns possible: none (the path is not closed, and its one pass is rejected)\n");
  else
    std::printf("  turns possible: 1 pass (the path is not closed)\n");
  if (v.rejected()) {
    std::printf("  verdict: REJECTED: %s%s%s\n", v.reason(), c.retimed.empty() ? "" : "; ",
                c.retimed.c_str());
    PathTiming timing_of = c.timing_of;
    timing_of.duration_s = static_cast<double>(c.count) * dt;
    std::printf("  %s\n", fix_for(v, timing_of).c_str());
    return 1;
  }
  std::printf("  verdict: OK, weldctl would accept this path%s%s\n", c.retimed.empty() ? "" : "; ",
              c.retimed.c_str());
  return 0;
}

}  // namespace

int run_check(const CheckArgs& a) {
  fw::WeldctlConfig cfg = check_config(a);
  const double dt = cfg.controller.dt;
  CheckedPath c;
  load_checked_path(a, cfg, dt, c);

  TurnsReport turns;
  const bool given_bar = !a.config.empty();
  if (c.closed_path) turns = turns_possible(*c.closed_path, cfg, a.max_turns, given_bar);
  if (cfg.controller.strategy == arcsym::Strategy::mean && !given_bar) {
    if (!c.closed_path) throw std::runtime_error("the mean strategy needs a closed path");
    cfg.controller.theta_bar = turns.theta_bar;  // eq. 8, as the simulation iterated it
    cfg.controller.theta_bar_given = true;
  }

  fw::PathValidator v(cfg);
  arcsym::Vec7 current;
  current.head<6>() = cfg.cell.home;
  current(6) = 0.0;
  v.begin(current);
  if (c.program) {
    // As weldctl judges it: the torch waits at rest where the arc switches.
    const std::vector<fw::ArcSegment> arcs = arc_segments(c.program->plan);
    char why[160];
    if (!v.set_arc_segments(arcs.data(), arcs.size(), why, sizeof why))
      throw std::runtime_error(std::string("arc segments: ") + why);
  }
  validate(c, dt, v);
  return print_check_report(c, cfg, dt, v, turns);
}

}  // namespace weldpath
