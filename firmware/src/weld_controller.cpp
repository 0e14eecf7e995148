#include "arcsym/firmware/weld_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "arcsym/kinematics/robot_model.hpp"

namespace arcsym::firmware {

namespace {

/// The drives' positions in axis order, copied whole: no index to slip past the end.
void copy_positions(const hal::CycleFeedback& fb, std::array<double, 6>& out) {
  static_assert(std::tuple_size_v<decltype(fb.axes)> == std::tuple_size_v<std::array<double, 6>>);
  std::transform(fb.axes.begin(), fb.axes.end(), out.begin(),
                 [](const hal::AxisFeedback& a) { return a.position_rad; });
}

/// A joint vector as the status and the bus hold it, copied whole.
std::array<double, 6> to_array(const Vec6& v) {
  std::array<double, 6> out{};
  std::copy(v.begin(), v.end(), out.begin());
  return out;
}

}  // namespace

std::uint32_t approach_cycles(const WeldctlConfig& cfg, const Vec6& from, const Vec6& to) {
  // Cosine profile over T: peak speed pi/2 times the mean, pi D / (2 T), sized so the peak is
  // the approach speed on the joint that moves furthest; peak acceleration pi^2 D_i / (2 T^2),
  // which on a short move would exceed the joint's limit at that speed, so T is also long enough
  // for every joint's acceleration limit. The supervisor checks the approach's commands as it
  // checks the path's; sampled every cycle, the profile stays below both peaks.
  const Vec6 distance = (to - from).cwiseAbs();
  double duration =
      0.5 * std::numbers::pi * distance.maxCoeff() / std::max(cfg.supervision.approach_speed, 1e-3);
  const double accel_bound =
      (std::numbers::pi *
       (0.5 * distance.array() / cfg.supervision.max_acceleration.array()).sqrt())
          .maxCoeff();
  duration = std::max(duration, accel_bound);
  return static_cast<std::uint32_t>(std::ceil(duration / cfg.controller.dt));
}

WeldController::WeldController(const WeldctlConfig& cfg, WeldPathRing& ring,
                               CommandMailbox& mailbox, WeldLogRing& log)
    : cfg_(cfg),
      core_(make_controller(controller_config(cfg))),
      band_(command_band(cfg.cell.model.limits, cfg.supervision.limit_margin_rad)),
      ring_(ring),
      mailbox_(mailbox),
      log_(log),
      arc_(cfg.power_source, cfg.controller.dt) {
  status_.state = ControllerState::configured;
}

void WeldController::enter(ControllerState s) {
  if (s == status_.state) return;
  log_.push({cycle_, LogKind::state_change, static_cast<std::uint8_t>(status_.state),
             static_cast<std::uint8_t>(s), 0, 0.0});
  status_.state = s;
}

void WeldController::enable(const hal::CycleFeedback& fb) {
  copy_positions(fb, status_.actual);
  std::copy(status_.actual.begin(), status_.actual.end(), motion_.theta.begin());
  motion_.rate.setZero();
  status_.theta = to_array(motion_.theta);  // the first targets the loop publishes
  enter(ControllerState::idle);
}

RunPhase WeldController::run_phase() const {
  if (status_.state != ControllerState::running) return RunPhase::none;
  return phase_ == Phase::approach ? RunPhase::approach : RunPhase::path;
}

void WeldController::end_arc() {
  arc_.stop();
  arc_wanted_ = false;
  have_held_ = false;
}

void WeldController::begin_stop(StopReason r, double value) {
  end_arc();
  status_.last_stop = r;
  log_.push({cycle_, LogKind::stop, static_cast<std::uint8_t>(r), 0xFF, 0, value, run_phase()});
  if (r == StopReason::path_complete)
    log_.push({cycle_, LogKind::path_done, 0, 0, status_.path_index, status_.max_position_error_m});
  enter(ControllerState::stopping);
}

void WeldController::stop_here(StopReason r, double value) {
  // This cycle publishes no new command of the run: the ramp down starts now, from the rate
  // published last. Holding here instead would publish a zero rate for one cycle between the
  // run's rate and the ramp's (an acceleration of rate / dt, beyond the limits at speed).
  begin_stop(r, value);
  controlled_stop_step(band_, cfg_.supervision.stop_deceleration, cfg_.controller.dt, motion_.theta,
                       motion_.rate);
}

void WeldController::enter_fault(StopReason r, std::uint8_t node, std::uint16_t code) {
  end_arc();
  status_.last_stop = r;
  status_.fault_node = node;
  status_.fault_code = code;
  log_.push({cycle_, LogKind::stop, static_cast<std::uint8_t>(r), node, code, 0.0, run_phase()});
  motion_.rate.setZero();
  enter(ControllerState::fault);
}

void WeldController::handle_command(const CommandRequest& c) {
  status_.last_token = c.token;
  const bool ok_start = c.command == Command::start && status_.state == ControllerState::idle;
  const bool ok_stop = c.command == Command::stop && status_.state == ControllerState::running;
  if (ok_start) {
    approach_from_.head<6>() = motion_.theta;
    approach_from_(6) = motion_.virtual_joint;
    approach_to_ = c.start_theta;
    approach_steps_ = approach_cycles(cfg_, motion_.theta, approach_to_.head<6>());
    approach_k_ = 0;
    phase_ = Phase::approach;
    status_.approach_cycles = 0;
    status_.path_cycles = 0;
    status_.path_index = 0;
    status_.path_length = c.path_length;
    status_.max_position_error_m = 0.0;
    status_.last_stop = StopReason::none;
    status_.arc_hold_cycles = 0;
    status_.arcs_established = 0;
    arc_wanted_ = false;
    have_held_ = false;
    log_.push({cycle_, LogKind::path_started, 0, 0, c.path_length, 0.0});
    enter(ControllerState::running);
    // A start outside the band can never be reached: the approach (a straight line in joint
    // space, and the band a box) would run into the band's edge at speed, where only a stop
    // harder than the acceleration limits keeps it inside. Refuse it before anything moves.
    const Vec6 to = approach_to_.head<6>();
    if ((to.array() < band_.lo.array() || to.array() > band_.hi.array()).any())
      begin_stop(StopReason::joint_limit, 0.0);
  } else if (ok_stop) {
    const bool named = c.reason == StopReason::host_lost || c.reason == StopReason::shutdown;
    begin_stop(named ? c.reason : StopReason::operator_stop, 0.0);
  } else if (c.command != Command::none) {
    log_.push({cycle_, LogKind::command_refused, static_cast<std::uint8_t>(c.command),
               static_cast<std::uint8_t>(status_.state), 0, 0.0});
  }
}

void WeldController::step_approach() {
  if (approach_k_ >= approach_steps_) {
    motion_.theta = approach_to_.head<6>();
    motion_.virtual_joint = approach_to_(6);
    motion_.rate.setZero();
    phase_ = Phase::path;
    step_path();
    return;
  }
  ++approach_k_;
  ++status_.approach_cycles;
  const double s = 0.5 - 0.5 * std::cos(std::numbers::pi * approach_k_ / approach_steps_);
  const Vec6 next =
      approach_from_.head<6>() + s * (approach_to_.head<6>() - approach_from_.head<6>());
  // The same joint band, velocity and acceleration checks as the path's commands: a start
  // outside the band, or an approach too fast for the limits, stops here.
  const StopReason why = next.allFinite() ? check_motion(cfg_.supervision, band_, motion_.theta,
                                                         motion_.rate, next, cfg_.controller.dt)
                                          : StopReason::bad_sample;
  if (why != StopReason::none) {
    stop_here(why, 0.0);  // the offending command is never published
    return;
  }
  motion_.rate = (next - motion_.theta) / cfg_.controller.dt;
  motion_.theta = next;
}

void WeldController::step_arc(const hal::ArcFeedback& fb) {
  const ArcState before = arc_.state();
  const bool want = status_.state == ControllerState::running && arc_wanted_;
  arc_step_ = arc_.step(want, wire_feed_, fb);
  status_.arc_state = static_cast<std::uint8_t>(arc_.state());
  status_.arc_current_a = fb.current_a;
  if (arc_step_.changed) {
    if (arc_.state() == ArcState::welding) ++status_.arcs_established;
    log_.push({cycle_, LogKind::arc, static_cast<std::uint8_t>(arc_.state()),
               static_cast<std::uint8_t>(before), status_.path_index, fb.current_a});
  }
  if (arc_step_.failure != StopReason::none && status_.state == ControllerState::running)
    stop_here(arc_step_.failure, fb.current_a);  // the torch is waiting or at weld speed
}

void WeldController::step_path() {
  ++status_.path_cycles;
  RingSample rs;
  if (have_held_) {
    rs = held_;
  } else if (!ring_.pop(rs)) {
    const bool complete = status_.path_length != 0 && status_.path_index >= status_.path_length;
    if (!complete) ++status_.ring_underruns;
    stop_here(complete ? StopReason::path_complete : StopReason::path_underrun, 0.0);
    return;
  }
  // A sample that switches the arc waits for it, at rest (the validator rehearsed the zero
  // rate): the sequence runs from the next cycle on and lets the torch go when it may.
  if (rs.arc != arc_wanted_) {
    arc_wanted_ = rs.arc;
    wire_feed_ = rs.wire_feed_m_min;
    motion_.rate.setZero();
    held_ = rs;
    have_held_ = true;
    return;
  }
  if (have_held_ && !arc_step_.may_travel) {
    ++status_.arc_hold_cycles;
    return;
  }
  have_held_ = false;
  const PathStep step =
      plan_path_step(core_, cfg_.supervision, band_, motion_, rs.sample, cfg_.controller.dt);
  const CycleResult& r = step.core;
  status_.rcond = r.rcond;
  status_.position_error_m = r.position_error;
  status_.axis_error_rad = r.axis_error;
  status_.max_position_error_m = std::max(status_.max_position_error_m, r.position_error);
  if (step.verdict != StopReason::none) {
    stop_here(step.verdict, r.rcond);  // the offending command is never published
    return;
  }
  take_path_step(motion_, step);
  status_.path_index = rs.index + 1;
  if (rs.last) begin_stop(StopReason::path_complete, 0.0);
}

TickOutput WeldController::output(bool quick_stop) const {
  TickOutput o;
  o.targets = to_array(motion_.theta);
  o.quick_stop = quick_stop;
  o.arc = arc_step_.command;
  return o;
}

TickOutput WeldController::tick(const hal::CycleFeedback& fb, const hal::FaultEvent* fault) {
  ++cycle_;
  const ControllerState before = status_.state;
  copy_positions(fb, status_.actual);

  if (before != ControllerState::fault && before != ControllerState::configured) {
    if (fault != nullptr) {
      // A bus error names no drive: its code is the CAN error class (0: the transport failed).
      const StopReason why = fault_stop_reason(*fault);
      enter_fault(why, fault->node,
                  why == StopReason::bus_error ? static_cast<std::uint16_t>(fault->detail)
                                               : fault->emcy_code);
    } else {
      const StopReason why = check_feedback(cfg_.supervision, fb, motion_.theta);
      if (why != StopReason::none) {
        std::uint8_t node = 0;
        for (std::size_t i = 0; i < hal::kAxes; ++i)
          if (fb.axes[i].fault || fb.axes[i].lost) node = cfg_.cell.drives[i].node_id;
        enter_fault(why, node, 0);
      }
    }
  }

  CommandRequest c;
  if (status_.state != ControllerState::fault && mailbox_.take(c)) handle_command(c);
  step_arc(fb.arc);

  switch (status_.state) {
    case ControllerState::running:
      if (phase_ == Phase::approach) {
        step_approach();
      } else {
        step_path();
      }
      break;
    case ControllerState::stopping:
      if (controlled_stop_step(band_, cfg_.supervision.stop_deceleration, cfg_.controller.dt,
                               motion_.theta, motion_.rate)) {
        ring_.clear();
        enter(ControllerState::idle);
      }
      break;
    default:  // boot, configured, idle, fault: hold
      motion_.rate.setZero();
      break;
  }

  status_.theta = to_array(motion_.theta);
  status_.margin = to_array(limit_margins(cfg_.cell.model.limits, motion_.theta));
  status_.virtual_joint = motion_.virtual_joint;
  return output(status_.state == ControllerState::fault && before != ControllerState::fault);
}

}  // namespace arcsym::firmware
