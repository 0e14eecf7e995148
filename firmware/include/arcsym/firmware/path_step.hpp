/// \file
/// The step from one path sample to the next, as the cycle takes it and as the intake's
/// validator rehearses it before a sample reaches the ring: one function for both, so what the
/// validator accepts is exactly what the cycle will command.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include "arcsym/firmware/controller_status.hpp"
#include "arcsym/firmware/supervisor.hpp"
#include "arcsym/firmware/weldctl_config.hpp"
#include "arcsym/kinematics/controller.hpp"

namespace arcsym::firmware {

/// The commanded motion carried from cycle to cycle: the six joints, the virtual joint (it
/// lives only here, never on the bus) and the rate of the last cycle.
struct CommandedMotion {
  Vec6 theta = Vec6::Zero();   ///< commanded joints [rad]
  double virtual_joint = 0.0;  ///< the virtual joint theta7 [rad]
  Vec6 rate = Vec6::Zero();    ///< commanded joint rate of the last cycle [rad/s]
};

/// One path sample's step, worked out but not yet taken.
struct PathStep {
  CycleResult core;                       ///< the controller's cycle on the sample
  Vec6 next = Vec6::Zero();               ///< the joints the step commands [rad]
  Vec6 rate = Vec6::Zero();               ///< (next - theta) / dt [rad/s]
  StopReason verdict = StopReason::none;  ///< supervision's verdict; none: it may be published
};

/// Reads the controller, the supervision limits and band, the motion so far and the sample;
/// returns the step: control_cycle from (theta, virtual joint), then check_command on its
/// command. Takes nothing: see take_path_step.
PathStep plan_path_step(const Controller& core, const SupervisionLimits& limits,
                        const JointBand& band, const CommandedMotion& motion,
                        const PathSample& sample, double dt);

/// Moves motion to a step's command (theta, virtual joint, rate); only for a step whose verdict
/// is none.
void take_path_step(CommandedMotion& motion, const PathStep& step);

}  // namespace arcsym::firmware
