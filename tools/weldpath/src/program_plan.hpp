// A weld program made into what the robot runs: one sample (tip p, tool axis q, part frame) per
// control cycle, sent and validated like any path file. In order, for each seam: an air move
// from the previous seam (a joint-space move at a fraction of the joint limits, from rest to
// rest), the approach along the electrode to the arc start, the weld from the arc start to the
// arc end (travel speed with ramps from and to rest, torch angles, weave), the retract along the
// electrode. The arc's switching points are kept as events for the power source to act on.
#pragma once

#include <string>
#include <vector>

#include "arcsym/kinematics/robot_model.hpp"
#include "path_files.hpp"
#include "weld_program.hpp"

namespace weldpath {

/// What the plan needs of the cell and the machine: the robot (for the air moves' inverse
/// kinematics, always solved with the mid-joint descent so every command plans alike), where
/// the part is, where the robot rests, the joints' ratings (air moves keep to a fraction) and
/// the cycle.
struct PlanContext {
  arcsym::RobotModel model = arcsym::puma560_welding_torch();
  arcsym::Pose placement;
  arcsym::Vec6 home = arcsym::Vec6::Zero();
  arcsym::Vec6 max_velocity = arcsym::Vec6::Constant(2.0);
  arcsym::Vec6 max_acceleration = arcsym::Vec6::Constant(10.0);
  double dt = 0.004;
};

enum class MoveKind { air, approach, weld, retract };
const char* to_string(MoveKind k);

struct PlannedMove {
  MoveKind kind = MoveKind::weld;
  int seam = 0;                     ///< index into the program's seams
  std::size_t first = 0, last = 0;  ///< samples, both included
};

/// The arc switched on or off at a sample: where a power source hooks in (the samples between
/// an arc_on and its arc_off are the weld).
enum class ArcEventKind { arc_on, arc_off };
struct ArcEvent {
  ArcEventKind kind = ArcEventKind::arc_on;
  std::size_t sample = 0;
  int seam = 0;
  double wire_feed_m_min = 0.0;  ///< the seam's set point (0: weldctl's default)
};

struct ProgramPlan {
  std::vector<PathPoint> samples;
  std::vector<PlannedMove> moves;
  std::vector<ArcEvent> arc_events;
};

/// The torch at a point of a seam: electrode axis q (towards the work) from the work and travel
/// angles, and the direction the weave swings (across the seam, perpendicular to the electrode).
struct TorchAxes {
  arcsym::Vec3 q, weave;
};
TorchAxes torch_axes(const SeamFrame& f, double work_angle, double travel_angle);

/// The weave's lateral offset in units of its amplitude at time t since the arc started; the
/// triangle's and the trapezoid's corners are rounded over 8 % of a period (parabolic blends),
/// so the weave has no velocity step.
double weave_shape(const Weave& w, double t);

/// Throws std::runtime_error "FILE:LINE: reason" for a seam the robot cannot reach.
ProgramPlan plan_program(const WeldProgram& program, const PlanContext& context);

/// The timeline as lines for reports: one per move, with the arc events.
std::vector<std::string> describe_plan(const WeldProgram& program, const ProgramPlan& plan,
                                       double dt);

}  // namespace weldpath
