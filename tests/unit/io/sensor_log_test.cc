#include "common/io/sensor_log.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "common/io/recording.h"

namespace mrslam {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/sensor_log_test_" + name;
}

// A CARMEN log with ODOM lines at the given stamps and a 3-beam FLASER line every 0.25 s,
// each with an odometry pose that says where the robot was at the scan (x = stamp).
std::string WriteCarmen(const std::string& name, const std::vector<double>& odom_stamps) {
  const std::string path = TempPath(name);
  std::ofstream out(path);
  out << "# test log\n";
  std::vector<std::pair<double, std::string>> lines;
  for (double t : odom_stamps) {
    std::ostringstream l;
    l << "ODOM " << t << " 0 0 0 0 0 " << t << " host " << t;
    lines.push_back({t, l.str()});
  }
  for (double t = 0.1; t < 2.0; t += 0.25) {
    std::ostringstream l;
    l << "FLASER 3 1.0 2.0 3.0 " << t << " 0 0 " << t << " 0 0 " << t << " host " << t;
    lines.push_back({t + 1e-6, l.str()});
  }
  std::sort(lines.begin(), lines.end());
  for (const auto& l : lines) out << l.second << "\n";
  return path;
}

TEST(SensorLogTest, RegularOdomLinesAreTheOdometry) {
  std::vector<double> stamps;
  for (int k = 0; k < 20; ++k) stamps.push_back(0.1 * k);
  SensorLog log;
  std::ostringstream summary;
  ASSERT_TRUE(LoadSensorLog(WriteCarmen("regular.clf", stamps), &log, &summary).ok());
  EXPECT_EQ(log.odometry.size(), 20u);
  EXPECT_EQ(log.scans.size(), 8u);
  ASSERT_EQ(log.scan_odometry.size(), log.scans.size());
  EXPECT_NEAR(log.scan_odometry[1].x, 0.35, 1e-9);
  EXPECT_NE(summary.str().find("odometry: the 20 ODOM lines"), std::string::npos) << summary.str();
}

TEST(SensorLogTest, BunchedOdomStampsGiveWayToTheLaserLinesPoses) {
  // Pairs of ODOM lines a millisecond apart, as intel.clf's logger wrote them.
  std::vector<double> stamps;
  for (int k = 0; k < 10; ++k) {
    stamps.push_back(0.2 * k);
    stamps.push_back(0.2 * k + 0.001);
  }
  const std::string path = WriteCarmen("bunched.clf", stamps);
  SensorLog log;
  std::ostringstream summary;
  ASSERT_TRUE(LoadSensorLog(path, &log, &summary).ok());
  ASSERT_EQ(log.odometry.size(), log.scans.size());
  for (size_t i = 0; i < log.scans.size(); ++i) {
    EXPECT_EQ(log.odometry[i].stamp, log.scans[i].stamp);
    ASSERT_TRUE(log.odometry[i].odom_from_robot.has_value());
    EXPECT_NEAR(log.odometry[i].odom_from_robot->x, log.scans[i].stamp.seconds(), 1e-6);
  }
  EXPECT_NE(summary.str().find("bunched"), std::string::npos) << summary.str();

  // Asked for the ODOM lines (mrslam holds evaluates the encoder stream as logged).
  SensorLogOptions odom_lines;
  odom_lines.carmen_odometry = CarmenOdometry::kOdomLines;
  ASSERT_TRUE(LoadSensorLog(path, odom_lines, &log).ok());
  EXPECT_EQ(log.odometry.size(), 20u);
  EXPECT_TRUE(BunchedStamps(log.odometry));
}

