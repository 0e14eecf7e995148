/// \file
/// WeldController: weldctl's state machine and per-cycle logic, without any timing or I/O, so
/// the same code runs in the hard-timed loop and in unit tests on simulated drives.
///
///   boot -> configured -> (bus up) idle -> running (approach, then path) -> stopping -> idle
///                                       any state -> fault (quick stop) on a drive fault;
///                                       fault is final: weldctl is restarted to leave it
///
/// The arc (ArcSequence, the welding power source): samples on an arc segment want the arc.
/// Where the path switches the arc on or off the torch waits at that sample (its commanded rate
/// zero, as the intake's validator rehearsed it) until the sequence lets it go on: the arc
/// established at a segment's start, the burn-back over at its end. Every stop ends the arc
/// first (burn-back, post-flow); an arc that does not strike, goes out or whose source faults
/// stops the run (a controlled stop: the drives are fine).
///
/// Every command is supervised before it is published, the approach's as the path's: a joint
/// band, velocity or acceleration violation stops the run (a controlled stop) with its reason.
///
/// Each tick takes the drive feedback of this cycle and returns the joint targets to publish at
/// the next one. A path starts only from idle; it ends in a controlled stop to rest, after which
/// the robot holds position. Every loop is bounded; nothing allocates.
/// Real time: tick() never allocates, throws or blocks, and does a bounded amount of work;
/// construction may allocate (it copies the configuration).
#pragma once

#include "arcsym/firmware/arc_sequence.hpp"
#include "arcsym/firmware/command_mailbox.hpp"
#include "arcsym/firmware/controller_status.hpp"
#include "arcsym/firmware/log_ring.hpp"
#include "arcsym/firmware/path_ring.hpp"
#include "arcsym/firmware/path_step.hpp"
#include "arcsym/firmware/supervisor.hpp"
#include "arcsym/firmware/weldctl_config.hpp"

namespace arcsym::firmware {

/// What one tick asks of the bus.
struct TickOutput {
  hal::JointVector targets{};  ///< joint targets for the drives [rad]
  bool quick_stop = false;     ///< tell every drive to quick-stop (once, on entering fault)
  hal::ArcCommand arc{};       ///< for the welding power source
};

/// Cycles of the joint-space move to a path's start from `from` to `to`: a cosine profile whose
/// peak speed, on the joint that moves furthest, is the configured approach speed, and no
/// shorter than every joint's acceleration limit allows (short moves). The supervisor checks
/// the approach's commands (band, velocity, acceleration) as it checks the path's.
std::uint32_t approach_cycles(const WeldctlConfig& cfg, const Vec6& from, const Vec6& to);

/// weldctl's controller: the supervisor state machine around the core's control_cycle, fed by the
/// path ring and the command mailbox, checking every command and feedback. tick() never allocates,
/// throws or blocks and runs a bounded amount of work.
class WeldController {
 public:
  /// A controller with configuration cfg (copied) on `ring`, `mailbox` and `log`, which must
  /// outlive it. Construction may allocate (the configuration's strings); tick() never does.
  WeldController(const WeldctlConfig& cfg, WeldPathRing& ring, CommandMailbox& mailbox,
                 WeldLogRing& log);

  /// The bus is up: hold the drives' actual positions and become idle.
  void enable(const hal::CycleFeedback& fb);

  /// One control cycle. `fault` is the oldest fault event the bus queued this cycle, if any.
  TickOutput tick(const hal::CycleFeedback& fb, const hal::FaultEvent* fault);

  /// The status of the last tick.
  const ControllerStatus& status() const { return status_; }
  /// The status, for the loop to add its timing figures before publishing.
  ControllerStatus& status() { return status_; }

 private:
  enum class Phase : std::uint8_t { approach, path };

  void enter(ControllerState s);
  RunPhase run_phase() const;
  void begin_stop(StopReason r, double value);
  /// begin_stop() in a cycle whose command was refused or never came: the first ramp step now.
  void stop_here(StopReason r, double value);
  void enter_fault(StopReason r, std::uint8_t node, std::uint16_t code);
  void handle_command(const CommandRequest& c);
  void step_running();
  void step_approach();
  void step_path();
  void step_arc(const hal::ArcFeedback& fb);
  void end_arc();
  TickOutput output(bool quick_stop) const;

  WeldctlConfig cfg_;
  Controller core_;
  JointBand band_;
  WeldPathRing& ring_;
  CommandMailbox& mailbox_;
  WeldLogRing& log_;
  ControllerStatus status_;

  CommandedMotion motion_;  ///< commanded joints, virtual joint and rate
  Phase phase_ = Phase::approach;
  Vec7 approach_from_ = Vec7::Zero();
  Vec7 approach_to_ = Vec7::Zero();
  std::uint32_t approach_steps_ = 0;
  std::uint32_t approach_k_ = 0;
  std::uint64_t cycle_ = 0;

  ArcSequence arc_;
  ArcStep arc_step_{};       ///< this cycle's step of the arc sequence
  bool arc_wanted_ = false;  ///< the last sample taken or held lies on an arc segment
  float wire_feed_ = 0.0F;   ///< its set point [m/min]
  bool have_held_ = false;   ///< a sample waits for the arc (held_)
  RingSample held_{};
};

}  // namespace arcsym::firmware
