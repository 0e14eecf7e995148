#include "program_path.hpp"

#include <algorithm>
#include <cstdio>

#include "program_file.hpp"

namespace weldpath {

PlanContext plan_context(const arcsym::cell::Cell& cell, const arcsym::Pose& placement, double dt) {
  PlanContext p;
  p.model = cell.model;
  p.placement = placement;
  p.home = cell.home;
  for (int j = 0; j < 6; ++j) {
    p.max_velocity(j) = cell.drives[static_cast<std::size_t>(j)].max_velocity;
    p.max_acceleration(j) = cell.drives[static_cast<std::size_t>(j)].max_acceleration;
  }
  p.dt = dt;
  return p;
}

LoadedProgram load_program(const std::string& file, const PlanContext& context) {
  LoadedProgram out;
  out.program = read_program_file(file);
  out.plan = plan_program(out.program, context);
  char text[160];
  std::snprintf(text, sizeof text, " (program '%s', %zu seam(s), %zu arc segment(s))",
                out.program.name.c_str(), out.program.seams.size(), out.plan.arc_events.size() / 2);
  out.description = file + text;
  return out;
}

nlohmann::json program_json(const LoadedProgram& p, double dt) {
  nlohmann::json moves = nlohmann::json::array(), events = nlohmann::json::array();
  for (const PlannedMove& m : p.plan.moves)
    moves.push_back({{"move", to_string(m.kind)},
                     {"seam", p.program.seams[static_cast<std::size_t>(m.seam)].name},
                     {"from_s", static_cast<double>(m.first) * dt},
                     {"to_s", static_cast<double>(m.last) * dt}});
  for (const ArcEvent& e : p.plan.arc_events)
    events.push_back({{"event", e.kind == ArcEventKind::arc_on ? "arc_on" : "arc_off"},
                      {"seam", p.program.seams[static_cast<std::size_t>(e.seam)].name},
                      {"t_s", static_cast<double>(e.sample) * dt},
                      {"sample", e.sample}});
  return {{"name", p.program.name}, {"moves", moves}, {"arc_events", events}};
}

std::string describe_sample(const LoadedProgram& p, std::size_t k) {
  if (p.plan.moves.empty()) return "";
  k = std::min(k, p.plan.moves.back().last);  // the simulation's final state: the end
  for (auto it = p.plan.moves.rbegin(); it != p.plan.moves.rend(); ++it)
    if (k >= it->first && k <= it->last)
      return std::string(to_string(it->kind)) + ", " +
             p.program.seams[static_cast<std::size_t>(it->seam)].name;
  return "";
}

void print_timeline(const LoadedProgram& p, double dt, const char* indent) {
  for (const std::string& line : describe_plan(p.program, p.plan, dt))
    std::printf("%s%s\n", indent, line.c_str());
}

std::vector<arcsym::firmware::ArcSegment> arc_segments(const ProgramPlan& plan) {
  std::vector<arcsym::firmware::ArcSegment> out;
  for (const ArcEvent& e : plan.arc_events) {
    if (e.kind == ArcEventKind::arc_on)
      out.push_back({static_cast<std::uint32_t>(e.sample), static_cast<std::uint32_t>(e.sample),
                     e.wire_feed_m_min});
    else if (!out.empty())
      out.back().end = static_cast<std::uint32_t>(e.sample + 1);
  }
  return out;
}

}  // namespace weldpath
