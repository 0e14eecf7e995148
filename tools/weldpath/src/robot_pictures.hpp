// Pictures of the robot doing the weld, drawn by gnuplot from a run's joint history:
// robot.png, the arm as a stick figure (joints, links, the torch to the electrode tip) with the
// path of the tip, at a few instants, from two viewpoints; robot.gif, an animation of the whole
// run. Base frame, metres.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "arcsym/kinematics/robot_model.hpp"
#include "simulation.hpp"

namespace weldpath {

/// The points of the stick figure at joint values theta: the base, each joint's origin in turn,
/// and last the tool point (the electrode frame's origin). Base frame.
std::vector<arcsym::Vec3> stick_figure(const arcsym::RobotModel& model, const arcsym::Vec7& theta);

struct RobotPictureOptions {
  int instants = 4;  ///< stick figures in robot.png
  int frames = 48;   ///< frames of robot.gif (0: no animation)
  /// false: robot.gif is not drawn, but robot.png is the same picture as with it (its axes still
  /// hold the animation's figures).
  bool animate = true;
  int frame_delay_cs = 8;  ///< per frame [1/100 s]
  /// What the robot does at row k ("weld seam 1"), for the panels' titles; may be empty.
  std::function<std::string(std::size_t)> describe;
};

/// Writes out_dir/robot.png and (frames > 0 and animate) out_dir/robot.gif; throws
/// std::runtime_error with gnuplot's complaint. `title` heads both.
void draw_robot(const std::vector<TrajectoryRow>& rows, const arcsym::RobotModel& model,
                const std::string& title, const std::string& out_dir,
                const RobotPictureOptions& options = {});

}  // namespace weldpath
