#include "path_advice.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace weldpath {

namespace fw = arcsym::firmware;

namespace {

/// The figure and its limit from the validator's reason ("... 12.58 rad/s^2 beyond 10 ...").
bool figure_and_limit(const char* reason, const char* unit, double& figure, double& limit) {
  const std::string pattern = std::string(" ") + unit + " beyond ";
  const char* at = std::strstr(reason, pattern.c_str());
  if (!at) return false;
  const char* start = at;
  while (start > reason && start[-1] != ' ') --start;
  return std::sscanf(start, "%lf", &figure) == 1 &&
         std::sscanf(at + pattern.size(), "%lf", &limit) == 1 && limit > 0.0;
}

}  // namespace

std::string fix_for(const fw::PathValidator& v, const PathTiming& timing) {
  if (!v.rejected()) return "";
  const double t = static_cast<double>(v.fault_index()) * timing.dt;
  const double r = timing.ramp_s;
  const bool in_ramp = t <= r + timing.dt || t >= timing.duration_s - r - timing.dt;
  char text[256];
  double figure = 0.0, limit = 0.0;
  switch (v.fault()) {
    case fw::PathFault::acceleration_limit:
      if (!figure_and_limit(v.reason(), "rad/s^2", figure, limit)) break;
      if (in_ramp) {
        // A cosine ramp's acceleration falls as 1/ramp.
        const double longer =
            std::max(std::ceil(std::max(r, 0.5) * figure / limit * 1.25 * 10.0) / 10.0, r + 0.1);
        const int n = std::snprintf(
            text, sizeof text, "fix: a longer ramp at t = %.3f s, e.g. --ramp-s %.1f (now %g s)", t,
            longer, r);
        if (timing.file_s >= 0.0 && longer > timing.file_s && n > 0)
          std::snprintf(text + n, sizeof text - static_cast<std::size_t>(n),
                        " with --retime: the path lasts only %.3g s", timing.file_s);
      } else {
        // Accelerations along a path grow with the square of the speed.
        std::snprintf(text, sizeof text,
                      "fix: a lower speed at t = %.3f s: at most %.0f %% of it (APT-CL --speed, "
                      "a CSV's times stretched, a program's speed_mm_s)",
                      t, 100.0 * std::sqrt(limit / figure) / 1.1);
      }
      return text;
    case fw::PathFault::velocity_limit:
      if (!figure_and_limit(v.reason(), "rad/s", figure, limit)) break;
      std::snprintf(text, sizeof text,
                    "fix: a lower speed at t = %.3f s: at most %.0f %% of it (APT-CL --speed, "
                    "a CSV's times stretched, a program's speed_mm_s)",
                    t, 100.0 * limit / figure / 1.1);
      return text;
    case fw::PathFault::position_jump:
    case fw::PathFault::axis_jump:
      return "fix: points closer together (the step between two samples is a jump), or a lower "
             "speed";
    case fw::PathFault::unreachable:
    case fw::PathFault::start_outside_band:
    case fw::PathFault::joint_limit:
      return "fix: another placement of the part (weldpath place) or strategy, or a path that "
             "stays inside the robot's reach";
    case fw::PathFault::singularity:
    case fw::PathFault::tracking_error:
      return "fix: another placement of the part (weldpath place), away from the singularity, "
             "or a lower speed";
    default:
      break;
  }
  return "fix: see the reason above";
}

}  // namespace weldpath
