// A weld program as a welding engineer writes it (docs/programs.md): seams in order, each a
// built-in geometry or a point file, with a travel speed, the torch's work and travel angles, the
// stick-out, a weave, where the arc starts and ends, and how the torch comes in and goes away.
// SI units and radians here; the file says mm, mm/s and degrees (program_file.hpp reads it).
#pragma once

#include <string>
#include <vector>

#include "seam_geometry.hpp"

namespace weldpath {

enum class WeavePattern { none, sine, triangle, trapezoid };

struct Weave {
  WeavePattern pattern = WeavePattern::none;
  double amplitude = 0.0;  ///< each side of the seam [m]
  double frequency = 0.0;  ///< [Hz]
  double dwell = 0.0;      ///< trapezoid: time held at each side [s]
};

struct Seam {
  std::string name;  ///< "seam 1" unless the file names it
  std::string type;  ///< pipe-bride | saddle | fillet | points
  int line = 0;      ///< of its [[seam]] header, for messages
  std::vector<SeamPoint> points;
  double speed = 0.005;  ///< travel speed [m/s]
  double work_angle = 0.7853981633974483;
  double travel_angle = 0.0;  ///< > 0: push (forehand), < 0: drag (backhand) [rad]
  double stick_out = 0.015;   ///< contact tip to work [m]
  double bead_width = 0.008;  ///< how wide the weave may be, side to side [m]
  double approach = 0.03;     ///< along the electrode to the arc start [m]
  double retract = 0.03;      ///< along the electrode from the arc end [m]
  double arc_start = 0.0;     ///< along the seam [m]
  double arc_end = -1.0;      ///< along the seam [m]; < 0: the seam's end
  double wire_feed = 0.0;     ///< the power source's set point [m/min]; 0: weldctl's default
  Weave weave;
};

struct WeldProgram {
  std::string file;
  std::string name;
  double ramp_s = 0.5;               ///< speed ramps of every move from and to rest [s]
  double approach_speed = 0.02;      ///< approach and retract along the electrode [m/s]
  double air_fraction = 0.2;         ///< air moves: this fraction of the joint limits
  double nominal_stick_out = 0.015;  ///< the stick-out at which the cell's tool point is the tip
  std::vector<Seam> seams;
};

}  // namespace weldpath
