#include "compare_command.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "arcsym/hal/joint_encoder.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "arcsym/kinematics/robot_model.hpp"
#include "cell_option.hpp"
#include "plots.hpp"
#include "robot_pictures.hpp"
#include "simulation.hpp"
#include "trajectory_csv.hpp"
#include "turn_report.hpp"

namespace weldpath {

namespace {

/// The theta-bar the predicted run used (theta_R, or theta_Lambda for the mean strategy), from
/// the summary.json that `weldpath simulate` wrote beside its trajectory.csv; `fallback` when
/// there is none.
arcsym::Vec6 run_theta_bar(const std::string& predicted_csv, const arcsym::Vec6& fallback) {
  const auto summary = std::filesystem::path(predicted_csv).parent_path() / "summary.json";
  std::ifstream f(summary);
  if (!f) return fallback;
  const nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
  if (j.is_discarded() || !j.contains("theta_bar") || !j["theta_bar"].is_array() ||
      j["theta_bar"].size() != 6)
    return fallback;
  arcsym::Vec6 t;
  for (int i = 0; i < 6; ++i) t(i) = j["theta_bar"][static_cast<std::size_t>(i)].get<double>();
  return t;
}

/// One turn of the predicted run: its start and end times [s] and whether it ends at rest.
struct RunTurn {
  double start_s = 0.0;
  double end_s = 0.0;
  bool ends_at_rest = false;
};

/// The turns of the predicted run, from its summary.json's per_turn; empty when there is none.
std::vector<RunTurn> run_turns(const std::string& predicted_csv) {
  const auto summary = std::filesystem::path(predicted_csv).parent_path() / "summary.json";
  std::ifstream f(summary);
  if (!f) return {};
  const nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
  std::vector<RunTurn> turns;
  if (j.is_discarded() || !j.contains("per_turn") || !j["per_turn"].is_array()) return turns;
  for (const nlohmann::json& t : j["per_turn"])
    if (t.contains("start_s") && t.contains("end_s"))
      turns.push_back(
          {t["start_s"].get<double>(), t["end_s"].get<double>(), t.value("ends_at_rest", false)});
  return turns;
}

/// Rows of a CSV file as numbers; the first `columns` fields must parse, extra fields are kept
/// as text in `tail`. Throws naming the file and line.
struct CsvRow {
  std::vector<double> v;
  std::string tail;
};

std::vector<CsvRow> read_csv(const std::string& file, const std::string& header_start,
                             std::size_t columns) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file);
  std::string line;
  if (!std::getline(in, line) || line.rfind(header_start, 0) != 0)
    throw std::runtime_error(file + ":1: expected a header starting '" + header_start + "'");
  std::vector<CsvRow> rows;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string field;
    CsvRow r;
    while (r.v.size() < columns && std::getline(ss, field, ',')) {
      char* end = nullptr;
      const double x = std::strtod(field.c_str(), &end);
      if (end == field.c_str() || !std::isfinite(x))
        throw std::runtime_error(file + ":" + std::to_string(n) + ": '" + field +
                                 "' is not a number");
      r.v.push_back(x);
    }
    if (r.v.size() < columns)
      throw std::runtime_error(file + ":" + std::to_string(n) + ": expected " +
                               std::to_string(columns) + " numbers");
    std::getline(ss, r.tail);
    rows.push_back(std::move(r));
  }
  return rows;
}

/// The executed run matched to the prediction by path index.
struct ExecutedRun {
  std::vector<TrajectoryRow> executed_path;     ///< the executed commands on the path, timed
  std::vector<arcsym::Vec6> executed_by_index;  ///< the executed command by path index
  std::vector<bool> have_index;                 ///< which indices the run executed
  double max_dtheta = 0.0;                      ///< largest command difference [rad]
  double max_tip = 0.0;                         ///< largest tip deviation of the drives [m]
  std::size_t compared = 0, last_index = 0;     ///< samples compared, last index reached
};

