#include "program_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "arcsym/firmware/path_validator.hpp"
#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/initial_configuration.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "arcsym/kinematics/path_sample.hpp"
#include "path_interpolation.hpp"

namespace weldpath {

using arcsym::Vec3;
using arcsym::Vec7;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kBlend = 0.04;  // half width of the weave's corner blends [periods]

/// Piecewise-linear weave over one period [0, 1) as knots, and its running integral.
struct Wave {
  std::vector<double> x, y;
  double integral(double phase) const {  // of y from 0 to phase, phase in [0, 1]
    double sum = 0.0;
    for (std::size_t i = 0; i + 1 < x.size(); ++i) {
      if (phase <= x[i]) break;
      if (x[i + 1] <= x[i]) continue;  // a dwell of no length
      const double b = std::min(phase, x[i + 1]);
      const double yb = y[i] + (y[i + 1] - y[i]) * (b - x[i]) / (x[i + 1] - x[i]);
      sum += 0.5 * (y[i] + yb) * (b - x[i]);
    }
    return sum;
  }
  /// Periodic integral: the wave has zero mean, so the integral repeats every period.
  double F(double phase) const { return integral(phase - std::floor(phase)); }
};

Wave wave_of(const Weave& w) {
  if (w.pattern == WeavePattern::triangle) return {{0.0, 0.25, 0.75, 1.0}, {0.0, 1.0, -1.0, 0.0}};
  const double d = w.dwell * w.frequency;  // dwell at each side [periods]
  const double c = 0.5 * (1.0 - 2.0 * d);  // each crossing from side to side [periods]
  return {{0.0, 0.5 * c, 0.5 * c + d, 1.5 * c + d, 1.5 * c + 2.0 * d, 1.0},
          {0.0, 1.0, 1.0, -1.0, -1.0, 0.0}};
}

/// The robot's frame for a part-frame tip and axis (the roll is the virtual joint's, free).
arcsym::Pose base_pose(const arcsym::Pose& placement, const PathPoint& p) {
  arcsym::Pose part;
  part.R = arcsym::frame_about_axis(p.q, Vec3::UnitX());
  part.p = p.p;
  return {placement.R * part.R, placement.R * part.p + placement.p};
}

class Planner {
 public:
  Planner(const WeldProgram& prog, const PlanContext& ctx) : prog_(prog), ctx_(ctx) {
    arcsym::ControllerConfig cfg;
    cfg.model = ctx.model;
    cfg.strategy = arcsym::Strategy::mid;
    cfg.theta_bar = ctx.model.theta_R;
    cfg.allowable_deviation = arcsym::half_ranges(ctx.model.limits);
    cfg.dt = ctx.dt;
    ik_ = arcsym::make_controller(cfg);
    seed_.head<6>() = ctx.home;
    seed_(6) = 0.0;
  }

  ProgramPlan run() {
    for (std::size_t i = 0; i < prog_.seams.size(); ++i) seam(static_cast<int>(i));
    return std::move(plan_);
  }

 private:
  /// IK of a part-frame point from the running seed; throws naming the seam when out of reach.
  Vec7 reach(const PathPoint& p, int seam, const char* where, double s) {
    const arcsym::IkResult r =
        arcsym::solve_initial_configuration(ik_, base_pose(ctx_.placement, p), seed_);
    if (r.position_error > 1e-6 || r.axis_error > 1e-6) {
      char what[160];
      std::snprintf(what, sizeof what, "tip error %.3g m", r.position_error);
      fail(seam, std::string("is out of the robot's reach ") + where, s, what);
    }
    if (const int j = outside_limits(r.theta); j >= 0)
      fail(seam, "needs joint " + std::to_string(j + 1) + " beyond its limits " + where, s);
    seed_ = r.theta;
    return r.theta;
  }

  /// Index of a robot joint outside its limits, or -1.
  int outside_limits(const Vec7& th) const {
    const arcsym::JointLimits& lim = ctx_.model.limits;
    for (int j = 0; j < 6; ++j)
      if (th(j) < lim.min(j) || th(j) > lim.max(j)) return j;
    return -1;
  }

