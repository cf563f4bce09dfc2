#include "common/io/laser_mount.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace mrslam {
namespace {

// A wheelchair's odometry over 600 scans: forward at 0.4 m/s with turns both ways.
std::vector<Pose2D> OdometryPath() {
  std::vector<Pose2D> path;
  Pose2D pose;
  for (int k = 0; k < 600; ++k) {
    path.push_back(pose);
    const double turn = 0.12 * std::sin(0.05 * k) + 0.05 * std::sin(0.31 * k);
    pose = pose * Pose2D(0.08, 0.0, turn);
  }
  return path;
}

// The mounts as a ROBOTLASER1 log implies them when its laser poses were written in a
// frame that drifts from the odometry's (a corrected estimate): laser_pose = C_k * O_k *
// M, read back as O_k^-1 * laser_pose. The frame turns slowly and jumps twice (loops
// closed by the estimate that wrote it).
std::vector<Pose2D> WanderingMounts(const std::vector<Pose2D>& odometry, const Pose2D& mount) {
  std::vector<Pose2D> mounts;
  for (size_t k = 0; k < odometry.size(); ++k) {
    const double drift = 0.0005 * k + (k > 200 ? 0.3 : 0.0) + (k > 450 ? -0.5 : 0.0);
    const Pose2D frame(0.002 * k + (k > 200 ? 1.5 : 0.0), -0.001 * k, drift);
    mounts.push_back(odometry[k].inverse() * frame * odometry[k] * mount);
  }
  return mounts;
}

TEST(LaserMountTest, AFixedMountIsLeftAlone) {
  const std::vector<Pose2D> odometry = OdometryPath();
  const std::vector<Pose2D> mounts(odometry.size(), Pose2D(0.25, 0.0, kPi));
  const LaserMountCheck check = CheckLaserMount(mounts, odometry);
  EXPECT_FALSE(check.fixed.has_value());
  EXPECT_NEAR(check.median.x, 0.25, 1e-12);
  EXPECT_NEAR(std::abs(check.median.theta), kPi, 1e-12);
  EXPECT_LT(check.spread_m, 1e-12);
}

TEST(LaserMountTest, AMountWrittenFromAnotherEstimateIsFoundFromTheMotion) {
  const std::vector<Pose2D> odometry = OdometryPath();
  for (const Pose2D& truth : {Pose2D(0.3, 0.05, 0.1), Pose2D(-0.2, 0.1, kPi), Pose2D()}) {
    const LaserMountCheck check = CheckLaserMount(WanderingMounts(odometry, truth), odometry);
    ASSERT_TRUE(check.fixed.has_value());
    EXPECT_GT(check.spread_m, 1.0);  // the lines' own "mounts" are metres off
    EXPECT_NEAR(check.fixed->x, truth.x, 0.01);
    EXPECT_NEAR(check.fixed->y, truth.y, 0.01);
    EXPECT_NEAR(AngleDifference(check.fixed->theta, truth.theta), 0.0, 0.01);
    EXPECT_NE(check.how.find("motion"), std::string::npos) << check.how;
  }
}

TEST(LaserMountTest, AJitteringMountIsFixedNearItsTrueValue) {
  // The laser's pose sampled a little apart from the robot's: a few cm of jitter.
  const std::vector<Pose2D> odometry = OdometryPath();
  std::mt19937 random(3);
  std::normal_distribution<double> jitter(0.0, 0.03);
  std::vector<Pose2D> mounts;
  for (size_t k = 0; k < odometry.size(); ++k) {
    mounts.push_back(Pose2D(0.2 + jitter(random), jitter(random), 0.5 * jitter(random)));
  }
  const LaserMountCheck check = CheckLaserMount(mounts, odometry);
  ASSERT_TRUE(check.fixed.has_value());
  EXPECT_NEAR(check.fixed->x, 0.2, 0.02);
  EXPECT_NEAR(check.fixed->y, 0.0, 0.02);
  EXPECT_NEAR(check.fixed->theta, 0.0, 0.02);
  EXPECT_NE(check.how.find("jitter"), std::string::npos) << check.how;
}

TEST(LaserMountTest, WithoutTurnsTheMotionCannotTellAndAFarMedianIsNoMount) {
  // Straight ahead: the mount's offset is not seen in the motion; the median of lines
  // metres off is not a place for a laser either, so the robot's centre is taken.
  std::vector<Pose2D> odometry;
  for (int k = 0; k < 300; ++k) odometry.emplace_back(0.1 * k, 0.0, 0.0);
  std::vector<Pose2D> mounts;
  for (int k = 0; k < 300; ++k) mounts.emplace_back(3.0 + 0.02 * k, 0.0, 0.0);
  const LaserMountCheck check = CheckLaserMount(mounts, odometry);
  ASSERT_TRUE(check.fixed.has_value());
  EXPECT_NEAR(check.fixed->x, 0.0, 1e-12);
  EXPECT_NE(check.how.find("robot's centre"), std::string::npos) << check.how;

  // Close by, the median is taken.
  for (int k = 0; k < 300; ++k) mounts[k].x = 0.2 + 0.001 * k;
  const LaserMountCheck near = CheckLaserMount(mounts, odometry);
  ASSERT_TRUE(near.fixed.has_value());
  EXPECT_NEAR(near.fixed->x, near.median.x, 1e-12);
  EXPECT_NE(near.how.find("median"), std::string::npos) << near.how;
}

TEST(LaserMountTest, NoScansOrUnpairedPosesChangeNothing) {
  EXPECT_FALSE(CheckLaserMount({}, {}).fixed.has_value());
  EXPECT_FALSE(CheckLaserMount({Pose2D(1, 0, 0), Pose2D(2, 0, 0)}, {Pose2D()}).fixed.has_value());
}

}  // namespace
}  // namespace mrslam
