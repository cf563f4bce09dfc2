#include "common/dds/conversions.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mrslam::dds {
namespace {

using ::testing::HasSubstr;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(ConversionsTest, OdometryRoundTripKeepsOnlyTheFieldsThatWereSet) {
  OdometrySample in;
  in.stamp = Time::FromNanoseconds(123456789);
  in.seq = 7;
  in.odom_from_robot = Pose2D(1.0, 2.0, 0.5);
  in.wheel_speeds = Eigen::Vector2d(0.3, 0.4);
  mrslam_WheelOdometry msg;
  ToIdl(in, "chair1", &msg);
  EXPECT_STREQ(msg.robot_id, "chair1");
  EXPECT_FALSE(msg.has_velocity);
  OdometrySample out;
  ASSERT_TRUE(FromIdl(msg, &out).ok());
  EXPECT_EQ(out.stamp, in.stamp);
  EXPECT_EQ(out.seq, 7u);
  EXPECT_FALSE(out.velocity.has_value());
  EXPECT_DOUBLE_EQ(out.odom_from_robot->theta, 0.5);
  EXPECT_DOUBLE_EQ(out.wheel_speeds->y(), 0.4);
}

TEST(ConversionsTest, OdometryWithNothingValidOrNanIsRejected) {
  mrslam_WheelOdometry msg{};
  OdometrySample out;
  EXPECT_THAT(FromIdl(msg, &out).message(), HasSubstr("no field is valid"));
  msg.has_pose = true;
  msg.x = kNan;
  EXPECT_THAT(FromIdl(msg, &out).message(), HasSubstr("pose is not finite"));
}

TEST(ConversionsTest, LaserScanRoundTripAndValidation) {
  LaserScan in;
  in.stamp = Time::FromNanoseconds(5);
  in.angle_min = -kPi / 2;
  in.angle_increment = kPi / 360;
  in.range_max = 81.9f;
  in.ranges = {1.0f, std::numeric_limits<float>::quiet_NaN(), 3.0f};
  in.robot_from_laser = Pose2D(0.04, 0, 0);
  mrslam_LaserScan msg;
  ToIdl(in, "chair1", &msg);
  LaserScan out;
  ASSERT_TRUE(FromIdl(msg, &out).ok()) << "a NaN range is a no-return, not a bad scan";
  ASSERT_EQ(out.ranges.size(), 3u);
  EXPECT_FLOAT_EQ(out.ranges[2], 3.0f);
  EXPECT_TRUE(std::isnan(out.ranges[1]));
  EXPECT_DOUBLE_EQ(out.robot_from_laser.x, 0.04);

  msg.angle_increment = 0;
  EXPECT_THAT(FromIdl(msg, &out).message(), HasSubstr("angle_increment is 0"));
  msg.angle_increment = kNan;
  EXPECT_THAT(FromIdl(msg, &out).message(), HasSubstr("geometry is not finite"));
  msg.angle_increment = 0.01;
  msg.ranges._length = 0;
  EXPECT_THAT(FromIdl(msg, &out).message(), HasSubstr("0 beams"));
}

TEST(ConversionsTest, AClockwiseScanArrivesInBearingOrder) {
  // Another DDS application's driver counting the beams clockwise: the same beams at the
  // same bearings, put counter-clockwise for the algorithms.
  LaserScan in;
  in.angle_min = 1.0;
  in.angle_increment = -0.5;
  in.range_max = 30.0;
  in.ranges = {1.0f, 2.0f, 3.0f};
  mrslam_LaserScan msg;
  ToIdl(in, "chair1", &msg);
  LaserScan out;
  ASSERT_TRUE(FromIdl(msg, &out).ok());
  EXPECT_DOUBLE_EQ(out.angle_min, 0.0);
  EXPECT_DOUBLE_EQ(out.angle_increment, 0.5);
  EXPECT_EQ(out.ranges, (std::vector<float>{3.0f, 2.0f, 1.0f}));
}

TEST(ConversionsTest, LineScanRoundTripAndNanLineRejected) {
  LineScan in;
  in.stamp = Time::FromNanoseconds(99);
  in.scan_seq = 4;
  LineFeature l;
  l.rho = 2.0;
  l.theta = 0.3;
  l.covariance << 1e-4, 1e-6, 1e-6, 1e-5;
  l.first_point = {1, 2};
  l.last_point = {3, 4};
  l.n_points = 40;
  in.lines = {l, l};
  std::vector<mrslam_LineSegment> storage;
  mrslam_LineScan msg;
  ToIdl(in, "chair1", &storage, &msg);
  LineScan out;
  ASSERT_TRUE(FromIdl(msg, &out).ok());
  ASSERT_EQ(out.lines.size(), 2u);
  EXPECT_EQ(out.scan_seq, 4u);
  EXPECT_DOUBLE_EQ(out.lines[1].covariance(1, 0), 1e-6);
  EXPECT_EQ(out.lines[0].n_points, 40u);
  storage[1].rho = kNan;
  EXPECT_THAT(FromIdl(msg, &out).message(), HasSubstr("line 1"));
}

TEST(ConversionsTest, PoseMapAndHealthRoundTrip) {
  PoseEstimate pose;
  pose.map_from_robot = Pose2D(1, 2, 3);
  pose.covariance = Eigen::Matrix3d::Identity() * 0.1;
  pose.covariance(0, 2) = 0.01;
  pose.kind = PoseKind::kUpdated;
  pose.status = EstimatorStatus::kExtrapolating;
  mrslam_PoseEstimate pmsg;
  ToIdl(pose, "chair1", &pmsg);
  PoseEstimate pose_out;
  ASSERT_TRUE(FromIdl(pmsg, &pose_out).ok());
  EXPECT_DOUBLE_EQ(pose_out.covariance(0, 2), 0.01);
  EXPECT_EQ(pose_out.kind, PoseKind::kUpdated);
  EXPECT_EQ(pose_out.status, EstimatorStatus::kExtrapolating);

  LineMap map;
  map.version = 12;
  MapLandmark m;
  m.id = 77;
  m.line = Line2D{3.0, -1.0};
  m.hits = 5;
  map.landmarks = {m};
  std::vector<mrslam_Landmark> lstorage;
  mrslam_LineMap mmsg;
  ToIdl(map, "chair1", &lstorage, &mmsg);
  LineMap map_out;
  ASSERT_TRUE(FromIdl(mmsg, &map_out).ok());
  EXPECT_EQ(map_out.version, 12u);
  EXPECT_EQ(map_out.frame_id, "map");
  ASSERT_EQ(map_out.landmarks.size(), 1u);
  EXPECT_EQ(map_out.landmarks[0].id, 77u);
  EXPECT_EQ(map_out.landmarks[0].hits, 5u);

  HealthReport health;
  health.service = "mrslam-estimator";
  health.state = ServiceState::kDegraded;
  health.message = "odometry silent";
  InputHealth in;
  in.topic = "mrslam/odometry";
  in.deadline_misses = 3;
  health.inputs = {in};
  health.metrics = {{"n_eff", 42.0}};
  HealthStorage hstorage;
  mrslam_Health hmsg;
  ToIdl(health, "chair1", &hstorage, &hmsg);
  EXPECT_STREQ(hmsg.service, "mrslam-estimator");
  HealthReport health_out;
  ASSERT_TRUE(FromIdl(hmsg, &health_out).ok());
  EXPECT_EQ(health_out.state, ServiceState::kDegraded);
  EXPECT_EQ(health_out.message, "odometry silent");
  EXPECT_EQ(health_out.inputs[0].deadline_misses, 3u);
  EXPECT_EQ(health_out.metrics[0].first, "n_eff");
  EXPECT_DOUBLE_EQ(health_out.metrics[0].second, 42.0);
}

TEST(ConversionsTest, LongRobotIdIsTruncatedToTheField) {
  YawRateSample in;
  in.yaw_rate = 0.1;
  mrslam_YawRate msg;
  ToIdl(in, std::string(100, 'x'), &msg);
  EXPECT_EQ(RobotIdOf(msg), std::string(31, 'x'));
}

}  // namespace
}  // namespace mrslam::dds
