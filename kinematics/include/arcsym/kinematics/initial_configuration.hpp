/// \file
/// Inverse kinematics from a seed for a path's first pose: damped Newton steps on the LQ solve,
/// a bounded number of them. With the augmented chain the same iteration also descends z along
/// the self-motion, so the weld starts where the avoidance strategy would take it anyway.
/// Real time: nothing here allocates (fixed-size Eigen types only) or throws, and every loop has a
/// fixed bound.
#pragma once

#include "arcsym/kinematics/controller.hpp"

namespace arcsym {

/// Bounds and tolerances of the start-pose IK (solve_initial_configuration).
struct IkOptions {
  int max_iterations = 500;  ///< iteration bound (the loop never runs longer)
  double tolerance = 1e-12;  ///< on |pose error| (m and rad mixed, as the twist)
  double max_step = 0.3;     ///< largest joint change per iteration [rad]
  double null_step = 0.5;    ///< fraction of the null-space descent of z taken per iteration
};

/// The start-pose IK's answer; converged says whether the tolerance was met within the bound.
struct IkResult {
  Vec7 theta = Vec7::Zero();    ///< joint values found [rad]; theta(6) is the virtual joint
  int iterations = 0;           ///< iterations used
  bool converged = false;       ///< the pose error fell below the tolerance
  double position_error = 0.0;  ///< remaining tip position error [m]
  double axis_error = 0.0;      ///< remaining tool-axis angle error [rad]
};

/// Solve for the frame `target` from `seed` with the controller's chain and strategy: the
/// six-joint chain (virtual joint held at seed(6)) for Strategy::none, else the augmented chain
/// with z descended in the null space until its null-space gradient vanishes.
IkResult solve_initial_configuration(const Controller& c, const Pose& target, const Vec7& seed,
                                     const IkOptions& options = {});

}  // namespace arcsym