  /// "FILE:LINE: name (type) what at s = .. mm (detail): the fix".
  [[noreturn]] void fail(int seam, const std::string& what, double s,
                         const std::string& detail = "") const {
    const Seam& sm = prog_.seams[static_cast<std::size_t>(seam)];
    char text[400];
    std::snprintf(text, sizeof text,
                  "%s:%d: %s (%s) %s at s = %.1f mm%s%s%s: another placement of the part "
                  "(weldpath place)",
                  prog_.file.c_str(), sm.line, sm.name.c_str(), sm.type.c_str(), what.c_str(),
                  s * 1e3, detail.empty() ? "" : " (", detail.c_str(), detail.empty() ? "" : ")");
    throw std::runtime_error(text);
  }

  /// Runs the controller (mid-joint strategy) over the samples not yet tracked, as weldctl will
  /// track them (the frames completed as the intake's validator completes them; the last sample
  /// planned so far at rest): the seam is out of reach where it cannot follow, with the
  /// validator's tolerances, or a joint leaves its limits. Leaves seed_ at the configuration the
  /// robot ends in.
  void track(int seam) {
    const std::vector<PathPoint>& s = plan_.samples;
    arcsym::PathSample d;
    for (; tracked_ < s.size(); ++tracked_)
      if (arcsym::push_frame(frames_, arcsym::complete_frame(frames_, s[tracked_].p, s[tracked_].q),
                             ctx_.dt, d))
        track_sample(seam, d, tracked_ - 1);
    if (arcsym::finish_frames(frames_, d)) track_sample(seam, d, s.size() - 1);
  }

  /// One completed sample `d` (sample k of the plan, part frame) through the controller from
  /// seed_; fails naming the seam where it cannot be followed or leaves the limits.
  void track_sample(int seam, const arcsym::PathSample& d, std::size_t k) {
    const arcsym::CycleResult r =
        arcsym::control_cycle(ik_, seed_, arcsym::to_base_frame(ctx_.placement, d));
    const double along = along_of(k);
    const arcsym::firmware::ValidatorTolerances tol;
    if (r.status == arcsym::CycleStatus::bad_input || r.position_error > tol.max_position_error ||
        r.axis_error > tol.max_axis_error) {
      char what[160];
      std::snprintf(what, sizeof what, "tip error %.3g m, axis error %.3g rad", r.position_error,
                    r.axis_error);
      fail(seam, "cannot be followed by the robot", along, what);
    }
    if (const int j = outside_limits(r.theta_next); j >= 0)
      fail(seam, "needs joint " + std::to_string(j + 1) + " beyond its limits", along);
    seed_ = r.theta_next;
  }

  /// Where sample k lies along its seam, for messages: the weld's progress, else its ends.
  double along_of(std::size_t k) const {
    for (auto it = plan_.moves.rbegin(); it != plan_.moves.rend(); ++it)
      if (k >= it->first && k <= it->last) {
        const Seam& s = prog_.seams[static_cast<std::size_t>(it->seam)];
        if (it->kind == MoveKind::weld) {
          const double f = it->last > it->first ? static_cast<double>(k - it->first) /
                                                      static_cast<double>(it->last - it->first)
                                                : 0.0;
          return s.arc_start + f * (s.arc_end - s.arc_start);
        }
        return it->kind == MoveKind::retract ? s.arc_end : s.arc_start;
      }
    return 0.0;
  }

  void append(const std::vector<PathPoint>& s, MoveKind kind, int seam) {
    if (s.empty()) return;
    const bool join = !plan_.samples.empty();
    const std::size_t first = join ? plan_.samples.size() - 1 : 0;  // shares the joint sample
    check_path_duration(static_cast<double>(plan_.samples.size() + s.size()) * ctx_.dt,
                        prog_.file + ": the program");
    plan_.samples.insert(plan_.samples.end(), s.begin() + (join ? 1 : 0), s.end());
    plan_.moves.push_back({kind, seam, first, plan_.samples.size() - 1});
  }

  /// A straight move of the tip with a fixed axis, ramped from rest to rest.
  std::vector<PathPoint> line(const Vec3& a, const Vec3& b, const Vec3& q, double speed) {
    const double length = (b - a).norm();
    if (length <= 0.0) return {};
    const TimeLaw law = TimeLaw::make(length / speed, prog_.ramp_s);
    check_path_duration(law.total, "a straight move");
    std::vector<PathPoint> out;
    const auto n = static_cast<std::size_t>(std::ceil(law.total / ctx_.dt - 1e-9));
    for (std::size_t k = 0; k <= n; ++k) {
      const double f = k == n ? 1.0 : law.tau(static_cast<double>(k) * ctx_.dt) / law.nominal;
      out.push_back({a + f * (b - a), q});
    }
    return out;
  }

