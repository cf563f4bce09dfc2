#include "common/io/carmen_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "common/io/carmen_reader.h"

namespace mrslam {
namespace {

namespace fs = std::filesystem;

// Poses are written with 6 decimals, ranges with 3.
constexpr double kPoseTolerance = 5e-7;
constexpr double kRangeTolerance = 5e-4;

class CarmenWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (fs::temp_directory_path() /
             ("mrslam_carmen_writer_test_" + std::to_string(::getpid()) + ".clf"))
                .string();
  }
  void TearDown() override { fs::remove(path_); }

  static LaserScan MakeScan(Time stamp, size_t n, double angle_min, double increment) {
    LaserScan scan;
    scan.stamp = stamp;
    scan.angle_min = angle_min;
    scan.angle_increment = increment;
    scan.range_min = 0.05;
    scan.range_max = 30.0;
    for (size_t i = 0; i < n; ++i) scan.ranges.push_back(static_cast<float>(1.0 + 0.01 * i));
    scan.ranges[n / 2] = 81.91f;  // no return
    return scan;
  }
  static OdometrySample MakeOdometry(Time stamp, const Pose2D& pose) {
    OdometrySample s;
    s.stamp = stamp;
    s.odom_from_robot = pose;
    s.velocity = Eigen::Vector2d(0.5, -0.1);
    return s;
  }
  std::string path_;
};

TEST_F(CarmenWriterTest, FormatsStampsExactlyToTheMicrosecond) {
  EXPECT_EQ(FormatCarmenStamp(Time::FromNanoseconds(1082399386623221000LL)), "1082399386.623221");
  EXPECT_EQ(FormatCarmenStamp(Time::FromNanoseconds(0)), "0.000000");
  EXPECT_EQ(FormatCarmenStamp(Time::FromNanoseconds(1999999)), "0.002000");  // rounds
  EXPECT_EQ(FormatCarmenStamp(Time::FromNanoseconds(-1500000)), "-0.001500");
}

TEST_F(CarmenWriterTest, ChoosesFlaserOnlyForItsImpliedGeometry) {
  LaserScan scan = MakeScan(Time(), 361, -kPi / 2, kPi / 360);
  EXPECT_TRUE(FitsFlaser(scan));
  scan.robot_from_laser = Pose2D(0.3, 0, 0);
  EXPECT_FALSE(FitsFlaser(scan)) << "FLASER cannot carry a mounting";
  EXPECT_FALSE(FitsFlaser(MakeScan(Time(), 181, -kPi / 2, kPi / 360)));
  std::ostringstream out;
  CarmenWriterOptions options;
  options.laser_message = CarmenWriterOptions::LaserMessage::kFlaser;
  CarmenWriter writer(&out, options);
  EXPECT_FALSE(writer.WriteScan(scan, Pose2D()).ok());
}

