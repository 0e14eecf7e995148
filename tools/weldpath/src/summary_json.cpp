#include "summary_json.hpp"

#include <cstdio>

namespace weldpath {

namespace {

template <typename V>
nlohmann::json array_of(const V& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

nlohmann::json figures_json(const JointFigures& f) {
  return {{"joint_range_rad", array_of(f.range)},
          {"min_limit_margin_rad", array_of(f.min_margin)},
          {"joint_min_rad", array_of(f.min)},
          {"joint_max_rad", array_of(f.max)},
          {"cyclic_error_rad", f.cyclic_error},
          {"limits_respected", f.limits_respected},
          {"start_s", f.start_s},
          {"end_s", f.end_s},
          {"ends_at_rest", f.ends_at_rest}};
}

std::string hex(std::uint64_t v) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

nlohmann::json summary_json(const SimulationResult& r, const RunInfo& info,
                            const arcsym::ControllerConfig& config) {
  nlohmann::json j;
  j["path"] = info.path_name;
  j["cell"] = info.cell_name;
  j["strategy"] = std::string(arcsym::strategy_name(r.strategy));
  j["turns"] = info.turns;
  j["cycle_ms"] = info.cycle_ms;
  j["cycles"] = r.rows.empty() ? 0 : r.rows.size() - 1;
  j["theta_bar"] = array_of(r.theta_bar);
  if (r.strategy == arcsym::Strategy::mean) {
    j["mean_iterations"] = r.mean_iterations;
    j["mean_converged"] = r.mean_converged;
  }
  j["start_theta"] = array_of(r.start.theta);
  j["start_ik_iterations"] = r.start.iterations;
  const JointFigures& w = r.whole;
  j["joint_range_rad"] = array_of(w.range);
  j["min_limit_margin_rad"] = array_of(w.min_margin);
  j["limits_respected"] = w.limits_respected;
  j["max_position_error_m"] = r.max_position_error;
  j["max_axis_error_rad"] = r.max_axis_error;
  j["cyclic_error_rad"] = w.cyclic_error;
  j["per_turn"] = nlohmann::json::array();
  for (const JointFigures& f : r.per_turn) j["per_turn"].push_back(figures_json(f));
  j["min_rcond"] = r.min_rcond;
  j["near_singular_cycles"] = r.near_singular_cycles;
  j["joint_limits_min_rad"] = array_of(config.model.limits.min);
  j["joint_limits_max_rad"] = array_of(config.model.limits.max);
  j["k_null"] = config.k_null;
  j["allowable_deviation_rad"] = array_of(config.allowable_deviation);
  j["trajectory_checksum"] = hex(trajectory_checksum(r.rows));
  j["wall_time_s"] = info.wall_time_s;
  return j;
}

}  // namespace weldpath
