// What would make a refused path acceptable, from the validator's verdict and how the path was
// timed: a longer ramp when the start or the stop is too abrupt, a lower speed when the motion
// itself asks too much of a joint, another placement when a limit or the reach is the problem.
#pragma once

#include <string>

#include "arcsym/firmware/path_validator.hpp"

namespace weldpath {

struct PathTiming {
  double dt = 0.004;        ///< cycle [s]
  double ramp_s = 0.0;      ///< ramps at both ends [s]
  double duration_s = 0.0;  ///< of the run [s]
  /// A path file's own duration, ramps not included [s]; < 0: not a file. A longer ramp than
  /// this needs --retime (load_path_file refuses it otherwise), and the advice says so.
  double file_s = -1.0;
};

/// One line "fix: ..." for a rejected path ("" when the validator did not reject).
std::string fix_for(const arcsym::firmware::PathValidator& v, const PathTiming& timing);

}  // namespace weldpath