TEST_F(CarmenWriterTest, ReaderParsesBackOdometryAndFlaserLines) {
  std::vector<OdometrySample> odometry;
  for (int i = 0; i < 5; ++i) {
    odometry.push_back(MakeOdometry(Time::FromNanoseconds(1000000000LL + i * 100000000LL),
                                    Pose2D(0.1 * i, 0.02 * i, 0.05 * i)));
  }
  // A scan halfway between the second and third odometry samples.
  const LaserScan scan = MakeScan(Time::FromNanoseconds(1150000000LL), 361, -kPi / 2, kPi / 360);
  CarmenWriteSummary summary;
  ASSERT_TRUE(WriteCarmenLog(path_, odometry, {scan}, {"test log"}, {}, &summary).ok());
  EXPECT_EQ(summary.odometry_lines, 5u);
  EXPECT_EQ(summary.laser_lines, 1u);

  CarmenLog log;
  Status status = ReadCarmenLog(path_, CarmenReadOptions(), &log);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_TRUE(log.problems.empty()) << log.problems.front().detail;
  ASSERT_EQ(log.odometry.size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(log.odometry[i].stamp, odometry[i].stamp) << "stamps survive exactly";
    EXPECT_NEAR(log.odometry[i].odom_from_robot->x, odometry[i].odom_from_robot->x, kPoseTolerance);
    EXPECT_NEAR(log.odometry[i].odom_from_robot->theta, odometry[i].odom_from_robot->theta,
                kPoseTolerance);
  }
  ASSERT_EQ(log.scans.size(), 1u);
  const LaserScan& read = log.scans[0];
  EXPECT_EQ(read.stamp, scan.stamp);
  ASSERT_EQ(read.ranges.size(), 361u);
  EXPECT_NEAR(read.angle_min, -kPi / 2, 1e-12);
  EXPECT_NEAR(read.angle_increment, kPi / 360, 1e-12);
  for (size_t i = 0; i < 361; ++i) EXPECT_NEAR(read.ranges[i], scan.ranges[i], kRangeTolerance);
  EXPECT_GE(read.ranges[180], read.range_max) << "the no-return stays a no-return";
  // The scan's odometry pose is interpolated between its neighbours.
  EXPECT_NEAR(log.scan_odometry[0].x, 0.15, kPoseTolerance);
  EXPECT_NEAR(log.scan_odometry[0].theta, 0.075, kPoseTolerance);
}

TEST_F(CarmenWriterTest, ReaderParsesBackRobotLaserWithGeometryAndMounting) {
  LaserScan scan = MakeScan(Time::FromNanoseconds(2000000), 181, -kPi / 2, kPi / 180);
  scan.robot_from_laser = Pose2D(0.3, -0.05, 0.0);
  const std::vector<OdometrySample> odometry = {MakeOdometry(Time(), Pose2D(1, 2, 0.5))};
  ASSERT_TRUE(WriteCarmenLog(path_, odometry, {scan}, {}, {}, nullptr).ok());
  CarmenLog log;
  ASSERT_TRUE(ReadCarmenLog(path_, CarmenReadOptions(), &log).ok());
  EXPECT_TRUE(log.problems.empty());
  ASSERT_EQ(log.scans.size(), 1u);
  const LaserScan& read = log.scans[0];
  EXPECT_NEAR(read.angle_min, scan.angle_min, 1e-9);
  EXPECT_NEAR(read.angle_increment, scan.angle_increment, 1e-9);
  EXPECT_DOUBLE_EQ(read.range_max, 30.0);
  EXPECT_NEAR(read.robot_from_laser.x, 0.3, 1e-5);
  EXPECT_NEAR(read.robot_from_laser.y, -0.05, 1e-5);
  EXPECT_NEAR(log.scan_odometry[0].x, 1.0, kPoseTolerance);
}

TEST_F(CarmenWriterTest, OdometryPoseAtInterpolatesAndHoldsTheLastPose) {
  std::vector<OdometrySample> odometry = {
      MakeOdometry(Time::FromNanoseconds(100), Pose2D(0, 0, 3.0)),
      MakeOdometry(Time::FromNanoseconds(200), Pose2D(1, 2, -3.0)),
  };
  EXPECT_FALSE(OdometryPoseAt(odometry, Time::FromNanoseconds(50)));
  const Pose2D mid = *OdometryPoseAt(odometry, Time::FromNanoseconds(150));
  EXPECT_NEAR(mid.x, 0.5, 1e-12);
  EXPECT_NEAR(mid.y, 1.0, 1e-12);
  // Heading along the shorter arc, through pi, not through 0.
  EXPECT_NEAR(std::abs(mid.theta), kPi, 1e-9);
  EXPECT_NEAR(OdometryPoseAt(odometry, Time::FromNanoseconds(900))->x, 1.0, 1e-12);
  EXPECT_NEAR(OdometryPoseAt(odometry, Time::FromNanoseconds(200))->y, 2.0, 1e-12);
}

}  // namespace
}  // namespace mrslam
