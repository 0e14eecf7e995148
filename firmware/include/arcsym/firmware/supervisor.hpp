/// \file
/// Per-cycle supervision: every check the cycle makes before it publishes a joint command, as
/// pure functions of the command, the previous commands, the drive feedback and the core's
/// result. The first check that fails names the stop reason; the caller reacts.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include "arcsym/firmware/controller_status.hpp"
#include "arcsym/firmware/weldctl_config.hpp"
#include "arcsym/hal/drive_bus.hpp"
#include "arcsym/kinematics/controller.hpp"

namespace arcsym::firmware {

/// The joint band a command may occupy: the limits pulled in by the margin.
struct JointBand {
  Vec6 lo = Vec6::Zero();  ///< lowest command per joint [rad]
  Vec6 hi = Vec6::Zero();  ///< highest command per joint [rad]
};
/// The band of `limits` pulled in by `margin` [rad] on both sides.
JointBand command_band(const JointLimits& limits, double margin);

/// Checks of any commanded motion, the path's and the approach's alike: the new command `next`
/// after `prev` (commanded a cycle ago) moving at `prev_rate`. Order: joint band (a joint
/// outside it, where the drives were parked, may only move back towards it), velocity,
/// acceleration.
StopReason check_motion(const SupervisionLimits& s, const JointBand& band, const Vec6& prev,
                        const Vec6& prev_rate, const Vec6& next, double dt);

/// Checks of a new path command: the core's result (its conditioning against min_rcond, the
/// controller's floor, ControllerConfig::min_rcond), then check_motion.
/// Order: bad sample, singularity, joint band, velocity, acceleration.
StopReason check_command(const SupervisionLimits& s, const JointBand& band, const Vec6& prev,
                         const Vec6& prev_rate, const Vec6& next, const CycleResult& core,
                         double min_rcond, double dt);

/// Checks of the drive feedback against the command it answers: faults, lost nodes, following
/// error (only axes that reported this cycle are compared).
StopReason check_feedback(const SupervisionLimits& s, const hal::CycleFeedback& fb,
                          const Vec6& commanded);

/// The stop reason of a fault the bus queued (or the cycle made of a transport failure): a
/// heartbeat loss names its drive, a bus-level failure (an error frame such as bus-off, or the
/// transport gone) is a bus error, anything else a drive reported is a drive fault.
StopReason fault_stop_reason(const hal::FaultEvent& e);

/// The event the cycle queues when DriveBus::cycle() reports a transport error: a bus error of
/// the bus as a whole (axis 0xFF, node 0, detail 0 for "no CAN error class: the transport").
hal::FaultEvent transport_failure_event(std::int64_t time_ns);

/// One cycle of a controlled stop: each joint's rate moves towards zero by at most
/// decel * dt, and the command never leaves the band (the rate is cut at its edge; a joint
/// already outside it moves no further out).
/// Returns true once every joint is at rest.
bool controlled_stop_step(const JointBand& band, double decel, double dt, Vec6& theta, Vec6& rate);

}  // namespace arcsym::firmware
