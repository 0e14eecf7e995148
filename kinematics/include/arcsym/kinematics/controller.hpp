/// \file
/// The per-cycle function the firmware calls: closed-loop tracking of one path sample, redundancy
/// resolution and one explicit integration step. Pure: the caller owns the state (theta, including
/// the virtual joint, which lives only here). Its operation count does not depend on the inputs.
/// Real time: nothing here allocates (fixed-size Eigen types only) or throws, and every loop has a
/// fixed bound.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "arcsym/kinematics/path_sample.hpp"
#include "arcsym/kinematics/redundancy.hpp"
#include "arcsym/kinematics/robot_model.hpp"

namespace arcsym {

/// How the redundancy of the augmented chain is spent (the paper's three runs).
enum class Strategy : std::uint8_t {
  none,  ///< six-joint solve, no avoidance, virtual joint held at its value
  mid,   ///< augmented solve, theta_bar = theta_R (eq. 7)
  mean,  ///< augmented solve, theta_bar = theta_Lambda (eq. 8), supplied by the caller
};

/// The strategies' names as configuration files and command lines spell them, in enum order.
inline constexpr std::array<std::string_view, 3> kStrategyNames = {"none", "mid", "mean"};

/// The name of s ("none", "mid", "mean").
constexpr std::string_view strategy_name(Strategy s) {
  return kStrategyNames[static_cast<std::size_t>(s)];
}

/// The strategy called name into out; false (out untouched) when no strategy has that name.
constexpr bool parse_strategy(std::string_view name, Strategy& out) {
  for (std::size_t i = 0; i < kStrategyNames.size(); ++i) {
    if (kStrategyNames[i] == name) {
      out = static_cast<Strategy>(i);
      return true;
    }
  }
  return false;
}

/// The controller's configuration: the robot, the strategy and its gains, the cycle period. Plain
/// data, set up once before the cycle; units in each member.
struct ControllerConfig {
  /// robot chain, tool, limits and theta_R (default: the paper's Table 1 Puma)
  RobotModel model = puma560_welding_torch();
  Strategy strategy = Strategy::mid;                 ///< redundancy strategy (default: mid-joint)
  Vec6 theta_bar = puma560_welding_torch().theta_R;  ///< theta_R (mid) or theta_Lambda (mean)
  Vec6 allowable_deviation = half_ranges(puma560_limits());  ///< W_ii = 1 / dev_i^2
  double k_null = 1.0;                                       ///< h = -k grad z [rad^2/s]
  double feedback_gain = 0.0;  ///< K of t = t_d + K e [1/s]; 0 means 1/dt (dead-beat)
  double dt = 0.004;           ///< cycle period [s]
  double pivot_floor = 1e-6;   ///< LQ pivot floor (singularity guard), units of J
  double min_rcond = 1e-3;     ///< below this conditioning the cycle reports near_singular
};

/// Everything derived from the configuration once, so the cycle does no set-up work.
struct Controller {
  ControllerConfig config;   ///< the configuration the controller was made from
  LimitObjective objective;  ///< the limit objective z (W, theta_bar, k) derived from it
  double gain = 0.0;         ///< resolved feedback gain [1/s]
};

/// Validates nothing beyond what it needs: dt > 0 and allowable deviations > 0 are the caller's.
Controller make_controller(const ControllerConfig& config);

/// How one control cycle went.
enum class CycleStatus : std::uint8_t {
  ok,             ///< solved with full conditioning
  near_singular,  ///< conditioning below min_rcond; the solution is damped where pivots are small
  bad_input,      ///< a non-finite number in theta or the sample; theta is held
};

/// The outcome of one control cycle: the next joint state, the rates and the figures a supervisor
/// checks. Angles in rad, rates in rad/s, lengths in m, frames in the robot base frame.
struct CycleResult {
  Vec7 theta_next = Vec7::Zero();  ///< theta + dt * rate
  Vec7 rate = Vec7::Zero();  ///< joint rates of the cycle [rad/s]; rate(6) is the virtual joint's
  CycleStatus status = CycleStatus::ok;  ///< how the cycle went (ok, near_singular, bad_input)
  double rcond = 0.0;                    ///< conditioning figure of the solve
  double position_error = 0.0;           ///< |p_d - p| at the cycle's start [m]
  double axis_error = 0.0;               ///< angle between the tool axis and the desired axis [rad]
  double objective = 0.0;                ///< z at the cycle's start
  Pose tool;  ///< tool frame F_7 at the cycle's start (forward kinematics)
};

/// Pose error e = [e_o; e_p] of `actual` against `desired`: e_o is the rotation vector of
/// R_d R^T (the full augmented frame; the log map, because the cheaper 1/2 sum r_i x r_di
/// vanishes at a half-turn error too and lets an IK converge to a frame turned by pi), e_p =
/// p_d - p.
Vec6 pose_error(const Pose& actual, const Pose& desired);

/// Angle between two tool axes (z columns), robust for small angles.
double axis_angle(const Mat3& a, const Mat3& b);

/// One control cycle at joint state theta (theta(6) = virtual joint) towards sample `desired`.
CycleResult control_cycle(const Controller& c, const Vec7& theta, const PathSample& desired);

}  // namespace arcsym
