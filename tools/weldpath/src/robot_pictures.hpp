// Pictures of the robot doing the weld, drawn by gnuplot from a run's joint history:
// robot.png, the arm as a stick figure (joints, links, the torch to the electrode tip) with the
// path of the tip, at a few instants, from two viewpoints; robot.gif, an animation of the whole
// run. A weld program's part is drawn too: its seams, strips of the surfaces that meet there and
// the part frame's axes. Base frame, metres.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "arcsym/kinematics/robot_model.hpp"
#include "simulation.hpp"
#include "weld_program.hpp"

namespace weldpath {

/// The part the robot welds, as lines in the base frame [m].
struct PartPicture {
  std::vector<std::vector<arcsym::Vec3>> seams;  ///< each seam's line
  /// Strips of the members' surfaces along the seams (the plate and the wall of a fillet, the
  /// two pipes of a saddle): each the seam and the strip's far edge, point for point.
  std::vector<std::array<std::vector<arcsym::Vec3>, 2>> surfaces;
  /// The part frame: its origin and the ends of its x, y and z axes; empty: not drawn.
  std::vector<arcsym::Vec3> frame;
  bool empty() const { return seams.empty() && frame.empty(); }
};

/// The program's part at `placement` (the part frame in the base frame): every seam as the curve
/// the weld follows, a strip `strip` wide of each surface it joins (both sides of a seam on one
/// surface), the part frame's axes `axis` long.
PartPicture part_picture(const WeldProgram& program, const arcsym::Pose& placement,
                         double strip = 0.05, double axis = 0.1);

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
  PartPicture part;  ///< drawn under the arm unless empty
};

/// What gnuplot is given: the data file's text (the tip's path, the figures, the part) and the
/// scripts of robot.png and robot.gif, which read it from `data_file`.
struct RobotPlot {
  std::string data, still, animation;
};
/// Throws std::runtime_error when rows is empty.
RobotPlot robot_plot(const std::vector<TrajectoryRow>& rows, const arcsym::RobotModel& model,
                     const std::string& title, const std::string& out_dir,
                     const std::string& data_file, const RobotPictureOptions& options = {});

/// Writes out_dir/robot.png and (frames > 0 and animate) out_dir/robot.gif; throws
/// std::runtime_error with gnuplot's complaint. `title` heads both.
void draw_robot(const std::vector<TrajectoryRow>& rows, const arcsym::RobotModel& model,
                const std::string& title, const std::string& out_dir,
                const RobotPictureOptions& options = {});

}  // namespace weldpath
