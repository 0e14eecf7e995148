/// \file
/// PathValidator: decides whether a weld path may run, before any of it moves the robot, by
/// doing to every sample what the cycle will do to it: complete the five-DOF sample (p, q) into
/// a frame and a twist, check it for NaN and jumps, solve the start configuration from the
/// current command, then run the core's control_cycle and the supervisor's check_command on it
/// from that configuration, exactly as WeldController::step_path does. A sample that passes is
/// handed out as the RingSample the cycle will execute; the first that fails ends the path with
/// a one-line reason naming the sample.
///
/// Arc segments (set_arc_segments, before the first sample): the samples [first, end) of each
/// want the arc. Where a sample switches the arc on or off the cycle waits for the power source
/// with the torch at rest, so the rehearsal zeroes the commanded rate there as the cycle does,
/// and refuses a switch at a sample the torch reaches at a speed it could not stop from within
/// one cycle (a joint rate above its acceleration limit times the cycle).
///
/// Incremental by design: the state lives in the object, so a streamed path longer than the
/// ring is validated sample by sample as it arrives. No heap, no exceptions; each call does a
/// bounded amount of work (the start-configuration solve is the largest: <= 1000 iterations).
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "arcsym/firmware/arc_segment.hpp"
#include "arcsym/firmware/path_ring.hpp"
#include "arcsym/firmware/path_step.hpp"
#include "arcsym/firmware/supervisor.hpp"
#include "arcsym/firmware/weldctl_config.hpp"
#include "arcsym/kinematics/controller.hpp"

namespace arcsym::firmware {

/// A weld path sample as a user gives it: tip position and tool axis, part frame [m].
struct PartSample {
  Vec3 p = Vec3::Zero();   ///< tip position in the part frame [m]
  Vec3 q = Vec3::UnitZ();  ///< tool axis in the part frame (normalised by the validator)
};

/// Why a path was rejected.
enum class PathFault : std::uint8_t {
  none,
  not_finite,          ///< NaN or infinity in a sample
  zero_axis,           ///< tool axis of (near) zero length
  position_jump,       ///< tip step beyond supervision.max_position_jump_m
  axis_jump,           ///< tool-axis step beyond supervision.max_axis_jump_rad
  unreachable,         ///< the start configuration solve did not reach the first pose
  start_outside_band,  ///< the start configuration is within the margin of a joint limit
  joint_limit,         ///< the dry run comes within the margin of a joint limit
  velocity_limit,
  acceleration_limit,
  singularity,       ///< conditioning below the controller's min_rcond ([supervision] min_rcond)
  tracking_error,    ///< the core cannot follow: tip or axis error beyond the tolerance
  empty,             ///< a path without samples
  arc_while_moving,  ///< the arc switches at a sample the torch does not reach at rest
};

/// The fault's name, a static string.
const char* to_string(PathFault f);

/// Figures of the samples validated so far (the report of `weldpath check` and of an accept).
struct ValidationFigures {
  std::uint32_t samples = 0;              ///< samples validated
  Vec6 min_margin = Vec6::Constant(1e9);  ///< closest approach to a limit per joint [rad]
  Vec6 max_rate = Vec6::Zero();           ///< |joint rate| per joint [rad/s]
  Vec6 max_acceleration = Vec6::Zero();   ///< |joint acceleration| per joint [rad/s^2]
  double max_position_error = 0.0;        ///< core tip error [m]
  double max_axis_error = 0.0;            ///< core axis error [rad]
  double min_rcond = 1e9;                 ///< worst conditioning figure of the core's solve
  double max_position_step = 0.0;         ///< largest tip step between samples [m]
  double max_axis_step = 0.0;             ///< largest tool-axis step between samples [rad]
};

/// How close the validator's own solves must come.
struct ValidatorTolerances {
  double ik_tolerance = 1e-6;        ///< start solve: residual tip [m] and axis [rad] error
  double max_position_error = 1e-3;  ///< dry run: core tip error [m]
  double max_axis_error = 1e-2;      ///< dry run: core axis error [rad]
};

/// The tool's x axis, in the part frame, at the joints `current` (theta(6): virtual joint).
Vec3 first_frame_x_axis(const RobotModel& model, const Pose& placement, const Vec7& current);

/// How a five-DOF path starts (PathValidator::first_frame): its first frame's x axis and the
/// seed of its start solve.
struct FirstFrame {
  Vec3 x_axis = Vec3::UnitX();  ///< part frame; later frames follow by parallel transport
  Vec7 seed = Vec7::Zero();     ///< where the start-configuration solve begins
};

/// Judges a path before a sample of it reaches the cycle: samples, jumps, the start configuration,
/// then a dry run of the core with the controller's configuration and the supervisor's checks.
/// Fixed storage; never allocates or throws (a rejection is a value: fault(), reason()).
class PathValidator {
 public:
  /// A validator judging paths with the controller's configuration and the given tolerances.
  explicit PathValidator(const WeldctlConfig& config, const ValidatorTolerances& tol = {});