// A log whose ODOM lines were stamped `shift_s` late by another host's clock: the robot
// drives along x at a speed that changes every second to a new pseudo-random value
// (not periodic: a periodic motion would match at a period's shift too), ODOM at 20 Hz,
// FLASER at 5 Hz with the pose at the scan's own stamp, over 40 s.
std::string WriteShiftedCarmen(const std::string& name, double shift_s) {
  const std::string path = TempPath(name);
  std::ofstream out(path);
  std::vector<std::pair<double, std::string>> lines;
  std::mt19937 random(7);
  std::vector<double> x_every_ms(40001, 0.0);
  double speed = 0.5;
  for (size_t k = 1; k < x_every_ms.size(); ++k) {
    if (k % 1000 == 0) speed = 0.2 + 0.8 * static_cast<double>(random()) / random.max();
    x_every_ms[k] = x_every_ms[k - 1] + speed * 0.001;
  }
  auto x_at = [&](double t) { return x_every_ms[static_cast<size_t>(std::lround(t * 1000))]; };
  for (int k = 0; k < 800; ++k) {
    const double t = 0.05 * k;
    std::ostringstream l;
    l.precision(12);
    const double stamp = 100.0 + t + shift_s;
    l << "ODOM " << x_at(t) << " 0 0 0 0 0 " << stamp << " host " << stamp;
    lines.push_back({100.0 + t, l.str()});  // written as it arrived
  }
  for (int k = 0; k < 200; ++k) {
    const double t = 0.01 + 0.2 * k;
    std::ostringstream l;
    l.precision(12);
    const double stamp = 100.0 + t;
    l << "FLASER 3 1.0 2.0 3.0 " << x_at(t) << " 0 0 " << x_at(t) << " 0 0 " << stamp << " host "
      << stamp;
    lines.push_back({stamp, l.str()});
  }
  std::sort(lines.begin(), lines.end());
  for (const auto& l : lines) out << l.second << "\n";
  return path;
}

TEST(SensorLogTest, OdomLinesStampedByAnotherClockAreMovedOntoTheLasers) {
  // 2.5 s: past the reader's reorder window too, so the ODOM stream comes out late.
  const std::string path = WriteShiftedCarmen("shifted.clf", 2.5);
  SensorLog log;
  std::ostringstream summary;
  ASSERT_TRUE(LoadSensorLog(path, &log, &summary).ok());
  ASSERT_EQ(log.odometry.size(), 800u);
  // The first ODOM line, stamped 102.5 s, was taken at 100.0 s by the laser's clock.
  EXPECT_NEAR(log.odometry.front().stamp.seconds(), 100.0, 0.006);
  EXPECT_NE(summary.str().find("odometry clock: the ODOM stamps run 2.50"), std::string::npos)
      << summary.str();
  EXPECT_NE(summary.str().find("ahead of the laser's"), std::string::npos) << summary.str();
  ASSERT_EQ(log.corrections.size(), 1u);
  EXPECT_EQ(CorrectionsText(log), "; as read: ODOM stamps moved -2.500 s onto the laser clock");

  SensorLogOptions as_stamped;
  as_stamped.align_odometry_clock = false;
  std::ostringstream quiet;
  ASSERT_TRUE(LoadSensorLog(path, as_stamped, &log, &quiet).ok());
  EXPECT_NEAR(log.odometry.front().stamp.seconds(), 102.5, 1e-6);
  EXPECT_EQ(quiet.str().find("odometry clock"), std::string::npos) << quiet.str();
}

TEST(SensorLogTest, OdomLinesOnTheLasersClockKeepTheirStamps) {
  SensorLog log;
  std::ostringstream summary;
  ASSERT_TRUE(LoadSensorLog(WriteShiftedCarmen("unshifted.clf", 0.0), &log, &summary).ok());
  EXPECT_NEAR(log.odometry.front().stamp.seconds(), 100.0, 1e-6);
  EXPECT_EQ(summary.str().find("odometry clock"), std::string::npos) << summary.str();
  EXPECT_TRUE(log.corrections.empty());
  EXPECT_EQ(CorrectionsText(log), "");
}

// ROBOTLASER1 lines over a path with turns whose laser_pose was written in a frame that
// drifts from the odometry's (a corrected estimate beside the raw odometry), the laser
// 0.3 m ahead of the robot's centre.
std::string WriteDriftingRobotLaser(const std::string& name) {
  const std::string path = TempPath(name);
  std::ofstream out(path);
  out.precision(12);
  const Pose2D mount(0.3, 0.0, 0.0);
  Pose2D robot;
  for (int k = 0; k < 400; ++k) {
    const Pose2D frame(0.002 * k, 0.001 * k, 0.0005 * k);
    const Pose2D laser = frame * robot * mount;
    const double stamp = 50.0 + 0.2 * k;
    out << "ROBOTLASER1 0 -1.5707963 3.1415926 1.5707963 30.0 0.01 0 3 1.0 2.0 3.0 0 " << laser.x
        << " " << laser.y << " " << laser.theta << " " << robot.x << " " << robot.y << " "
        << robot.theta << " 0 0 0.5 0.5 0 " << stamp << " host " << stamp << "\n";
    robot = robot * Pose2D(0.08, 0.0, 0.12 * std::sin(0.05 * k));
  }
  return path;
}

