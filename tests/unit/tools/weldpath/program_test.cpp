// The weld program's parts: the spline and the axis chart under the smooth paths, the torch
// angles as the welding definitions state them, the weave shapes, the saddle's geometry, and a
// program planned from file to samples (moves in order, arc events, no jumps, rest at the ends).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "arcsym/kinematics/angles.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "path_interpolation.hpp"
#include "program_file.hpp"
#include "program_path.hpp"
#include "program_plan.hpp"
#include "robot_pictures.hpp"
#include "scratch_dir.hpp"
#include "seam_geometry.hpp"

namespace weldpath {
namespace {

using arcsym::kDegPerRad;
using arcsym::kRadPerDeg;
using arcsym::Vec3;

std::string write(const std::string& name, const std::string& text) {
  return arcsym::testing::write_scratch_file(name, text);
}

template <class F>
std::string error_of(F f) {
  return arcsym::testing::runtime_error_of(f);
}

TEST(CubicSpline, IsExactOnLinesAndCloseOnSmoothCurves) {
  std::vector<double> x;
  std::vector<std::vector<double>> y;
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.1 * i * i / 20.0;  // uneven knots
    x.push_back(t);
    y.push_back({3.0 * t - 1.0, std::sin(t * 3.0)});
  }
  const CubicSpline s(x, y);
  for (double t = 0.0; t <= 2.0; t += 0.0137) {
    double v[2], d[2];
    s.eval(t, v, d);
    EXPECT_NEAR(v[0], 3.0 * t - 1.0, 1e-12);
    EXPECT_NEAR(d[0], 3.0, 1e-10);
    // The natural ends (zero curvature) cost a little near the last, widest knots; straight
    // lines between the knots would be off by up to 0.04 there.
    EXPECT_NEAR(v[1], std::sin(3.0 * t), t < 1.0 ? 1e-3 : 1e-2);
  }
  // Through the knots.
  double v[2];
  s.eval(x[7], v);
  EXPECT_NEAR(v[1], y[7][1], 1e-15);
}

TEST(AxisChart, RoundTripsAndIsSlerpOnAGreatCircleThroughItsReference) {
  const std::vector<Vec3> axes = {Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const AxisChart c = AxisChart::around(axes);
  double a[2], b[2], m[2];
  c.log(axes[0], a);
  c.log(axes[1], b);
  EXPECT_NEAR((c.exp(a) - axes[0]).norm(), 0.0, 1e-15);
  for (int i = 0; i < 2; ++i) m[i] = 0.25 * a[i] + 0.75 * b[i];
  // Three quarters of the way from x to y: 67.5 degrees.
  EXPECT_NEAR(c.exp(m).dot(Vec3(std::cos(67.5 * kRadPerDeg), std::sin(67.5 * kRadPerDeg), 0)), 1.0,
              1e-14);
}

TEST(TorchAngles, WorkAndTravelAnglesAsWeldersDefineThem) {
  // A T-joint along +x: plate facing up (n1 = z), wall facing the torch (n2 = y).
  SeamFrame f{Vec3::Zero(), Vec3::UnitX(), Vec3::UnitZ(), Vec3::UnitY(), true};
  TorchAxes t = torch_axes(f, 45 * kRadPerDeg, 0.0);
  // 45 degrees: the electrode bisects plate and wall and points into the corner.
  EXPECT_NEAR((t.q - Vec3(0, -1, -1).normalized()).norm(), 0.0, 1e-15);
  // 90 degrees: perpendicular to the plate.
  EXPECT_NEAR((torch_axes(f, 90 * kRadPerDeg, 0.0).q - Vec3(0, 0, -1)).norm(), 0.0, 1e-15);
  // Push by 20 degrees: the electrode points ahead along the travel (+x), 20 degrees off the
  // plane perpendicular to the seam.
  t = torch_axes(f, 45 * kRadPerDeg, 20 * kRadPerDeg);
  EXPECT_NEAR(t.q.x(), std::sin(20 * kRadPerDeg), 1e-15);
  // The weave swings across the seam, perpendicular to the electrode and the travel.
  EXPECT_NEAR(t.weave.dot(t.q), 0.0, 1e-15);
  EXPECT_NEAR(t.weave.dot(f.t), 0.0, 1e-15);
}

TEST(Weave, ShapesReachTheirSidesDwellAndHaveNoVelocityStep) {
  Weave w{WeavePattern::sine, 0.002, 2.0, 0.0};
  EXPECT_NEAR(weave_shape(w, 0.125), 1.0, 1e-15);
  w.pattern = WeavePattern::triangle;
  EXPECT_NEAR(weave_shape(w, 0.0625), 0.5, 1e-12);  // an eighth period: half way out
  w.pattern = WeavePattern::trapezoid;
  w.dwell = 0.1;  // 0.2 of the 0.5 s period at each side
  // The side is held from phase 0.15 to 0.35 (t = 0.075 to 0.175 s), flat once the blends end.
  for (double t = 0.1; t < 0.15; t += 0.01) EXPECT_NEAR(weave_shape(w, t), 1.0, 1e-12);
  w.dwell = 0.0;  // a trapezoid without dwell is a triangle
  EXPECT_NEAR(weave_shape(w, 0.0625), 0.5, 1e-12);
  w.dwell = 0.1;
  for (WeavePattern p : {WeavePattern::sine, WeavePattern::triangle, WeavePattern::trapezoid}) {
    w.pattern = p;
    const double h = 1e-4;
    double worst = 0.0;
    for (double t = 0.0; t < 1.0; t += h)
      worst = std::max(
          worst, std::abs(weave_shape(w, t + h) - 2 * weave_shape(w, t) + weave_shape(w, t - h)) /
                     (h * h));
    // Corners blended over 0.08 of a period: bounded acceleration, where a sharp corner
    // would give ~1/h.
    EXPECT_LT(worst, 1500.0) << static_cast<int>(p);
  }
}

TEST(Saddle, PointsLieOnBothPipesAndTheNormalsAreTheirs) {
  SaddleGeometry g;
  g.axis_angle = 70 * kRadPerDeg;
  g.offset = 0.03;
  g.main_axis_point = Vec3(0.1, 0.2, 0.3);
  for (const SeamPoint& s : saddle_seam(g)) {
    const Vec3 p = s.p - g.main_axis_point;
    EXPECT_NEAR(std::hypot(p.y(), p.z()), g.main_radius, 1e-12);  // on the main pipe
    const Vec3 a(std::cos(g.axis_angle), 0, std::sin(g.axis_angle));
    const Vec3 off = p - Vec3(0, g.offset, 0);
    EXPECT_NEAR((off - off.dot(a) * a).norm(), g.branch_radius, 1e-12);  // on the branch
    EXPECT_NEAR(s.n1.dot(Vec3(0, p.y(), p.z()).normalized()), 1.0, 1e-12);
    EXPECT_NEAR(s.n2.dot(a), 0.0, 1e-12);
  }
  g.offset = 0.15;
  EXPECT_NE(error_of([&] { saddle_seam(g); }).find("narrower"), std::string::npos);
}

const char* kProgram = R"([program]
name = "test"

[[seam]]
type = "pipe-bride"
sweep_deg = 60
speed_mm_s = 10
[seam.weave]
pattern = "triangle"
amplitude_mm = 1
frequency_hz = 1

[[seam]]
type = "fillet"
start_mm = [-30, 470, -590]
end_mm = [30, 470, -590]
wall_normal = [0, -1, 0]
speed_mm_s = 10
arc_start_mm = 10
wire_feed_m_min = 7.5
)";

TEST(Program, PlansMovesInOrderWithArcEventsAndNoJumps) {
  const WeldProgram p = read_program_file(write("ok.toml", kProgram));
  ASSERT_EQ(p.seams.size(), 2u);
  EXPECT_NEAR(p.seams[1].arc_end, 0.06, 1e-12);  // the whole seam unless told
  PlanContext ctx;
  ctx.home << 1.5707963267948966, -1.0471975511965976, 3.141592653589793, 0, 1.0471975511965976, 0;
  const ProgramPlan plan = plan_program(p, ctx);
  const MoveKind want[] = {MoveKind::approach, MoveKind::weld, MoveKind::retract, MoveKind::air,
                           MoveKind::approach, MoveKind::weld, MoveKind::retract};
  ASSERT_EQ(plan.moves.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(plan.moves[i].kind, want[i]) << i;
    if (i > 0) {
      EXPECT_EQ(plan.moves[i].first, plan.moves[i - 1].last) << i;  // back to back
    }
  }
  ASSERT_EQ(plan.arc_events.size(), 4u);
  EXPECT_EQ(plan.arc_events[0].sample, plan.moves[1].first);
  EXPECT_EQ(plan.arc_events[1].sample, plan.moves[1].last);
  EXPECT_EQ(plan.arc_events[3].kind, ArcEventKind::arc_off);
  // As weldctl takes them: each weld's samples, its end point included, at its seam's set point
  // (the first seam names none: weldctl's default).
  const auto arcs = arc_segments(plan);
  ASSERT_EQ(arcs.size(), 2u);
  EXPECT_EQ(arcs[0].first, plan.moves[1].first);
  EXPECT_EQ(arcs[0].end, plan.moves[1].last + 1);
  EXPECT_EQ(arcs[0].wire_feed_m_min, 0.0);
  EXPECT_EQ(arcs[1].first, plan.moves[5].first);
  EXPECT_EQ(arcs[1].end, plan.moves[5].last + 1);
  EXPECT_EQ(arcs[1].wire_feed_m_min, 7.5);
  // The fillet's arc starts 10 mm in, with the torch 45 degrees into the corner.
  const PathPoint& on = plan.samples[plan.arc_events[2].sample];
  EXPECT_NEAR((on.p - Vec3(-0.02, 0.47, -0.59)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((on.q - Vec3(0, 1, -1).normalized()).norm(), 0.0, 1e-9);
  // Continuous: no step beyond 1 mm per 4 ms cycle, at rest where the moves meet.
  for (std::size_t k = 1; k < plan.samples.size(); ++k)
    ASSERT_LT((plan.samples[k].p - plan.samples[k - 1].p).norm(), 1e-3) << k;
  for (const PlannedMove& m : plan.moves)
    EXPECT_LT((plan.samples[m.first + 1].p - plan.samples[m.first].p).norm() / ctx.dt, 1e-3);
}

/// A woven fillet along +x (plate up, wall facing -y) with the given weave and torch angles,
/// planned on the built-in Puma; the weld move's samples.
struct WovenFillet {
  ProgramPlan plan;
  PlannedMove weld;
};
WovenFillet plan_fillet(const std::string& name, const std::string& weave, double work_deg,
                        double travel_deg) {
  const std::string text = std::string(R"([program]
name = "weave"

[[seam]]
type = "fillet"
start_mm = [-30, 470, -590]
end_mm = [30, 470, -590]
base_normal = [0, 0, 1]
wall_normal = [0, -1, 0]
speed_mm_s = 10
bead_width_mm = 8
work_angle_deg = )") + std::to_string(work_deg) +
                           "\ntravel_angle_deg = " + std::to_string(travel_deg) + "\n" + weave;
  PlanContext ctx;
  ctx.home << 1.5707963267948966, -1.0471975511965976, 3.141592653589793, 0, 1.0471975511965976, 0;
  WovenFillet f;
  f.plan = plan_program(read_program_file(write(name, text)), ctx);
  for (const PlannedMove& m : f.plan.moves)
    if (m.kind == MoveKind::weld) f.weld = m;
  return f;
}

/// The tip's offset from the seam line (y = 0.47, z = -0.59 m) at sample k.
Vec3 off_seam(const ProgramPlan& plan, std::size_t k) {
  const Vec3& p = plan.samples[k].p;
  return Vec3(0.0, p.y() - 0.47, p.z() + 0.59);
}

TEST(Program, TheWeaveSwingsAcrossTheSeamAtItsAmplitudeAndFrequency) {
  // A sine of 1.5 mm at 2 Hz: the tip swings 1.5 mm to each side of the seam line, across it
  // (perpendicular to the electrode and the travel), about 2 x 2 times a second through the
  // line. Ignoring the weave, taking its amplitude for its frequency or the other way round fails.
  const WovenFillet f = plan_fillet(
      "sine.toml", "[seam.weave]\npattern = \"sine\"\namplitude_mm = 1.5\nfrequency_hz = 2\n", 60,
      10);
  ASSERT_GT(f.weld.last, f.weld.first);
  double lo = 0.0, hi = 0.0;
  int crossings = 0;
  double prev = 0.0;
  for (std::size_t k = f.weld.first; k <= f.weld.last; ++k) {
    const Vec3 o = off_seam(f.plan, k);
    const Vec3 q = f.plan.samples[k].q;
    const Vec3 w = q.cross(Vec3::UnitX()).normalized();  // across the seam, normal to q
    const double side = o.dot(w);
    EXPECT_LT((o - side * w).norm(), 1e-9) << "sample " << k << ": off the weave direction";
    lo = std::min(lo, side);
    hi = std::max(hi, side);
    if (k > f.weld.first && (side > 0.0) != (prev > 0.0)) ++crossings;
    prev = side;
  }
  EXPECT_NEAR(hi, 1.5e-3, 0.01 * 1.5e-3);
  EXPECT_NEAR(lo, -1.5e-3, 0.01 * 1.5e-3);
  const double seconds = static_cast<double>(f.weld.last - f.weld.first) * 0.004;
  EXPECT_NEAR(crossings, 2.0 * 2.0 * seconds, 2.0) << seconds << " s of weld";
  // Without a weave the tip stays on the seam line.
  const WovenFillet plain = plan_fillet("plain.toml", "", 60, 10);
  for (std::size_t k = plain.weld.first; k <= plain.weld.last; ++k)
    ASSERT_LT(off_seam(plain.plan, k).norm(), 1e-9) << k;
}

TEST(Program, TheTorchHoldsItsWorkAndTravelAnglesAlongTheWeld) {
  // Work angle 60 degrees from the plate across the seam, travel angle 10 degrees push: measured
  // from the planned electrode axis at every sample of the weld, so the two swapped, either
  // ignored, or the push taken as drag fails.
  for (const auto& [work, travel] : {std::pair{60.0, 10.0}, std::pair{50.0, -5.0}}) {
    const WovenFillet f = plan_fillet("angles.toml", "", work, travel);
    ASSERT_GT(f.weld.last, f.weld.first);
    for (std::size_t k = f.weld.first; k <= f.weld.last; ++k) {
      const Vec3 up = -f.plan.samples[k].q;  // from the work towards the torch
      const Vec3 t = Vec3::UnitX(), n1 = Vec3::UnitZ(), b = -Vec3::UnitY();
      const double travel_got = std::asin(-up.dot(t)) * kDegPerRad;
      const Vec3 across = up - up.dot(t) * t;
      const double work_got = std::atan2(across.dot(n1), across.dot(b)) * kDegPerRad;
      ASSERT_NEAR(travel_got, travel, 1e-9) << "sample " << k;
      ASSERT_NEAR(work_got, work, 1e-9) << "sample " << k;
    }
  }
}

TEST(Program, AWeldShorterThanItsRampsIsRefusedNotSlowed) {
  // 20 mm at 50 mm/s is 0.4 s, shorter than a 0.5 s ramp: the time law would hold it below its
  // travel speed throughout. Refused with the seam's line and what fits; a ramp that fits plans.
  const std::string text = R"([program]
name = "short"
ramp_s = 0.5

[[seam]]
type = "fillet"
start_mm = [-10, 470, -590]
end_mm = [10, 470, -590]
wall_normal = [0, -1, 0]
speed_mm_s = 50
)";
  PlanContext ctx;
  ctx.home << 1.5707963267948966, -1.0471975511965976, 3.141592653589793, 0, 1.0471975511965976, 0;
  const std::string why =
      error_of([&] { plan_program(read_program_file(write("short.toml", text)), ctx); });
  EXPECT_NE(why.find("short.toml:5: seam 1's weld of 20.0 mm at 50 mm/s"), std::string::npos)
      << why;
  EXPECT_NE(why.find("lasts 0.4 s, shorter than the program's ramp_s 0.5 s"), std::string::npos)
      << why;
  EXPECT_NE(why.find("give ramp_s 0.4 or less"), std::string::npos) << why;
  std::string fits = text;
  fits.replace(fits.find("ramp_s = 0.5"), 12, "ramp_s = 0.4");
  EXPECT_NO_THROW(plan_program(read_program_file(write("fits.toml", fits)), ctx));
}

TEST(Program, BadInputIsRefusedWithFileLineAndReason) {
  auto refusal = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = kProgram;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return error_of([&] { read_program_file(write(name, text)); });
  };
  EXPECT_NE(refusal("type.toml", "type = \"fillet\"", "type = \"butt\"")
                .find("type.toml:14: seam[1].type must be pipe-bride, saddle, fillet or points"),
            std::string::npos);
  EXPECT_NE(refusal("speed.toml", "speed_mm_s = 10\narc", "speed_mm_s = -10\narc")
                .find("speed.toml:18: seam[1].speed_mm_s must be in [0.1, 200]"),
            std::string::npos);
  EXPECT_NE(
      refusal("angle.toml", "speed_mm_s = 10\narc", "speed_mm_s = 10\nwork_angle_deg = 95\narc")
          .find("angle.toml:19: seam[1].work_angle_deg must be in [1, 90]"),
      std::string::npos);
  EXPECT_NE(refusal("wide.toml", "amplitude_mm = 1", "amplitude_mm = 5")
                .find("wide.toml:8: seam[0].weave: 10 mm from side to side is wider"),
            std::string::npos);
  EXPECT_NE(refusal("key.toml", "sweep_deg = 60", "sweep_deg = 60\ncolour = 1")
                .find("key.toml:7: unknown key seam[0].colour"),
            std::string::npos);
  // The second seam runs over the first: the same circle again.
  EXPECT_NE(refusal("overlap.toml",
                    "type = \"fillet\"\nstart_mm = [-30, 470, -590]\nend_mm = [30, 470, "
                    "-590]\nwall_normal = [0, -1, 0]",
                    "type = \"pipe-bride\"\nsweep_deg = 90")
                .find("overlap.toml:13: seam 2 ('seam 2') welds over seam 1 ('seam 1')"),
            std::string::npos);
  EXPECT_NE(refusal("arc.toml", "arc_start_mm = 10", "arc_start_mm = 70")
                .find("arc.toml:19: seam[1]: the arc must start"),
            std::string::npos);
}

/// Two straight fillets along x at y = 470 mm: the first from x0 to x1, the second from x2 to x3
/// [mm], both at `speed` [mm/s].
std::string two_fillets(double x0, double x1, double x2, double x3, double speed = 200) {
  std::string text = "[program]\n";
  const double xs[2][2] = {{x0, x1}, {x2, x3}};
  for (const auto& x : xs)
    text += "[[seam]]\ntype = \"fillet\"\nstart_mm = [" + std::to_string(x[0]) +
            ", 470, -590]\nend_mm = [" + std::to_string(x[1]) +
            ", 470, -590]\nwall_normal = [0, -1, 0]\nspeed_mm_s = " + std::to_string(speed) + "\n";
  return text;
}

TEST(Program, OverlapsAreMeasuredAlongTheSeamAndLongSeamsStayCheap) {
  // The second fillet runs back over the last 30 mm of the first, then beyond: 30 mm shared
  // (to the 0.5 mm sampling), found wherever the seams sit.
  const std::string shared =
      error_of([] { read_program_file(write("shared.toml", two_fillets(0, 100, 130, 70))); });
  EXPECT_NE(shared.find("shared.toml:8: seam 2 ('seam 2') welds over seam 1 ('seam 1') for 3"),
            std::string::npos)
      << shared;
  // 2 mm apart along the line, end to end: no overlap.
  EXPECT_EQ(error_of([] { read_program_file(write("apart.toml", two_fillets(0, 100, 102, 200))); }),
            "");
  // Two 100 m seams over each other, 200,000 samples each: every sample against every other
  // would be 4e10 distances (many minutes); the check by 0.5 mm cubes is a fraction of a second.
  const std::string full = error_of(
      [] { read_program_file(write("long.toml", two_fillets(-50000, 50000, -50000, 50000))); });
  EXPECT_NE(full.find("welds over seam 1 ('seam 1') for 1000"), std::string::npos) << full;
}

TEST(Program, AProgramThatWouldWeldLongerThanAnHourIsRefusedWithItsLine) {
  // 70 m at 10 mm/s: 7000 s.
  const std::string text =
      "[program]\n[[seam]]\ntype = \"fillet\"\nstart_mm = [0, 470, -590]\n"
      "end_mm = [70000, 470, -590]\nwall_normal = [0, -1, 0]\nspeed_mm_s = 10\n";
  EXPECT_NE(error_of([&] { read_program_file(write("hours.toml", text)); })
                .find("hours.toml:7: seam[0]'s weld at 10 mm/s would run 7000 s; one path may "
                      "run at most 3600 s"),
            std::string::npos);
  // Each of two seams under the hour (100 m at 50 mm/s), together over it.
  EXPECT_NE(error_of([] {
              read_program_file(write("day.toml", two_fillets(0, 100000, 0, -100000, 50)));
            }).find("day.toml: the program's welds together would run 4000 s"),
            std::string::npos);
}

TEST(Program, MalformedTomlIsALineNotAnAbort) {
  // toml++ 3.3.0 asserts on a key that starts with '=' and reaches __builtin_unreachable on some
  // non-ASCII bytes outside strings (found by tests/fuzz/program_file): the program reader goes
  // through the start-up files' guarded parse, so both are refused with their line.
  EXPECT_NE(error_of([] {
              read_program_file(write("key.toml", "[program]\n[=]\n"));
            }).find("key.toml:2:"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              read_program_file(write("byte.toml", "[program]\nname = 1\n\xc2\xa1\n"));
            }).find("byte.toml:3: a non-ASCII character outside a comment or string"),
            std::string::npos);
}