  /// Joint-space move from a to b (cosine profile), as the tool points it passes.
  std::vector<PathPoint> air(const Vec7& a, const Vec7& b) {
    const double f = prog_.air_fraction;
    double T = 0.5;
    for (int j = 0; j < 6; ++j) {
      const double d = std::abs(b(j) - a(j));
      // Peak rate pi d / 2T and peak acceleration pi^2 d / 2T^2 of the cosine profile.
      T = std::max({T, kPi * d / (2.0 * f * ctx_.max_velocity(j)),
                    std::sqrt(kPi * kPi * d / (2.0 * f * ctx_.max_acceleration(j)))});
    }
    check_path_duration(T, "an air move");
    const auto n = static_cast<std::size_t>(std::ceil(T / ctx_.dt));
    T = static_cast<double>(n) * ctx_.dt;
    std::vector<PathPoint> out;
    const arcsym::Mat3 Rt = ctx_.placement.R.transpose();
    for (std::size_t k = 0; k <= n; ++k) {
      const double u = 0.5 * (1.0 - std::cos(kPi * static_cast<double>(k) * ctx_.dt / T));
      const Vec7 th = a + (k == n ? 1.0 : u) * (b - a);
      const arcsym::Pose tool = arcsym::forward_kinematics(ctx_.model.chain, th);
      out.push_back({Rt * (tool.p - ctx_.placement.p), (Rt * tool.R.col(2)).normalized()});
    }
    return out;
  }

  void seam(int index) {
    const Seam& s = prog_.seams[static_cast<std::size_t>(index)];
    const SeamCurve curve(s.points);
    const double shift = s.stick_out - prog_.nominal_stick_out;
    // The tool point at arc length `at` with the weave's offset `lateral` [m].
    auto tool = [&](double at, double lateral) {
      const SeamFrame f = curve.at(at);
      const TorchAxes ax = torch_axes(f, s.work_angle, s.travel_angle);
      return PathPoint{f.p - shift * ax.q + lateral * ax.weave, ax.q};
    };
    const PathPoint start = tool(s.arc_start, 0.0), end = tool(s.arc_end, 0.0);
    const PathPoint above_start{start.p - s.approach * start.q, start.q};
    const PathPoint above_end{end.p - s.retract * end.q, end.q};

    // The robot reaches the approach point from where it is (home, or the previous seam's end)
    // by an air move between the two configurations; then it tracks the seam.
    const Vec7 from = seed_;
    const Vec7 at_approach = reach(above_start, index, "at the approach", s.arc_start);
    if (index > 0) {
      append(air(from, at_approach), MoveKind::air, index);
      seed_ = from;
      track(index);
    }
    append(line(above_start.p, start.p, start.q, prog_.approach_speed), MoveKind::approach, index);
    // The weld: travel from rest to rest; the weave grows and fades with the travel speed. A weld
    // shorter than one ramp would never reach its speed (the time law slows it down): refused,
    // since the travel speed is a weld parameter (heat input), not a suggestion.
    const double weld_s = (s.arc_end - s.arc_start) / s.speed;
    if (weld_s < prog_.ramp_s * (1.0 - 1e-9)) {  // a ramp as long as the weld fits
      char text[320];
      std::snprintf(text, sizeof text,
                    "%s:%d: %s's weld of %.1f mm at %.3g mm/s lasts %.3g s, shorter than the "
                    "program's ramp_s %.3g s: it would never reach its speed; give ramp_s %.3g "
                    "or less, or a longer weld",
                    prog_.file.c_str(), s.line, s.name.c_str(), (s.arc_end - s.arc_start) * 1e3,
                    s.speed * 1e3, weld_s, prog_.ramp_s, weld_s);
      throw std::runtime_error(text);
    }
    const TimeLaw law = TimeLaw::make(weld_s, prog_.ramp_s);
    check_path_duration(law.total,
                        prog_.file + ":" + std::to_string(s.line) + ": " + s.name + "'s weld");
    std::vector<PathPoint> weld;
    const auto n = static_cast<std::size_t>(std::ceil(law.total / ctx_.dt - 1e-9));
    const double amp = s.weave.pattern == WeavePattern::none ? 0.0 : s.weave.amplitude;
    for (std::size_t k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) * ctx_.dt;
      if (k == n) {
        weld.push_back(end);
        break;
      }
      const double along = s.arc_start + s.speed * law.tau(t);
      weld.push_back(tool(along, amp * law.speed_fraction(t) * weave_shape(s.weave, t)));
    }
    const bool join = !plan_.samples.empty();
    append(weld, MoveKind::weld, index);
    plan_.arc_events.push_back(
        {ArcEventKind::arc_on, join ? plan_.moves.back().first : 0, index, s.wire_feed});
    plan_.arc_events.push_back({ArcEventKind::arc_off, plan_.samples.size() - 1, index});
    append(line(end.p, above_end.p, end.q, prog_.approach_speed), MoveKind::retract, index);
    if (index == 0) seed_ = at_approach;  // the run starts here (weldctl approaches it first)
    track(index);
  }