/// Matches exec (weldctl --record's rows) to pred (weldpath simulate's) by path index: the
/// first row of each new index holds the command computed from that sample (the last one is
/// already "stopping"); later rows with the same index are ramps and holds. The start (index 0)
/// is the predicted one, which the controller starts from too.
ExecutedRun match_executed(const std::vector<CsvRow>& pred, const std::vector<CsvRow>& exec,
                           const arcsym::RobotModel& model, double cycle_ms) {
  ExecutedRun x;
  // The executed command by path index; the start (index 0) is the predicted one, which the
  // controller starts from too.
  x.executed_by_index.resize(pred.size());
  x.have_index.assign(pred.size(), false);
  for (int i = 0; i < 6; ++i) x.executed_by_index[0](i) = pred[0].v[1 + i];
  x.have_index[0] = true;
  for (const CsvRow& r : exec) {
    // The first row of each new path index holds the command computed from that sample (the
    // last one is already "stopping"); later rows with the same index are ramps and holds.
    const std::size_t j = static_cast<std::size_t>(r.v[14]);
    if (j == 0 || j <= x.last_index || j >= pred.size()) continue;
    x.last_index = j;
    arcsym::Vec7 th, thp;
    for (int i = 0; i < 7; ++i) {
      th(i) = r.v[1 + i];
      thp(i) = pred[j].v[1 + i];
    }
    x.max_dtheta = std::max(x.max_dtheta, (th.head<6>() - thp.head<6>()).cwiseAbs().maxCoeff());
    arcsym::Vec7 actual = th;
    for (int i = 0; i < 6; ++i) actual(i) = r.v[8 + i];
    const arcsym::Pose fa = arcsym::forward_kinematics(model.chain, actual);
    const arcsym::Pose fp = arcsym::forward_kinematics(model.chain, thp);
    x.max_tip = std::max(x.max_tip, (fa.p - fp.p).norm());
    ++x.compared;
    x.executed_by_index[j] = th.head<6>();
    x.have_index[j] = true;
    const arcsym::Pose fc = arcsym::forward_kinematics(model.chain, th);
    x.executed_path.push_back({static_cast<double>(j) * cycle_ms * 1e-3, th, fc.p, fc.R.col(2)});
  }
  return x;
}

/// The drives at rest against the last command of row end, in encoder counts, per joint; fills
/// worst_counts with the largest.
nlohmann::json final_rest_counts(const CsvRow& end, const arcsym::cell::Cell& cell,
                                 double& worst_counts) {
  worst_counts = 0.0;
  nlohmann::json final_counts = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) {
    const double cpr =
        arcsym::hal::counts_per_radian(cell.drives[static_cast<std::size_t>(i)].encoder);
    const double d = (end.v[8 + i] - end.v[1 + i]) * cpr;
    final_counts.push_back(d);
    worst_counts = std::max(worst_counts, std::abs(d));
  }
  return final_counts;
}

/// Turn by turn, as executed: where each turn ended against where the one before ended, and the
/// closest approach to a joint limit, at the predicted run's turn boundaries. Fills per_turn
/// with one object per turn.
std::vector<TurnFigures> executed_turns(const CompareArgs& a, const std::vector<CsvRow>& pred,
                                        const ExecutedRun& x, const arcsym::RobotModel& model,
                                        nlohmann::json& per_turn) {
  const double dt = a.cycle_ms * 1e-3;
  std::vector<TurnFigures> turns;
  per_turn = nlohmann::json::array();
  for (const auto& [start_s, end_s, ends_at_rest] : run_turns(a.predicted)) {
    const auto first = static_cast<std::size_t>(std::llround(start_s / dt));
    const auto last = static_cast<std::size_t>(std::llround(end_s / dt));
    if (last >= pred.size() || first >= last || !x.have_index[first] || !x.have_index[last]) break;
    TurnFigures t;
    t.cyclic_error_rad =
        (x.executed_by_index[last] - x.executed_by_index[first]).cwiseAbs().maxCoeff();
    t.min_margin_rad = std::numeric_limits<double>::infinity();
    for (std::size_t k = first; k <= last; ++k)
      if (x.have_index[k])
        t.min_margin_rad =
            std::min(t.min_margin_rad,
                     arcsym::limit_margins(model.limits, x.executed_by_index[k]).minCoeff());
    t.limits_respected = t.min_margin_rad >= 0.0;
    t.ends_at_rest = ends_at_rest;
    turns.push_back(t);
    per_turn.push_back({{"start_s", start_s},
                        {"end_s", end_s},
                        {"cyclic_error_rad", t.cyclic_error_rad},
                        {"min_limit_margin_rad", t.min_margin_rad},
                        {"ends_at_rest", ends_at_rest}});
  }
  return turns;
}

}  // namespace