TEST(Program, ASeamOutOfReachIsNamedWithItsLine) {
  std::string text = kProgram;
  text.replace(text.find("start_mm = [-30, 470, -590]"), 27, "start_mm = [-30, 2470, -590]");
  text.replace(text.find("end_mm = [30, 470, -590]"), 24, "end_mm = [30, 2470, -590]");
  const WeldProgram p = read_program_file(write("far.toml", text));
  const std::string e = error_of([&] { plan_program(p, PlanContext{}); });
  EXPECT_NE(e.find("far.toml:13: seam 2 (fillet) is out of the robot's reach"), std::string::npos)
      << e;
}

TEST(RobotPictures, TheStickFigureEndsAtTheToolPoint) {
  const arcsym::RobotModel m = arcsym::puma560_welding_torch();
  arcsym::Vec7 th;
  th << 0.3, -1.0, 2.5, 0.2, 0.9, -0.4, 0.7;
  const auto pts = stick_figure(m, th);
  EXPECT_GE(pts.size(), 5u);
  EXPECT_EQ(pts.front(), Vec3::Zero());
  EXPECT_NEAR((pts.back() - arcsym::forward_kinematics(m.chain, th).p).norm(), 0.0, 1e-12);
}

/// The fillet of the example program (docs/examples/welds/two-seams.toml): 80 mm along x on a
/// plate facing up, against a wall facing -y; the part turned a quarter about z and moved.
struct FilletPart {
  WeldProgram program;
  arcsym::Pose placement;
  FilletPart() {
    Seam s;
    s.type = "fillet";
    s.points = fillet_seam(Vec3(-0.04, 0.47, -0.59), Vec3(0.04, 0.47, -0.59), Vec3::UnitZ(),
                           -Vec3::UnitY());
    program.seams.push_back(s);
    placement.R = arcsym::axis_rotation(Vec3::UnitZ(), 1.5707963267948966);
    placement.p = Vec3(0.3, -0.1, 0.2);
  }
  Vec3 base(const Vec3& p) const { return placement.R * p + placement.p; }
};

