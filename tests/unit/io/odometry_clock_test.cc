#include "common/io/odometry_clock.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace mrslam {
namespace {

// A robot that speeds up, slows down and turns both ways, as a wheelchair does in a
// corridor: its pose every millisecond for `seconds`, integrated finely.
std::vector<Pose2D> Path(double seconds) {
  // Speed and turn rate change every second to new pseudo-random values: not periodic,
  // or a shift by a period would match as well as the true one.
  constexpr double kDt = 0.001;
  std::mt19937 random(11);
  auto uniform = [&random](double low, double high) {
    return low + (high - low) * static_cast<double>(random()) / random.max();
  };
  std::vector<Pose2D> path;
  double x = 0.0, y = 0.0, heading = 0.0, speed = 0.5, turn_rate = 0.0;
  for (int k = 0; k * kDt <= seconds + 1.0; ++k) {
    if (k % 1000 == 0) {
      speed = uniform(0.1, 0.9);
      turn_rate = uniform(-0.6, 0.6);
    }
    path.emplace_back(x, y, heading);
    x += speed * std::cos(heading) * kDt;
    y += speed * std::sin(heading) * kDt;
    heading += turn_rate * kDt;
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
  // The ODOM stream covers only the first 20 s of 60 s of scans, and the first 8 s of
  // scans carry the poses that the ODOM stream passes 12 s later: a shift of 12 s keeps
  // some 30 windows, each matching exactly. The true shift, 0.3 s, keeps three times as
  // many; the few that match best must not win.
  Streams streams = MakeStreams(0.3);
  streams.odometry.resize(400);
  const std::vector<Pose2D> path = Path(60.0);
  // Moved so that the scans' path has no jump at 8 s (motion is compared, not poses).
  const Pose2D joined = At(path, 8.0) * At(path, 8.0 + 12.0 - 0.3).inverse();
  for (size_t i = 0; i < streams.scan_stamps.size(); ++i) {
    const double t = (streams.scan_stamps[i] - Time::FromSeconds(1000.0)).seconds();
    if (t < 8.0) streams.scan_odometry[i] = joined * At(path, t + 12.0 - 0.3);
  }
  const std::optional<OdometryClockOffset> estimate = Estimate(streams);
  ASSERT_TRUE(estimate.has_value());
  // Not 12 s; the decoy's windows, which match nowhere near 0.3 s, pull it by a few ms.
  EXPECT_NEAR(estimate->offset.seconds(), 0.3, 0.03);
}

}  // namespace
}  // namespace mrslam