  /// A new path, to start from the commanded joints `current` (theta(6): virtual joint).
  void begin(const Vec7& current);
  /// The path's arc segments, in order, before its first sample. False (nothing set) for more
  /// than kMaxArcSegments, a segment that is empty, overlaps or precedes the one before, a set
  /// point outside [0, 30] m/min, or samples already pushed; `why` says which.
  bool set_arc_segments(const ArcSegment* segments, std::size_t count, char* why, std::size_t cap);
  /// Arc segments of the current path.
  std::size_t arc_segments() const { return arc_count_; }

  /// A five-DOF sample in the part frame. Its twist needs its successor, so what comes out is
  /// the previous sample, completed and validated: returns true when `out` holds one.
  bool push(const PartSample& s, RingSample& out);

  /// A complete sample (frame and twist) in the part frame, e.g. from the parametric pipe-bride:
  /// validated at once; returns true when `out` holds it. Do not mix with push() in one path.
  bool push_complete(const PathSample& in_part, RingSample& out);

  /// How a five-DOF path whose first sample is `first` starts from the commanded joints
  /// `current`. Its first frame's roll about q is free: it starts from the tool's x axis at
  /// `current`, so a six-joint strategy, which tracks the whole frame, turns the least; with
  /// strategy none the augmented chain (whose virtual joint is the roll) solves the first pose
  /// and the frame and the start solve's seed are the posture it reaches. Reads only the
  /// configuration. An offline prediction that starts a path the same way (weldpath simulate)
  /// predicts what the cycle executes to rounding.
  FirstFrame first_frame(const Vec7& current, const PartSample& first) const;

  /// The end of the path: returns true with the pending last sample (marked `last`) in `out`.
  /// A path of no samples is rejected here.
  bool finish(RingSample& out);

  /// True once the path was refused.
  bool rejected() const { return fault_ != PathFault::none; }
  /// Why it was refused (none while it is not).
  PathFault fault() const { return fault_; }
  /// Index of the sample that failed (valid when rejected()).
  std::uint32_t fault_index() const { return fault_index_; }
  /// One line: the reason of a rejection, naming the sample and the figure against its limit.
  const char* reason() const { return reason_; }
  /// Samples handed out so far.
  std::uint32_t validated() const { return figures_.samples; }
  /// True once the first sample set the start configuration.
  bool started() const { return started_; }
  /// The configuration (six joints + virtual joint) at the path's first pose.
  const Vec7& start_theta() const { return start_theta_; }
  /// Figures of the samples validated so far.
  const ValidationFigures& figures() const { return figures_; }
  /// The dry run's joints (theta(6): virtual joint) after the samples validated so far: what
  /// the cycle commands after executing the same samples from start_theta().
  Vec7 dry_run_theta() const {
    Vec7 t;
    t.head<6>() = motion_.theta;
    t(6) = motion_.virtual_joint;
    return t;
  }
  /// The cycle period the path is judged at [s].
  double dt() const { return dt_; }

  /// One line of figures: samples, start_theta, min margin, max rates; for logs and reports.
  void summary(char* out, std::size_t n) const;

 private:
  bool check_input(const Vec3& p, const Vec3& q, std::uint32_t index);
  bool dry_run(const PathSample& base, std::uint32_t index, bool last, RingSample& out);
  bool solve_start(const PathSample& base, std::uint32_t index);
  void reject(PathFault f, std::uint32_t index, const char* fmt, ...)
      __attribute__((format(printf, 4, 5)));
  void explain_stop(StopReason why, std::uint32_t index, const Vec6& next, const Vec6& rate,
                    const Vec6& accel, const CycleResult& r);

  Controller core_;
  Controller free_roll_;  ///< the augmented chain: picks the first frame's roll (strategy none)
  SupervisionLimits limits_;
  JointBand band_;
  Pose placement_;
  ValidatorTolerances tol_;
  double dt_;

  // Per path.
  Vec7 current_ = Vec7::Zero();
  Vec7 seed_ = Vec7::Zero();  ///< where the start solve begins
  Vec7 start_theta_ = Vec7::Zero();
  bool started_ = false;  ///< the start configuration is solved
  /// push(): the samples completed into part frames; a frame waits there for its successor
  FrameStream frames_;
  Vec3 last_p_ = Vec3::Zero();  ///< previous input sample (jump checks)
  Vec3 last_q_ = Vec3::UnitZ();
  bool have_last_ = false;
  std::uint32_t inputs_ = 0;                       ///< samples received
  CommandedMotion motion_;                         ///< dry run state, as WeldController keeps it
  std::array<ArcSegment, kMaxArcSegments> arc_{};  ///< the path's arc segments
  std::size_t arc_count_ = 0;
  std::size_t arc_next_ = 0;  ///< first segment not yet behind the dry run
  bool arc_on_ = false;       ///< the previous sample wanted the arc
  ValidationFigures figures_;
  PathFault fault_ = PathFault::none;
  std::uint32_t fault_index_ = 0;
  char reason_[256] = {};
};

}  // namespace arcsym::firmware