TEST(RobotPictures, ThePartIsItsSeamsAndSurfacesThroughThePlacement) {
  const FilletPart f;
  const PartPicture part = part_picture(f.program, f.placement, 0.05, 0.1);
  ASSERT_EQ(part.seams.size(), 1u);
  EXPECT_NEAR((part.seams[0].front() - f.base(Vec3(-0.04, 0.47, -0.59))).norm(), 0.0, 1e-12);
  EXPECT_NEAR((part.seams[0].back() - f.base(Vec3(0.04, 0.47, -0.59))).norm(), 0.0, 1e-12);
  // The plate runs from the seam towards the wall's normal, the wall up the plate's.
  ASSERT_EQ(part.surfaces.size(), 2u);
  const auto& plate = part.surfaces[0];
  const auto& wall = part.surfaces[1];
  ASSERT_EQ(plate[0].size(), plate[1].size());
  EXPECT_NEAR((plate[1].front() - f.base(Vec3(-0.04, 0.42, -0.59))).norm(), 0.0, 1e-12);
  EXPECT_NEAR((wall[1].back() - f.base(Vec3(0.04, 0.47, -0.54))).norm(), 0.0, 1e-12);
  ASSERT_EQ(part.frame.size(), 4u);
  EXPECT_EQ(part.frame[0], f.placement.p);
  EXPECT_NEAR((part.frame[1] - f.base(Vec3(0.1, 0, 0))).norm(), 0.0, 1e-12);
}

