#include "common/estimator/estimator_checkpoint.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace mrslam {
namespace {

using ::testing::HasSubstr;

TEST(EstimatorCheckpointTest, RoundTripsThroughText) {
  EstimatorCheckpoint c;
  c.stamp = Time::FromNanoseconds(1234567890123);
  c.map_from_robot = Pose2D(1.5, -2.25, 0.75);
  c.odom_from_robot = Pose2D(10.0, 3.0, -1.0);
  c.map_version = 42;
  EstimatorCheckpoint back;
  ASSERT_TRUE(DecodeEstimatorCheckpoint(EncodeEstimatorCheckpoint(c), &back).ok());
  EXPECT_EQ(back.stamp, c.stamp);
  EXPECT_DOUBLE_EQ(back.map_from_robot.x, 1.5);
  EXPECT_DOUBLE_EQ(back.map_from_robot.theta, 0.75);
  ASSERT_TRUE(back.odom_from_robot.has_value());
  EXPECT_DOUBLE_EQ(back.odom_from_robot->y, 3.0);
  EXPECT_EQ(back.map_version, 42u);
}

TEST(EstimatorCheckpointTest, RefusesCorruptOrIncompleteText) {
  EstimatorCheckpoint c;
  Status status = DecodeEstimatorCheckpoint("stamp_ns: 12 x_m: [oops", &c);
  EXPECT_FALSE(status.ok());
  status = DecodeEstimatorCheckpoint("stamp_ns: 12 x_m: 1 y_m: 2", &c);
  EXPECT_THAT(status.message(), HasSubstr("lacks"));
  status = DecodeEstimatorCheckpoint("stamp_ns: 12 x_m: nan y_m: 2 theta_rad: 0", &c);
  EXPECT_THAT(status.message(), HasSubstr("not finite"));
}

TEST(EstimatorCheckpointTest, ResumePoseAddsTheOdometryMotionSinceTheCheckpoint) {
  EstimatorCheckpoint c;
  // The map frame is the odometry frame turned by 90 deg and shifted.
  c.map_from_robot = Pose2D(5.0, 1.0, M_PI / 2);
  c.odom_from_robot = Pose2D(0.0, 0.0, 0.0);
  // While the estimator was down the robot drove 2 m straight on and turned 90 deg left.
  const Pose2D resumed = ResumePose(c, Pose2D(2.0, 0.0, M_PI / 2));
  EXPECT_NEAR(resumed.x, 5.0, 1e-12);
  EXPECT_NEAR(resumed.y, 3.0, 1e-12);
  EXPECT_NEAR(resumed.theta, M_PI, 1e-12);
  // No odometry pose on either side: the saved pose as it is.
  EXPECT_NEAR(ResumePose(c, std::nullopt).y, 1.0, 1e-12);
  c.odom_from_robot.reset();
  EXPECT_NEAR(ResumePose(c, Pose2D(2.0, 0.0, 0.0)).x, 5.0, 1e-12);
}

}  // namespace
}  // namespace mrslam
