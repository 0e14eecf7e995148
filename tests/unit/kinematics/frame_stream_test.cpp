// FrameStream: five-DOF samples completed into frames and twists one at a time. Each frame has
// the sample's tip and axis, its x axis carried over from the frame before (not reset, so a
// twist between frames has no spurious roll), each twist carries a frame into the next one in
// dt, and the last frame arrives and stays.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "arcsym/kinematics/path_sample.hpp"

namespace arcsym {
namespace {

struct Point {
  Vec3 p, q;
};

std::vector<Point> arc(int n) {
  std::vector<Point> pts;
  for (int k = 0; k < n; ++k) {
    const double a = 0.05 * k;
    pts.push_back({Vec3(0.3 * std::cos(a), 0.3 * std::sin(a), 0.1 + 0.01 * k),
                   Vec3(std::sin(a) * 0.3, 0.2, -1.0).normalized()});
  }
  return pts;
}

TEST(FrameStream, EachSampleIsEmittedOnceWithTheTwistToItsSuccessor) {
  const std::vector<Point> pts = arc(20);
  const double dt = 0.004;
  FrameStream s;
  s.x_hint = Vec3(1.0, 0.1, 0.0).normalized();
  std::vector<PathSample> out;
  std::vector<Pose> frames;
  for (const Point& pt : pts) {
    const Pose f = complete_frame(s, pt.p, pt.q);
    EXPECT_TRUE(f.p.isApprox(pt.p));
    EXPECT_NEAR((f.R.col(2) - pt.q).norm(), 0.0, 1e-15);
    EXPECT_NEAR((f.R.transpose() * f.R - Mat3::Identity()).norm(), 0.0, 1e-14);
    EXPECT_EQ(s.x_hint, f.R.col(0));  // the next frame starts from this one's x axis
    frames.push_back(f);
    PathSample d;
    if (push_frame(s, f, dt, d)) out.push_back(d);
  }
  EXPECT_EQ(out.size(), pts.size() - 1);
  PathSample last;
  ASSERT_TRUE(finish_frames(s, last));
  EXPECT_FALSE(s.has_pending);
  out.push_back(last);
  ASSERT_EQ(out.size(), pts.size());
  for (std::size_t k = 0; k + 1 < out.size(); ++k) {
    EXPECT_EQ(out[k].pose.p, frames[k].p) << k;
    EXPECT_EQ(out[k].pose.R, frames[k].R) << k;
    // The twist carries frame k into frame k + 1 in dt.
    const Mat3 Rn = rotation_from_vector(out[k].twist.head<3>() * dt) * out[k].pose.R;
    EXPECT_NEAR((Rn - frames[k + 1].R).norm(), 0.0, 1e-12) << k;
    EXPECT_NEAR((out[k].pose.p + out[k].twist.tail<3>() * dt - frames[k + 1].p).norm(), 0.0, 1e-15)
        << k;
    // Carried over, the x axis turns only as far as the axis does: the roll about q in a step
    // is of second order in the step's angle (a frame completed afresh would roll with the
    // path's azimuth, 0.05 rad a step here).
    const double step = out[k].twist.head<3>().norm() * dt;
    EXPECT_LT(std::abs(out[k].twist.head<3>().dot(frames[k].R.col(2))) * dt, step * step) << k;
  }
  EXPECT_EQ(out.back().twist, Twist::Zero());  // the last sample arrives and stays
  EXPECT_EQ(out.back().pose.R, frames.back().R);
}

TEST(FrameStream, NothingPendingNothingFinished) {
  FrameStream s;
  PathSample d;
  EXPECT_FALSE(finish_frames(s, d));
  const Pose f = complete_frame(s, Vec3::Zero(), Vec3::UnitZ());
  EXPECT_FALSE(push_frame(s, f, 0.004, d));  // the first frame waits for its successor
  EXPECT_TRUE(finish_frames(s, d));
  EXPECT_FALSE(finish_frames(s, d));
}

}  // namespace
}  // namespace arcsym
