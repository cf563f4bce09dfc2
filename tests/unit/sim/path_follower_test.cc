#include "common/sim/path_follower.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/sim/simulator.h"

namespace mrslam::sim {
namespace {

constexpr double kDt = 0.01;       // s, control period
constexpr int kMaxSteps = 100000;  // 1000 s: far more than any path here needs
constexpr double kSpeedTolerance = 1e-9;

class PathFollowerTest : public ::testing::Test {
 protected:
  // Drives the follower on the true pose until done; returns the poses.
  std::vector<Pose2D> Drive(PathFollower* follower, Pose2D pose) {
    std::vector<Pose2D> poses = {pose};
    last_ = SpeedCommand{};
    for (int i = 0; i < kMaxSteps && !follower->done(); ++i) {
      const SpeedCommand c = follower->Update(pose, kDt);
      EXPECT_GE(c.v, 0.0) << "a wheelchair following a path does not reverse";
      EXPECT_LE(c.v, options_.max_speed() + kSpeedTolerance);
      EXPECT_LE(std::abs(c.w), options_.max_yaw_rate() + kSpeedTolerance);
      EXPECT_LE(std::abs(c.v - last_.v), options_.max_acceleration() * kDt + kSpeedTolerance);
      EXPECT_LE(std::abs(c.w - last_.w), options_.max_yaw_acceleration() * kDt + kSpeedTolerance);
      last_ = c;
      pose = IntegrateArc(pose, c.v, c.w, kDt);
      poses.push_back(pose);
    }
    EXPECT_TRUE(follower->done());
    return poses;
  }
  RobotOptions options_;
  SpeedCommand last_;
};

TEST_F(PathFollowerTest, FollowsAStraightLineToItsEndWithinTheLimits) {
  PathFollower follower({{0, 0}, {10, 0}}, std::nullopt, options_);
  const std::vector<Pose2D> poses = Drive(&follower, Pose2D(0, 0, 0));
  EXPECT_NEAR(poses.back().x, 10.0, 0.1);
  for (const Pose2D& p : poses) EXPECT_NEAR(p.y, 0.0, 1e-9);
}

TEST_F(PathFollowerTest, TurnsOnTheSpotToTheGoalHeadingAtTheEnd) {
  PathFollower follower({{0, 0}, {5, 0}}, kPi / 2, options_);
  const std::vector<Pose2D> poses = Drive(&follower, Pose2D(0, 0, 0));
  EXPECT_NEAR(poses.back().x, 5.0, 0.1);
  EXPECT_NEAR(AngleDifference(poses.back().theta, kPi / 2), 0.0, 0.01);
}

TEST_F(PathFollowerTest, FollowsAPathThatComesBackAlongItselfInOrder) {
  // Out along y = 0, a loop round (10, 1.5), back along y = 0: the way back passes the
  // way out, and progress must not jump to it.
  std::vector<Eigen::Vector2d> path = {{0, 0}, {10, 0}};
  for (int k = 1; k <= 12; ++k) {
    const double a = -kPi / 2 + k * 2 * kPi / 12;
    path.emplace_back(10 + 1.5 * std::cos(a), 1.5 + 1.5 * std::sin(a));
  }
  path.emplace_back(0, 0);
  PathFollower follower(path, std::nullopt, options_);
  const std::vector<Pose2D> poses = Drive(&follower, Pose2D(0, 0, 0));
  double max_x = 0, max_y = 0;
  for (const Pose2D& p : poses) {
    max_x = std::max(max_x, p.x);
    max_y = std::max(max_y, p.y);
  }
  EXPECT_GT(max_x, 10.5) << "it went round the loop";
  EXPECT_GT(max_y, 2.5);
  EXPECT_NEAR(poses.back().x, 0.0, 0.15) << "and came back to the start";
  EXPECT_NEAR(poses.back().y, 0.0, 0.15);
}

TEST_F(PathFollowerTest, SlowsDownInTurns) {
  // A right angle: the speed in the corner is lower than on the straight.
  PathFollower follower({{0, 0}, {10, 0}, {10, 10}}, std::nullopt, options_);
  Pose2D pose(0, 0, 0);
  double straight_speed = 0, corner_speed = 1e9;
  for (int i = 0; i < kMaxSteps && !follower.done(); ++i) {
    const SpeedCommand c = follower.Update(pose, kDt);
    if (pose.x > 5 && pose.x < 7) straight_speed = std::max(straight_speed, c.v);
    if ((pose.translation() - Eigen::Vector2d(10, 0)).norm() < 0.8) {
      corner_speed = std::min(corner_speed, c.v);
    }
    pose = IntegrateArc(pose, c.v, c.w, kDt);
  }
  EXPECT_NEAR(straight_speed, options_.max_speed(), 1e-6);
  EXPECT_LT(corner_speed, 0.8 * straight_speed);
}

}  // namespace
}  // namespace mrslam::sim
