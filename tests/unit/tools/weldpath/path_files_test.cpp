// Path files on small files written by the tests: CSV (header, rows, resampling), APT-CL
// (GOTO, units, continuation, comments, ignored statements), and one-line errors naming the line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "aptcl_path.hpp"
#include "csv_path.hpp"
#include "path_files.hpp"
#include "path_interpolation.hpp"
#include "scratch_dir.hpp"

namespace weldpath {
namespace {

std::string write(const std::string& name, const std::string& text) {
  return arcsym::testing::write_scratch_file(name, text);
}

template <class F>
std::string error_of(F f) {
  return arcsym::testing::runtime_error_of(f);
}

TEST(CsvPath, ReadsNormalisesAndRetimesFromRestToRest) {
  const std::string f = write("line.csv",
                              "# a straight seam\n"
                              "t,px,py,pz,qx,qy,qz\n"
                              "0.0, 0.0, 0.6, -0.5, 0, 0, 2\n"
                              "1.0, 0.01, 0.6, -0.5, 0, 0, 2\n"
                              "\n"
                              "2.0, 0.02, 0.6, -0.5, 0, 0, 2\n");
  const auto rows = read_csv_path(f);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_DOUBLE_EQ(rows[1].point.q.z(), 1.0);  // normalised
  Timing timing;
  timing.ramp_s = 0.5;
  const LoadedPath lp = load_path_file(f, 0.01, timing);
  const auto& s = lp.samples;
  ASSERT_EQ(s.size(), 251u);  // 2 s of the file plus one 0.5 s ramp's worth, both ends included
  EXPECT_EQ(s.front().p, rows.front().point.p);
  EXPECT_NEAR(s.back().p.x(), 0.02, 1e-15);
  // At rest at both ends, the file's 10 mm/s in the middle (a straight line stays straight).
  EXPECT_LT((s[1].p - s[0].p).norm() / 0.01, 1e-4);
  EXPECT_LT((s[250].p - s[249].p).norm() / 0.01, 1e-4);
  EXPECT_NEAR((s[126].p - s[125].p).norm() / 0.01, 0.01, 1e-9);
  for (const PathPoint& p : s) EXPECT_NEAR(p.p.y(), 0.6, 1e-15);
}

TEST(CsvPath, RampSZeroKeepsTheFilesTiming) {
  const std::string f =
      write("odd.csv", "t,px,py,pz,qx,qy,qz\n0,0,0,0,0,0,1\n1.1,0.011,0,0,0,0,1\n");
  Timing timing;
  timing.ramp_s = 0.0;
  const auto s = load_path_file(f, 0.5, timing).samples;
  ASSERT_EQ(s.size(), 4u);  // 0, 0.5, 1.0 and the file's last point at 1.1 s
  EXPECT_NEAR(s[1].p.x(), 0.005, 1e-15);
  EXPECT_EQ(s.back().p, arcsym::Vec3(0.011, 0, 0));
}

// 47 mm in 25 ms: the 0.5 s ramps would run it over 1 s, slowed to 5 % throughout.
const char* const kShortCsv =
    "t,px,py,pz,qx,qy,qz\n0,0.1,0.6,-0.59,-1,0,-1\n0.0125,0.1,0.6235,-0.59,-1,0,-1\n"
    "0.025,0.1,0.647,-0.59,-1,0,-1\n";

TEST(CsvPath, AFileShorterThanItsRampsIsRefusedSayingWhatWouldFit) {
  const std::string f = write("short.csv", kShortCsv);
  const std::string e = error_of([&] { load_path_file(f, 0.004, file_timing(0.01, -1.0, false)); });
  EXPECT_NE(e.find("short.csv: the path lasts 0.025 s by its time column, shorter than its ramps"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("a 0.5 s ramp from rest and one to rest take 0.5 s"), std::string::npos) << e;
  EXPECT_NE(e.find("stretch this one to 1 s"), std::string::npos) << e;
  EXPECT_NE(e.find("--ramp-s 0.025 or less"), std::string::npos) << e;
  EXPECT_NE(e.find("--retime to run it slowed down to 1 s"), std::string::npos) << e;
  // Ramps that fit keep the file's timing: exactly as long as the path, and none.
  Timing fits;
  fits.ramp_s = 0.025;
  const LoadedPath lp = load_path_file(f, 0.001, fits);
  EXPECT_NEAR(lp.duration_s, 0.05, 1e-12);
  EXPECT_TRUE(lp.retimed.empty());
  fits.ramp_s = 0.0;
  EXPECT_NEAR(load_path_file(f, 0.001, fits).duration_s, 0.025, 1e-12);
  // Just longer than the path: refused (the bound is the path's duration, not twice it).
  fits.ramp_s = 0.026;
  EXPECT_NE(error_of([&] { load_path_file(f, 0.001, fits); }).find("shorter than its ramps"),
            std::string::npos);
}

TEST(CsvPath, RetimeRunsAShortFileSlowedDownAndSaysSo) {
  const std::string f = write("short.csv", kShortCsv);
  const LoadedPath lp = load_path_file(f, 0.004, file_timing(0.01, -1.0, true));
  EXPECT_NEAR(lp.duration_s, 1.0, 1e-12);
  ASSERT_EQ(lp.samples.size(), 251u);
  EXPECT_EQ(lp.samples.front().p, arcsym::Vec3(0.1, 0.6, -0.59));
  EXPECT_NEAR(lp.samples.back().p.y(), 0.647, 1e-15);
  EXPECT_EQ(lp.retimed,
            "retimed (--retime): the path's 0.025 s run over 1 s, at most 5 % of its speed, so "
            "that its 0.5 s ramps fit");
  EXPECT_NE(lp.description.find("ramps 0.5 s, retimed)"), std::string::npos) << lp.description;
  // The fastest step is the file's 1.88 m/s slowed to 5 %: 94 mm/s, no faster.
  double fastest = 0.0;
  for (std::size_t k = 1; k < lp.samples.size(); ++k)
    fastest = std::max(fastest, (lp.samples[k].p - lp.samples[k - 1].p).norm() / 0.004);
  EXPECT_NEAR(fastest, 0.047 / 0.025 * 0.05, 0.002);
}

TEST(AptPath, APathShorterThanItsRampsAtItsSpeedIsRefusedToo) {
  const std::string f = write("short.apt", "GOTO/100,600,-590,0,0,1\nGOTO/100,603,-590\n");
  const std::string e = error_of([&] { load_path_file(f, 0.004, file_timing(0.01, -1.0, false)); });
  EXPECT_NE(e.find("short.apt: the path lasts 0.3 s at 10 mm/s, shorter than its ramps"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("keep its speed"), std::string::npos) << e;
  const LoadedPath lp = load_path_file(f, 0.004, file_timing(0.01, -1.0, true));
  EXPECT_NEAR(lp.duration_s, 1.0, 1e-12);
  EXPECT_NE(lp.retimed.find("0.3 s run over 1 s"), std::string::npos) << lp.retimed;
}

TEST(CsvPath, KnotsAreNotVelocitySteps) {
  // A quarter circle as 11 exported points, 1 s apart. Linear interpolation between them (what
  // weldpath did before) turns the velocity by 9 degrees at every knot in one cycle; the spline
  // turns it smoothly: the largest change of velocity between two cycles stays small.
  std::string text = "t,px,py,pz,qx,qy,qz\n";
  for (int k = 0; k <= 10; ++k) {
    const double a = 1.5707963267948966 * k / 10;
    text += std::to_string(k) + "," + std::to_string(0.1 * std::cos(a)) + "," +
            std::to_string(0.1 * std::sin(a)) + ",0,0,0,1\n";
  }
  Timing timing;
  timing.ramp_s = 1.0;
  const double dt = 0.004;
  const auto s = load_path_file(write("arc.csv", text), dt, timing).samples;
  double worst = 0.0;
  for (std::size_t k = 2; k < s.size(); ++k)
    worst = std::max(worst, (s[k].p - 2.0 * s[k - 1].p + s[k - 2].p).norm() / (dt * dt));
  // Centripetal 0.1 * (pi/20)^2 = 2.5 mm/s^2 plus the ramps' pi/2 * 15.7 mm/s / 1 s = 25 mm/s^2;
  // a step of 9 degrees at 15.7 mm/s in one cycle would be 0.6 m/s^2.
  EXPECT_LT(worst, 0.04);
}

TEST(AptPath, ReadsGotoInMillimetresAndHonoursUnits) {
  const std::string f = write("seam.apt",
                              "PARTNO/SEAM 1\n"
                              "$$ a comment line\n"
                              "CUTTER/1.2\n"
                              "FEDRAT/600.0\n"
                              "GOTO/100.0, 600.0, -500.0, 0.0, 0.0, 1.0   $$ start\n"
                              "goto/110.0,600.0,-500.0\n"
                              "UNITS/INCHES\n"
                              "GOTO/ 4.0 , 23.0 , $\n"
                              "   -20.0, 0.0, 1.0, 1.0\n"
                              "RAPID\n"
                              "FINI\n");
  const AptPath p = read_aptcl(f);
  ASSERT_EQ(p.points.size(), 3u);
  EXPECT_NEAR(p.points[0].p.x(), 0.1, 1e-15);
  EXPECT_NEAR(p.points[1].p.x(), 0.11, 1e-15);
  EXPECT_EQ(p.points[1].q, p.points[0].q);  // three values: the axis holds
  EXPECT_NEAR(p.points[2].p.x(), 4.0 * 0.0254, 1e-15);
  EXPECT_NEAR(p.points[2].p.z(), -20.0 * 0.0254, 1e-15);
  EXPECT_NEAR(p.points[2].q.y(), std::sqrt(0.5), 1e-15);
  EXPECT_EQ(p.units, "inches");
}

TEST(AptPath, BadFilesNameTheLine) {
  EXPECT_NE(error_of([&] {
              read_aptcl(write("a.apt", "FEDRAT/100\nGOTO/1,2\n"));
            }).find("a.apt:2: GOTO needs"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              read_aptcl(write("b.apt", "GOTO/1,2,3\n"));
            }).find("b.apt:1: GOTO/x,y,z without a tool axis"),
            std::string::npos);
  EXPECT_NE(
      error_of([&] { read_aptcl(write("c.apt", "UNITS/FEET\n")); }).find("c.apt:1: UNITS/FEET"),
      std::string::npos);
  EXPECT_NE(error_of([&] { read_aptcl(write("d.apt", "GOTO/1,2,x,0,0,1\n")); }).find("d.apt:1:"),
            std::string::npos);
  EXPECT_NE(
      error_of([&] { read_aptcl(write("e.apt", "GOTO/1,2,3,0,0,1 $\n")); }).find("ends inside"),
      std::string::npos);
  EXPECT_NE(error_of([&] { read_aptcl(write("f.apt", "$$ nothing\nFINI\n")); }).find("no GOTO"),
            std::string::npos);
}

TEST(PathFiles, AFileThatWouldRunLongerThanAnHourIsRefusedBeforeItIsSampled) {
  // 640 km at 10 mm/s: a file in metres read as millimetres. Sampling it every 4 ms would take
  // 1.6e10 samples (~770 GB); the loader refuses it from its duration alone.
  const Timing t = file_timing(0.01, 0.5, false);
  const std::string apt = write("far.apt",
                                "GOTO/100.0,600.0,-590.0,0,0,1\n"
                                "GOTO/100.0,640.0e6,-590.0\n");
  const std::string e = error_of([&] { load_path_file(apt, 0.004, t); });
  EXPECT_NE(e.find("far.apt: the path would run 6.4e+07 s; one path may run at most 3600 s"),
            std::string::npos)
      << e;
  // A CSV whose time column counts milliseconds as seconds: refused the same way.
  const std::string csv =
      write("slow.csv", "t,px,py,pz,qx,qy,qz\n0,0.1,0.6,-0.5,0,0,1\n4000,0.2,0.6,-0.5,0,0,1\n");
  EXPECT_NE(error_of([&] { load_path_file(csv, 0.004, t); }).find("slow.csv: the path would run"),
            std::string::npos);
  // Just under the bound is sampled (the bound is not off by a unit).
  const std::string edge = write("edge.apt",
                                 "GOTO/0,0,0,0,0,1\n"
                                 "GOTO/35000,0,0\n");
  EXPECT_NEAR(load_path_file(edge, 0.004, t).duration_s, 3500.5, 1e-6);
  EXPECT_NE(error_of([] { check_path_duration(std::nan(""), "x"); }).find("x would run nan s"),
            std::string::npos);
  EXPECT_EQ(error_of([] { check_path_duration(kMaxPathSeconds, "x"); }), "");
}

TEST(Polyline, TimedBySpeedWithRampsFromRestToRest) {
  // 100 mm straight at 10 mm/s with 1 s ramps: 1 s + 10 s = 11 s.
  const std::vector<PathPoint> v = {{arcsym::Vec3(0, 0, 0), arcsym::Vec3::UnitZ()},
                                    {arcsym::Vec3(0.1, 0, 0), arcsym::Vec3::UnitZ()}};
  Timing t;
  t.speed = 0.01;
  t.ramp_s = 1.0;
  const double dt = 0.004;
  const auto knots = knots_from_polyline(v, t);
  const auto s = sample_retimed(SmoothPath(knots), TimeLaw::make(knots.back().tau, t.ramp_s), dt);
  ASSERT_EQ(s.size(), 2751u);  // 11 s / 4 ms + 1
  EXPECT_EQ(s.front().p, v.front().p);
  EXPECT_NEAR(s.back().p.x(), 0.1, 1e-15);
  // At rest at both ends, full speed in the middle, never faster.
  EXPECT_LT((s[1].p - s[0].p).norm() / dt, 1e-4);
  EXPECT_LT((s.back().p - s[s.size() - 2].p).norm() / dt, 1e-4);
  EXPECT_NEAR((s[1376].p - s[1375].p).norm() / dt, 0.01, 1e-9);
  for (std::size_t k = 1; k < s.size(); ++k)
    EXPECT_LE((s[k].p - s[k - 1].p).norm() / dt, 0.01 + 1e-9);
}

TEST(Polyline, AReorientationAtOnePointStillTakesTime) {
  const std::vector<PathPoint> v = {{arcsym::Vec3::Zero(), arcsym::Vec3::UnitZ()},
                                    {arcsym::Vec3::Zero(), arcsym::Vec3::UnitX()}};
  Timing t;
  t.speed = 0.01;
  t.ramp_s = 0.0;
  const auto knots = knots_from_polyline(v, t);
  const auto s = sample_retimed(SmoothPath(knots), TimeLaw::make(knots.back().tau, 0.0), 0.01);
  // pi/2 rad at 0.05 m per rad = 78.5 mm of "travel" at 10 mm/s: 7.85 s.
  EXPECT_EQ(s.size(), 787u);
  EXPECT_NEAR(s.back().q.x(), 1.0, 1e-12);
  // Two axes: the turn is SLERP at a constant rate (half way at half the time).
  EXPECT_NEAR(s[393].q.dot(arcsym::Vec3(1, 0, 1).normalized()), 1.0, 1e-5);
}

TEST(SampledPath, ClosedWhenTheLastSampleRepeatsTheFirst) {
  std::vector<PathPoint> ring;
  for (int k = 0; k <= 100; ++k) {
    const double a = 2 * 3.141592653589793 * k / 100;
    ring.push_back(
        {arcsym::Vec3(0.1 * std::cos(a), 0.6 + 0.1 * std::sin(a), -0.59), arcsym::Vec3::UnitZ()});
  }
  ring.back() = ring.front();
  const auto p = make_sampled_path(ring, 0.04, "ring");
  EXPECT_TRUE(p->closed());
  EXPECT_DOUBLE_EQ(p->duration(), 100 * 0.04);
  EXPECT_EQ(p->sample(4.0).pose.p, ring.front().p);  // one period on: the first sample again
  ring.pop_back();
  EXPECT_FALSE(make_sampled_path(ring, 0.04, "arc")->closed());
}

}  // namespace
}  // namespace weldpath
