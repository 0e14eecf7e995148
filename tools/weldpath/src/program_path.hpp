// A weld program file as check, simulate and send use it: read, planned against the cell and
// the machine, and described for reports (the timeline of moves and arc events).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "arcsym/cell/cell.hpp"
#include "arcsym/firmware/arc_segment.hpp"
#include "program_plan.hpp"

namespace weldpath {

struct LoadedProgram {
  WeldProgram program;
  ProgramPlan plan;
  std::string description;  ///< "prog.toml (program 'x', 2 seams)"
};

/// The plan's context: the cell (robot, home, the drives' ratings the air moves keep to a
/// fraction of), where the part is, the cycle. What check, simulate and send all plan with, so
/// the three give the same samples for the same cell, placement and cycle.
PlanContext plan_context(const arcsym::cell::Cell& cell, const arcsym::Pose& placement, double dt);

/// Throws std::runtime_error "FILE:LINE: reason".
LoadedProgram load_program(const std::string& file, const PlanContext& context);

/// The program's moves and arc events for summary.json: [{"move", "seam", "from_s", "to_s"}],
/// [{"event": "arc_on", "seam", "t_s", "sample"}].
nlohmann::json program_json(const LoadedProgram& p, double dt);

/// The plan's arc segments as weldctl takes them (PATH_ARC): each weld from its arc_on sample
/// through its arc_off sample (the seam's end point, welded too), at the seam's wire feed.
std::vector<arcsym::firmware::ArcSegment> arc_segments(const ProgramPlan& plan);

/// What the plan does at sample k, e.g. "weld, branch saddle" (the last move that holds it).
std::string describe_sample(const LoadedProgram& p, std::size_t k);

/// Prints the timeline, one move a line, with the given indent.
void print_timeline(const LoadedProgram& p, double dt, const char* indent);

}  // namespace weldpath
