// Joint trajectories for drive-master: read from weldpath's trajectory.csv (header
// t,theta1,...,theta7,px,py,pz,qx,qy,qz; theta7 is the virtual joint and is ignored), or
// generated (a smooth joint-space demo motion), then resampled at the control period.
#pragma once

#include <string>
#include <vector>

#include "arcsym/hal/drive_bus.hpp"

namespace drive_master {

struct Trajectory {
  std::vector<double> t;                    // seconds, increasing
  std::vector<arcsym::hal::JointVector> q;  // theta1..theta6
};

// Throws std::runtime_error with the file and line on any malformed input. Stops reading
// once a sample lies more than max_seconds (if > 0) after the first one.
Trajectory read_csv(const std::string& path, double max_seconds = 0.0);

// A cosine move of every joint by about `amplitude` (alternating sign) from `start`, over
// `seconds`, ending at rest.
Trajectory demo(const arcsym::hal::JointVector& start, double seconds, double amplitude);

// Samples at k * dt (k = 0, 1, ...) up to the end (or max_seconds), linear in between.
std::vector<arcsym::hal::JointVector> resample(const Trajectory& tr, double dt, double max_seconds);

// A cosine blend from a to b whose peak joint speed is at most `speed` rad/s, at least
// `min_seconds` long, sampled at dt (last sample = b).
std::vector<arcsym::hal::JointVector> approach(const arcsym::hal::JointVector& a,
                                               const arcsym::hal::JointVector& b, double speed,
                                               double dt, double min_seconds);

}  // namespace drive_master