TEST(SensorLogTest, ALaserMountThatWandersIsReplacedByOneFixedMount) {
  const std::string path = WriteDriftingRobotLaser("drifting.clf");
  SensorLog log;
  std::ostringstream summary;
  ASSERT_TRUE(LoadSensorLog(path, &log, &summary).ok());
  ASSERT_EQ(log.scans.size(), 400u);
  for (const LaserScan& scan : log.scans) {
    EXPECT_NEAR(scan.robot_from_laser.x, 0.3, 0.01);
    EXPECT_NEAR(scan.robot_from_laser.y, 0.0, 0.01);
    EXPECT_NEAR(scan.robot_from_laser.theta, 0.0, 0.01);
  }
  EXPECT_NE(summary.str().find("laser mount: robot_pose^-1 * laser_pose wanders"),
            std::string::npos)
      << summary.str();
  ASSERT_EQ(log.corrections.size(), 1u);
  EXPECT_NE(CorrectionsText(log).find("; as read: one laser mount for every scan (x "),
            std::string::npos)
      << CorrectionsText(log);

  SensorLogOptions as_written;
  as_written.steady_laser_mount = false;
  ASSERT_TRUE(LoadSensorLog(path, as_written, &log).ok());
  EXPECT_GT(std::abs(log.scans.back().robot_from_laser.x - 0.3), 0.1);
}

TEST(SensorLogTest, ALogWithoutOdomLinesHasTheLaserLinesPoses) {
  SensorLog log;
  std::ostringstream summary;
  ASSERT_TRUE(LoadSensorLog(WriteCarmen("no_odom.clf", {}), &log, &summary).ok());
  EXPECT_EQ(log.odometry.size(), log.scans.size());
  EXPECT_NE(summary.str().find("no ODOM lines"), std::string::npos) << summary.str();
}

TEST(SensorLogTest, ARecordingGivesItsOdometryGyroAndScansInStampOrder) {
  const std::string path = TempPath("run.rec");
  {
    std::unique_ptr<RecordingWriter> writer;
    ASSERT_TRUE(RecordingWriter::Open(path, io::RecordingHeader(), &writer).ok());
    // Arrival order is not stamp order: the gyro sample at 0.05 s came last.
    OdometrySample o;
    o.stamp = Time::FromSeconds(0.1);
    o.wheel_speeds = Eigen::Vector2d(0.2, 0.3);
    ASSERT_TRUE(writer->Write(MakeRecordedSample(o)).ok());
    LaserScan scan;
    scan.stamp = Time::FromSeconds(0.1);
    scan.angle_increment = 0.01;
    scan.range_max = 10;
    scan.ranges = {1.0f, 2.0f};
    ASSERT_TRUE(writer->Write(MakeRecordedSample(scan)).ok());
    YawRateSample gyro;
    gyro.stamp = Time::FromSeconds(0.05);
    gyro.yaw_rate = 0.2;
    ASSERT_TRUE(writer->Write(MakeRecordedSample(gyro)).ok());
    ASSERT_TRUE(writer->Close().ok());
  }
  SensorLog log;
  ASSERT_TRUE(LoadSensorLog(path, &log).ok());
  ASSERT_EQ(log.odometry.size(), 1u);
  ASSERT_EQ(log.gyro.size(), 1u);
  ASSERT_EQ(log.scans.size(), 1u);
  EXPECT_TRUE(log.odometry[0].wheel_speeds.has_value());
  EXPECT_TRUE(log.scan_odometry.empty());
  const std::vector<SensorEvent> events = MergeByStamp(log);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].kind, SensorEvent::Kind::kGyro);
  EXPECT_EQ(events[1].kind, SensorEvent::Kind::kOdometry);  // inputs before a scan at a tie
  EXPECT_EQ(events[2].kind, SensorEvent::Kind::kScan);
}

TEST(SensorLogTest, AnUnreadableOrEmptyFileIsAnError) {
  SensorLog log;
  EXPECT_FALSE(LoadSensorLog(TempPath("missing.clf"), &log).ok());
  std::ofstream(TempPath("empty.clf")) << "# nothing\n";
  EXPECT_FALSE(LoadSensorLog(TempPath("empty.clf"), &log).ok());
}

}  // namespace
}  // namespace mrslam
