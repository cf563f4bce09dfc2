#include "common/io/odometry_clock.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mrslam {
namespace {

// A robot that speeds up, slows down and turns back and forth, as a wheelchair does in
// a corridor: its pose every millisecond for `seconds`, integrated finely.
std::vector<Pose2D> Path(double seconds) {
  constexpr double kDt = 0.001;
  std::vector<Pose2D> path;
  double x = 0.0, y = 0.0;
  for (int k = 0; k * kDt <= seconds + 1.0; ++k) {
    const double t = k * kDt;
    const double heading = 0.8 * std::sin(0.3 * t);
    path.emplace_back(x, y, heading);
    const double speed = 0.5 + 0.4 * std::sin(0.7 * t);
    x += speed * std::cos(heading) * kDt;
    y += speed * std::sin(heading) * kDt;
  }
  return path;
}

Pose2D At(const std::vector<Pose2D>& path, double t) {
  return path[static_cast<size_t>(std::lround(t * 1000.0))];
}

struct Streams {
  std::vector<OdometrySample> odometry;
  std::vector<Time> scan_stamps;
  std::vector<Pose2D> scan_odometry;
};

// ODOM at 20 Hz (stamped `odometry_shift_s` late by its own clock) and scans at 5 Hz for
// `seconds`, each scan with the pose at its own stamp as seen from `scan_frame`.
Streams MakeStreams(double odometry_shift_s, double seconds = 60.0, Pose2D scan_frame = Pose2D()) {
  Streams streams;
  const std::vector<Pose2D> path = Path(seconds);
  const Time start = Time::FromSeconds(1000.0);
  for (double t = 0.0; t < seconds; t += 0.05) {
    OdometrySample sample;
    sample.stamp = start + Duration::Seconds(t + odometry_shift_s);
    sample.odom_from_robot = At(path, t);
    streams.odometry.push_back(sample);
  }
  for (double t = 0.013; t < seconds; t += 0.2) {
    streams.scan_stamps.push_back(start + Duration::Seconds(t));
    streams.scan_odometry.push_back(scan_frame * At(path, t));
  }
  return streams;
}

std::optional<OdometryClockOffset> Estimate(const Streams& s) {
  return EstimateOdometryClockOffset(s.odometry, s.scan_stamps, s.scan_odometry);
}

TEST(OdometryClockTest, FindsTheShiftOfAnOdometryStreamStampedByAnotherClock) {
  for (double shift : {0.4, -1.2, 2.5}) {
    const std::optional<OdometryClockOffset> estimate = Estimate(MakeStreams(shift));
    ASSERT_TRUE(estimate.has_value()) << shift;
    EXPECT_NEAR(estimate->offset.seconds(), shift, 0.006) << shift;
    EXPECT_TRUE(IsClockShift(*estimate)) << shift;
    EXPECT_LT(estimate->mismatch_at_offset_m * 10.0, estimate->mismatch_at_zero_m) << shift;
    EXPECT_GT(estimate->windows, 200u);
  }
}

TEST(OdometryClockTest, StreamsOnOneClockNeedNoShift) {
  const std::optional<OdometryClockOffset> estimate = Estimate(MakeStreams(0.0));
  ASSERT_TRUE(estimate.has_value());
  EXPECT_LT(std::abs(estimate->offset.seconds()), 0.006);
  EXPECT_FALSE(IsClockShift(*estimate));
}

TEST(OdometryClockTest, TheLaserLinesMayWriteTheirPosesInAnotherOdometryFrame) {
  // Motion is compared, not poses: a log whose first pose was reset keeps its shift.
  const std::optional<OdometryClockOffset> estimate =
      Estimate(MakeStreams(0.7, 60.0, Pose2D(12.0, -3.0, 2.0)));
  ASSERT_TRUE(estimate.has_value());
  EXPECT_NEAR(estimate->offset.seconds(), 0.7, 0.006);
  EXPECT_TRUE(IsClockShift(*estimate));
}

TEST(OdometryClockTest, ARobotThatNeverMovesTellsNothing) {
  Streams streams = MakeStreams(0.5);
  for (OdometrySample& sample : streams.odometry) sample.odom_from_robot = Pose2D(1, 2, 0.3);
  for (Pose2D& pose : streams.scan_odometry) pose = Pose2D(1, 2, 0.3);
  EXPECT_FALSE(Estimate(streams).has_value());
}

TEST(OdometryClockTest, TooLittleToCompareTellsNothing) {
  EXPECT_FALSE(Estimate(MakeStreams(0.5, 3.0)).has_value());  // 15 scans
  Streams no_poses = MakeStreams(0.5);
  for (OdometrySample& sample : no_poses.odometry) sample.odom_from_robot.reset();
  EXPECT_FALSE(Estimate(no_poses).has_value());
  Streams unpaired = MakeStreams(0.5);
  unpaired.scan_odometry.pop_back();
  EXPECT_FALSE(Estimate(unpaired).has_value());
}

TEST(OdometryClockTest, AShiftThatSlidesMostScansOffTheOdometryDoesNotWin) {
  // The ODOM stream covers only the first 20 s of 60 s of scans; the shift found must
  // be the true one, not one that keeps a handful of windows that happen to match.
  Streams streams = MakeStreams(0.3);
  streams.odometry.resize(400);
  const std::optional<OdometryClockOffset> estimate = Estimate(streams);
  ASSERT_TRUE(estimate.has_value());
  EXPECT_NEAR(estimate->offset.seconds(), 0.3, 0.006);
}

}  // namespace
}  // namespace mrslam