  const WeldProgram& prog_;
  const PlanContext& ctx_;
  arcsym::Controller ik_;
  Vec7 seed_ = Vec7::Zero();    ///< the robot's configuration as planned so far
  std::size_t tracked_ = 0;     ///< samples the controller has run over
  arcsym::FrameStream frames_;  ///< the samples' frames, completed as the validator does
  ProgramPlan plan_;
};

}  // namespace

const char* to_string(MoveKind k) {
  switch (k) {
    case MoveKind::air:
      return "air move";
    case MoveKind::approach:
      return "approach";
    case MoveKind::weld:
      return "weld";
    case MoveKind::retract:
      return "retract";
  }
  return "?";
}

TorchAxes torch_axes(const SeamFrame& f, double work_angle, double travel_angle) {
  // b: along the base member's surface, across the seam, towards the side the torch is on (away
  // from the other member's wall; left of the travel for a single surface).
  const Vec3 b =
      f.two_surfaces ? (f.n2 - f.n2.dot(f.n1) * f.n1).normalized() : f.n1.cross(f.t).normalized();
  const Vec3 work = std::cos(work_angle) * b + std::sin(work_angle) * f.n1;  // work to torch
  // Push (travel angle > 0): the torch leans back against the travel, the electrode points ahead.
  const Vec3 up = (std::cos(travel_angle) * work - std::sin(travel_angle) * f.t).normalized();
  return {-up, up.cross(f.t).normalized()};
}

double weave_shape(const Weave& w, double t) {
  if (w.pattern == WeavePattern::none || !(w.frequency > 0.0)) return 0.0;
  const double phase = w.frequency * t;
  if (w.pattern == WeavePattern::sine) return std::sin(2.0 * kPi * phase);
  // The box average over +-kBlend of the piecewise-linear wave: its corners become parabolas.
  const Wave v = wave_of(w);
  return (v.F(phase + kBlend) - v.F(phase - kBlend)) / (2.0 * kBlend);
}

ProgramPlan plan_program(const WeldProgram& program, const PlanContext& context) {
  return Planner(program, context).run();
}

std::vector<std::string> describe_plan(const WeldProgram& program, const ProgramPlan& plan,
                                       double dt) {
  std::vector<std::string> out;
  char text[256];
  for (const PlannedMove& m : plan.moves) {
    const Seam& s = program.seams[static_cast<std::size_t>(m.seam)];
    std::snprintf(text, sizeof text, "%7.2f - %7.2f s  %-9s %s (%s)%s",
                  static_cast<double>(m.first) * dt, static_cast<double>(m.last) * dt,
                  to_string(m.kind), s.name.c_str(), s.type.c_str(),
                  m.kind == MoveKind::air ? " from the previous seam" : "");
    out.push_back(text);
    for (const ArcEvent& e : plan.arc_events)
      if (e.seam == m.seam && m.kind == MoveKind::weld) {
        char feed[48] = "";
        if (e.kind == ArcEventKind::arc_on)
          std::snprintf(feed, sizeof feed, ", wire feed %s",
                        e.wire_feed_m_min > 0.0 ? "" : "weldctl's default");
        if (e.kind == ArcEventKind::arc_on && e.wire_feed_m_min > 0.0)
          std::snprintf(feed, sizeof feed, ", wire feed %.3g m/min", e.wire_feed_m_min);
        std::snprintf(text, sizeof text, "%7.2f s            arc %s (sample %zu)%s",
                      static_cast<double>(e.sample) * dt,
                      e.kind == ArcEventKind::arc_on ? "on " : "off", e.sample, feed);
        out.push_back(text);
      }
  }
  return out;
}

}  // namespace weldpath
