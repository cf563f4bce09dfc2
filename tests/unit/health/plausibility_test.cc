#include "common/health/plausibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mrslam {
namespace {

OdometrySample Odometry(double t, double x, double theta) {
  OdometrySample s;
  s.stamp = Time::FromSeconds(t);
  s.odom_from_robot = Pose2D(x, 0.0, theta);
  return s;
}

TEST(PlausibilityTest, WheelchairMotionPasses) {
  const PlausibilityLimits limits;
  OdometrySample b = Odometry(10.1, 0.12, 0.1);
  b.velocity = Eigen::Vector2d(1.2, 1.0);
  b.wheel_speeds = Eigen::Vector2d(1.1, 1.3);
  EXPECT_TRUE(CheckOdometry(b, limits).ok());
}

TEST(PlausibilityTest, ForgedSpeedsAreNamed) {
  const PlausibilityLimits limits;
  OdometrySample s = Odometry(1.0, 0.0, 0.0);
  s.velocity = Eigen::Vector2d(50.0, 0.0);
  EXPECT_EQ(CheckOdometry(s, limits).message(), "implausible speed 50 m/s (limit 5)");
  s.velocity = Eigen::Vector2d(0.5, 20.0);
  EXPECT_EQ(CheckOdometry(s, limits).message(),
            "implausible yaw rate 20 rad/s (limit 10)");
  s.velocity = Eigen::Vector2d(std::nan(""), 0.0);
  EXPECT_FALSE(CheckOdometry(s, limits).ok());
  s.velocity.reset();
  s.wheel_speeds = Eigen::Vector2d(0.5, -7.0);
  EXPECT_FALSE(CheckOdometry(s, limits).ok());
}

// Real odometry jumps (intel.clf: 6 m/s between two integrated poses): not refused.
TEST(PlausibilityTest, AJumpOfTheIntegratedPoseIsNotRefused) {
  EXPECT_TRUE(CheckOdometry(Odometry(10.1, 600.0, 3.0), PlausibilityLimits()).ok());
}

TEST(PlausibilityTest, GyroAndLinesOutsideTheBuildingAreNamed) {
  const PlausibilityLimits limits;
  YawRateSample gyro;
  gyro.yaw_rate = 0.5;
  EXPECT_TRUE(CheckYawRate(gyro, limits).ok());
  gyro.yaw_rate = -std::numeric_limits<double>::infinity();
  EXPECT_FALSE(CheckYawRate(gyro, limits).ok());

  LineScan scan;
  LineFeature wall;
  wall.rho = 3.0;
  wall.first_point = Eigen::Vector2d(3.0, -2.0);
  wall.last_point = Eigen::Vector2d(3.0, 2.0);
  scan.lines = {wall};
  EXPECT_TRUE(CheckLines(scan, limits).ok());
  scan.lines[0].rho = 10000.0;
  EXPECT_EQ(CheckLines(scan, limits).message(), "implausible line rho 1e+04 m (limit 100)");
  scan.lines[0].rho = 3.0;
  scan.lines[0].last_point = Eigen::Vector2d(3.0, 500.0);
  EXPECT_FALSE(CheckLines(scan, limits).ok());
}

}  // namespace
}  // namespace mrslam
