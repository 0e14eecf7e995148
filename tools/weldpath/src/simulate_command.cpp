#include "simulate_command.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include "arcsym/kinematics/angles.hpp"

#include "arcsym/cell/cell_configs.hpp"
#include "cell_option.hpp"
#include "cli_values.hpp"
#include "path_files.hpp"
#include "plots.hpp"
#include "program_file.hpp"
#include "program_path.hpp"
#include "robot_pictures.hpp"
#include "sampled_prediction.hpp"
#include "simulation.hpp"
#include "summary_json.hpp"
#include "trajectory_csv.hpp"
#include "turn_report.hpp"

namespace weldpath {

namespace {

/// The path to simulate: the built-in pipe-bride, or a program or a path file, started as
/// weldctl starts it (sampled_prediction_path; o.seed may move).
std::unique_ptr<WeldPath> load_path(const SimulateArgs& a, const arcsym::cell::Cell& cell,
                                    SimulationOptions& o, std::optional<LoadedProgram>& program) {
  const std::string& name = a.path;
  const double dt = a.cycle_ms * 1e-3;
  if (is_program_file(name)) {
    // Planned as check and send plan it: the cell, this placement, the cycle.
    program = load_program(name, plan_context(cell, o.placement, dt));
    return sampled_prediction_path(program->plan.samples, dt, name, o);
  }
  arcsym::PipeBride pb;
  pb.period_s = a.period_s;
  if (name == "pipe-bride" && a.ramp_s > 0.0) return make_pipe_bride_run({pb, a.turns, a.ramp_s});
  if (name == "pipe-bride") return make_pipe_bride(pb);
  // A file, loaded, timed and checked as `weldpath check` and `send` do it.
  const LoadedPath lp = load_path_file(name, dt, file_timing(a.speed, a.ramp_s, a.retime));
  if (!lp.retimed.empty() && !a.quiet) std::printf("%s: %s\n", name.c_str(), lp.retimed.c_str());
  return sampled_prediction_path(lp.samples, dt, name, o);
}

void print_vec_deg(const char* label, const arcsym::Vec6& v) {
  std::printf("  %-22s", label);
  for (int i = 0; i < 6; ++i) std::printf(" %8.2f", arcsym::rad_to_deg(v(i)));
  std::printf("\n");
}

}  // namespace

void add_simulate_command(CLI::App& app, SimulateArgs& a) {
  CLI::App* s = app.add_subcommand("simulate", "offline simulation of a weld path");
  s->add_option("--path", a.path,
                "pipe-bride, a CSV file (t,px,py,pz,qx,qy,qz), an APT-CL file (part frame) or a "
                "weld program (.toml, docs/programs.md)")
      ->capture_default_str();
  add_cell_option(s, a.cell);
  s->add_option("--speed", a.speed, "APT-CL travel speed [m/s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  s->add_option("--strategy", a.strategy, "none | mid | mean")
      ->check(CLI::IsMember(strategy_names()))
      ->capture_default_str();
  s->add_option("--turns", a.turns, "consecutive turns of the path")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  s->add_option("--period", a.period_s, "pipe-bride: seconds per turn (the paper's T)")
      ->check(CLI::Range(1.0, 1e5))
      ->capture_default_str();
  s->add_option("--ramp-s", a.ramp_s,
                "pipe-bride: run the turns as one pass from rest to rest with ramps this long; "
                "files: speed ramps at start and end (default 0.5 s; 0: none)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  s->add_flag(
      "--retime", a.retime,
      "a file shorter than its ramps: run it slowed down until they fit (default: refuse it)");
  s->add_option("--cycle-ms", a.cycle_ms, "control cycle [ms]")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  s->add_option("--out", a.out, "output directory")->required();
  s->add_option("--placement", a.placement,
                "part frame in the base frame: x,y,z,yaw[,roll,pitch] [m, rad] or a placement.json "
                "of weldpath place");
  s->add_option("--theta-bar", a.theta_bar,
                "theta-bar for mid (default theta_R) or first guess for mean [6 x rad]");
  s->add_option("--seed", a.seed,
                "IK seed for the first pose [6 x rad] (default: the cell's home pose)");
  s->add_flag("--seed-from-drives", a.seed_from_drives,
              "take the seed as weldctl reads it from the drives, rounded to their encoder "
              "counts (weldctl solves a path's start from there): the prediction of a weldctl "
              "run then equals it bit for bit");
  s->add_option("--k-null", a.k_null, "null-space gain k of h = -k grad z")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  s->add_option("--gain", a.gain, "pose feedback gain K [1/s] (0: 1/cycle)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  s->add_option("--margin", a.margin, "joint-limit margin the check demands [rad]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  s->add_option(
       "--mean-iterations", a.mean_iterations,
       "bound on the eq. 8 iteration (0: use --theta-bar as theta_Lambda, as weldctl does)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  s->add_flag("--no-plots", a.no_plots, "skip joints.png, task.png and the robot's pictures");
  s->add_flag("--no-animation", a.no_animation,
              "skip robot.gif, the robot's animation (about half the pictures' time)");
  s->add_flag("--quiet", a.quiet, "print only errors");
}

namespace {

/// The simulation's options from the command line and the cell: its controller with the
/// strategy, cycle and gains asked for, the IK seed (the cell's home, --seed, or as read from
/// the drives), the placement and theta-bar. Throws std::runtime_error on a bad value.
SimulationOptions simulation_options(const SimulateArgs& a, const arcsym::cell::Cell& cell) {
  SimulationOptions o;
  arcsym::cell::apply_cell(cell, o.controller);
  o.controller.strategy = parse_strategy(a.strategy);
  o.controller.dt = a.cycle_ms * 1e-3;
  o.controller.k_null = a.k_null;
  o.controller.feedback_gain = a.gain;
  o.limit_margin = a.margin;
  o.mean_max_iterations = a.mean_iterations;
  o.seed = home_seed(cell);
  if (!a.seed.empty()) o.seed.head<6>() = parse_vec6(a.seed, "--seed");
  if (a.seed_from_drives) o.seed = as_read_from_drives(cell, o.seed);

  if (!a.placement.empty()) {
    const PlacementArg pa = parse_placement_arg(a.placement);
    o.placement = pa.pose;
    // A placement.json's theta_Lambda seeds the mean-joint iteration on the branches it judged.
    if (o.controller.strategy == arcsym::Strategy::mean) o.theta_bar = pa.theta_lambda;
  }
  if (!a.theta_bar.empty()) o.theta_bar = parse_vec6(a.theta_bar, "--theta-bar");
  return o;
}

/// Writes trajectory.csv and summary.json (with a program's timeline) to a.out and, unless
/// --no-plots, the pictures (the robot's, its animation unless --no-animation, joints.png and
/// task.png), all at once. Reads the run r of path on cell with o; program may be empty.
void write_simulation_files(const SimulateArgs& a, const arcsym::cell::Cell& cell,
                            const WeldPath& path, const SimulationOptions& o,
                            const std::optional<LoadedProgram>& program, const SimulationResult& r,
                            const std::string& turns_or_pass, double wall) {
  const std::string csv = a.out + "/trajectory.csv";
  RunInfo info{path.name(), o.turns, a.cycle_ms, wall, cell.name};
  arcsym::ControllerConfig cfg = o.controller;
  // The files and the pictures do not depend on one another: all written at once. The pictures
  // draw from the rows a thinned trajectory.csv would hold, written from memory, so they need
  // not wait for the whole file; the robot's animation (the longest job) goes first.
  std::vector<std::function<void()>> jobs;
  if (!a.no_plots) {
    RobotPictureOptions pictures;
    pictures.animate = !a.no_animation;
    if (program) {
      pictures.describe = [&](std::size_t k) { return describe_sample(*program, k); };
      pictures.part = part_picture(program->program, o.placement);
    }
    jobs.push_back([&, pictures] {
      draw_robot(r.rows, cfg.model,
                 std::filesystem::path(path.name()).filename().string() + " on " + cell.name, a.out,
                 pictures);
    });
    jobs.push_back([&] {
      const std::string title =
          path.name() + " on " + cell.name + ", strategy " + a.strategy + ", " + turns_or_pass;
      struct Thinned {
        std::string file;
        ~Thinned() { std::remove(file.c_str()); }
      } thinned{a.out + "/trajectory.plot.csv"};
      write_trajectory_csv(thinned.file, r.rows, plot_rows(r.rows.size()));
      run_at_once({[&] {
                     plot_joints({{thinned.file, "strategy " + a.strategy}}, cfg.model.limits,
                                 r.theta_bar, title, a.out + "/joints.png");
                   },
                   [&] { plot_task(thinned.file, title, a.out + "/task.png"); }});
    });
  }
  jobs.push_back([&] { write_trajectory_csv(csv, r.rows); });
  jobs.push_back([&] {
    std::ofstream f(a.out + "/summary.json");
    if (!f) throw std::runtime_error("cannot write " + a.out + "/summary.json");
    nlohmann::json j = summary_json(r, info, cfg);
    if (program) j["program"] = program_json(*program, cfg.dt);
    f << j.dump(2) << "\n";
  });
  run_at_once(jobs);
}

/// The run's summary on stdout: what ran, theta-bar, ranges and margins, the turns, a
/// program's timeline, the tracking figures and the files written.
void print_simulation_summary(const SimulateArgs& a, const arcsym::cell::Cell& cell,
                              const WeldPath& path, const arcsym::ControllerConfig& cfg,
                              const std::optional<LoadedProgram>& program,
                              const SimulationResult& r, const std::string& turns_or_pass,
                              double wall) {
  std::printf("%s on %s, strategy %s, %s, %zu cycles of %.3g ms simulated in %.3f s\n",
              path.name().c_str(), cell.name.c_str(), a.strategy.c_str(), turns_or_pass.c_str(),
              r.rows.size() - 1, a.cycle_ms, wall);
  if (r.strategy == arcsym::Strategy::mean)
    std::printf(a.mean_iterations == 0 ? "  theta_Lambda given (--theta-bar), not iterated\n"
                                       : "  theta_Lambda after %d iteration(s)%s\n",
                r.mean_iterations, r.mean_converged ? "" : " (NOT converged)");
  print_vec_deg("theta-bar [deg]", r.theta_bar);
  print_vec_deg("joint range [deg]", r.whole.range);
  print_vec_deg("min limit margin [deg]", r.whole.min_margin);
  std::vector<TurnFigures> turns;
  for (const JointFigures& f : r.per_turn)
    turns.push_back({f.cyclic_error, f.min_margin.minCoeff(), f.limits_respected, f.ends_at_rest});
  std::printf("  limits respected: %s; %s\n", r.whole.limits_respected ? "yes" : "NO",
              repeat_line(turns).c_str());
  for (std::size_t j = 0; j < turns.size(); ++j)
    std::printf("  %s\n", turn_line(j + 1, turns[j]).c_str());
  if (program) {
    std::printf("  timeline:\n");
    print_timeline(*program, cfg.dt, "    ");
  }
  std::printf("  max tip error %.3g m, max axis error %.3g rad, min rcond %.3g\n",
              r.max_position_error, r.max_axis_error, r.min_rcond);
  std::printf("  wrote %s/{trajectory.csv,summary.json%s}\n", a.out.c_str(),
              a.no_plots       ? ""
              : a.no_animation ? ",joints.png,task.png,robot.png"
                               : ",joints.png,task.png,robot.png,robot.gif");
}

}  // namespace

int run_simulate(const SimulateArgs& a) {
  const arcsym::cell::Cell cell = load_cell(a.cell);
  SimulationOptions o = simulation_options(a, cell);
  std::optional<LoadedProgram> program;
  o.turns = a.turns;  // a closed file chains its turns only when there are several
  o.threads = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  const std::unique_ptr<WeldPath> path = load_path(a, cell, o, program);
  o.turns = path->closed() ? a.turns : 1;  // a ramped run holds its turns in one pass
  const std::string turns_or_pass = path->closed() ? turns_text(o.turns) : "one pass";
  if (!a.quiet)
    o.on_mean_iteration = [tty = isatty(fileno(stderr)) != 0](int i, double change) {
      // One line rewritten in place on a terminal, one line per iteration in a log.
      std::fprintf(stderr, "%smean-joint iteration %3d: theta_Lambda moved %.2e rad%s",
                   tty ? "\r" : "", i, change, tty ? "" : "\n");
      std::fflush(stderr);
    };

  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec) throw std::runtime_error("cannot create " + a.out + ": " + ec.message());

  const auto t0 = std::chrono::steady_clock::now();
  const SimulationResult r = simulate(*path, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.on_mean_iteration && isatty(fileno(stderr))) std::fprintf(stderr, "\n");

  write_simulation_files(a, cell, *path, o, program, r, turns_or_pass, wall);
  if (!a.quiet)
    print_simulation_summary(a, cell, *path, o.controller, program, r, turns_or_pass, wall);
  return 0;
}

}  // namespace weldpath