void add_compare_command(CLI::App& app, CompareArgs& a) {
  CLI::App* c = app.add_subcommand(
      "compare", "an executed run (weldctl --record) against the offline prediction");
  c->add_option("--predicted", a.predicted, "trajectory.csv of weldpath simulate")->required();
  c->add_option("--executed", a.executed, "the CSV weldctl --record wrote")->required();
  c->add_option("--out", a.out, "output directory")->required();
  add_cell_option(c, a.cell);
  c->add_option("--cycle-ms", a.cycle_ms, "control cycle of both runs [ms]")->capture_default_str();
  c->add_flag("--no-plots", a.no_plots, "skip joints.png and the robot's pictures");
}

int run_compare(const CompareArgs& a) {
  // predicted: t, theta1..7, p, q (14 numbers); executed: t, theta1..7, actual1..6, path_index,
  // state.
  const std::vector<CsvRow> pred = read_csv(a.predicted, "t,theta1", 14);
  const std::vector<CsvRow> exec = read_csv(a.executed, "t,theta1", 15);
  if (pred.empty() || exec.empty())
    throw std::runtime_error("nothing to compare: a file has no rows");
  const arcsym::cell::Cell cell = load_cell(a.cell);
  const arcsym::RobotModel& model = cell.model;

  const ExecutedRun x = match_executed(pred, exec, model, a.cycle_ms);
  if (x.compared == 0) throw std::runtime_error("the executed run never reached the path");
  const std::size_t compared = x.compared;
  const double max_dtheta = x.max_dtheta, max_tip = x.max_tip;
  // Final rest: drives against the last command, in encoder counts.
  double worst_counts = 0.0;
  const nlohmann::json final_counts = final_rest_counts(exec.back(), cell, worst_counts);
  const bool complete = x.last_index + 1 >= pred.size();

  std::filesystem::create_directories(a.out);
  const std::string exec_csv = a.out + "/executed_path.csv";
  write_trajectory_csv(exec_csv, x.executed_path);
  nlohmann::json j;
  j["predicted"] = a.predicted;
  j["executed"] = a.executed;
  j["samples_compared"] = compared;
  j["path_complete"] = complete;
  j["max_command_difference_rad"] = max_dtheta;
  j["max_tip_deviation_of_drives_m"] = max_tip;
  j["final_actual_minus_command_counts"] = final_counts;
  j["final_max_counts"] = worst_counts;
  const std::vector<TurnFigures> turns = executed_turns(a, pred, x, model, j["per_turn"]);
  std::ofstream(a.out + "/compare.json") << j.dump(2) << "\n";
  if (!a.no_plots)
    plot_joints({{a.predicted, "offline prediction"}, {exec_csv, "executed on the target"}},
                model.limits, run_theta_bar(a.predicted, model.theta_R),
                "executed run vs offline prediction", a.out + "/joints.png");
  if (!a.no_plots) draw_robot(x.executed_path, model, "executed on the target", a.out);

  std::printf(
      "compared %zu samples: path %s; max command difference %.3g rad%s; drives within %.3g m "
      "of the predicted tip; final position %.2f counts from the command\n",
      compared, complete ? "complete" : "NOT complete", max_dtheta,
      max_dtheta == 0.0 ? " (the commands equal the prediction bit for bit)" : "", max_tip,
      worst_counts);
  if (!turns.empty()) std::printf("executed: %s\n", repeat_line(turns).c_str());
  for (std::size_t t = 0; t < turns.size(); ++t)
    std::printf("executed: %s\n", turn_line(t + 1, turns[t]).c_str());
  return complete ? 0 : 1;
}

}  // namespace weldpath