/// The data file's blocks (gnuplot's indices: separated by two blank lines).
std::vector<std::string> blocks_of(const std::string& data) {
  std::vector<std::string> out;
  for (std::size_t at = 0; at < data.size();) {
    const std::size_t end = data.find("\n\n\n", at);
    out.push_back(data.substr(at, end == std::string::npos ? std::string::npos : end + 1 - at));
    if (end == std::string::npos) break;
    at = end + 3;
  }
  return out;
}

/// The first index of the plot titled `title` in a script ("... index 53:54 with ... title
/// 'seams'"), or -1.
int index_titled(const std::string& script, const std::string& title) {
  const std::size_t t = script.find("title '" + title + "'");
  if (t == std::string::npos) return -1;
  const std::size_t i = script.rfind(" index ", t);
  return i == std::string::npos ? -1 : std::stoi(script.substr(i + 7));
}

TEST(RobotPictures, TheScriptsDrawTheSeamsFromTheirBlockOfTheData) {
  const FilletPart f;
  std::vector<TrajectoryRow> rows(3);
  for (std::size_t k = 0; k < rows.size(); ++k) rows[k].t = 0.1 * static_cast<double>(k);
  RobotPictureOptions o;
  o.frames = 2;
  o.part = part_picture(f.program, f.placement);
  const RobotPlot plot =
      robot_plot(rows, arcsym::puma560_welding_torch(), "title", "/out", "/out/robot.dat", o);
  const std::vector<std::string> blocks = blocks_of(plot.data);
  const int seams = index_titled(plot.still, "seams");
  ASSERT_GE(seams, 0) << plot.still;
  ASSERT_LT(static_cast<std::size_t>(seams), blocks.size());
  // The seam's start in the base frame, as the data file writes it (6 significant digits).
  const Vec3 start = f.base(Vec3(-0.04, 0.47, -0.59));
  std::ostringstream line;
  line.precision(6);
  line << start.x() << " " << start.y() << " " << start.z() << "\n";
  const std::string& block = blocks[static_cast<std::size_t>(seams)];
  EXPECT_EQ(block.rfind(line.str(), 0), 0u) << block;
  // The whole line and only it (a surface strip starts at the seam too, but has two scans).
  EXPECT_EQ(static_cast<std::size_t>(std::count(block.begin(), block.end(), '\n')),
            o.part.seams[0].size())
      << block;
  // Every panel of robot.png (4 instants x 2 views) and every frame of robot.gif draws it.
  auto count = [](const std::string& s, const std::string& what) {
    int n = 0;
    for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(plot.still, "title 'seams'"), 8);
  EXPECT_EQ(count(plot.animation, "title 'seams'"), 2);
  EXPECT_EQ(count(plot.still, "title 'part (near its seams)'"), 8);
  EXPECT_EQ(count(plot.still, "title 'part frame x, y, z'"), 8);
  EXPECT_EQ(index_titled(plot.animation, "seams"), seams);
  // A path without a part (the pipe-bride, a file) draws none of it.
  const RobotPlot bare =
      robot_plot(rows, arcsym::puma560_welding_torch(), "title", "/out", "/out/robot.dat", {});
  EXPECT_EQ(bare.still.find("seams"), std::string::npos);
  EXPECT_EQ(bare.still.find("part"), std::string::npos);
}

}  // namespace
}  // namespace weldpath
