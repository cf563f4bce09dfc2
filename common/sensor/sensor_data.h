#ifndef MRSLAM_COMMON_SENSOR_SENSOR_DATA_H_
#define MRSLAM_COMMON_SENSOR_SENSOR_DATA_H_

// Plain sensor data structs shared by the algorithms, the log readers, the simulator and
// the DDS conversions (common/dds/conversions.h). Every sample carries the time its sensor
// sampled it.

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/geometry/pose2d.h"
#include "common/time/time.h"

namespace mrslam {

// One encoder sample. Sources fill what they have: the simulator and a real wheelchair
// give wheel speeds; CARMEN ODOM lines give the integrated pose only (their tv/rv are
// placeholders), from which velocities are derived by differencing.
struct OdometrySample {
  Time stamp;
  uint64_t seq = 0;
  // Linear speeds of the left and right wheel contact points, m/s.
  std::optional<Eigen::Vector2d> wheel_speeds;
  // Body-frame forward speed v (m/s) and yaw rate w (rad/s).
  std::optional<Eigen::Vector2d> velocity;
  // Integrated odometry pose, odom frame.
  std::optional<Pose2D> odom_from_robot;
};

// One yaw-rate gyro sample, rad/s, positive counter-clockwise (robot frame z up).
struct YawRateSample {
  Time stamp;
  uint64_t seq = 0;
  double yaw_rate = 0.0;
};

// One planar laser scan. Beam i has bearing angle_min + i * angle_increment in the laser
// frame (x forward, y left). A range outside [range_min, range_max), or not finite, is a
// no-return.
struct LaserScan {
  Time stamp;  // when the scan was sampled
  uint64_t seq = 0;
  double angle_min = 0.0;        // rad
  double angle_increment = 0.0;  // rad
  double range_min = 0.0;        // m
  double range_max = 0.0;        // m
  std::vector<float> ranges;     // m
  Pose2D robot_from_laser;       // mounting of the laser on the robot
};

// Puts a scan whose beams run clockwise (angle_increment < 0: a laser mounted upside
// down, a driver that counts the other way) into counter-clockwise order, the same beams
// at the same bearings. The filter's view of a scan for the negative information
// (common/slam/laser_view.h) takes increasing bearings only: intel.clf as ROBOTLASER1
// lines with its beams reversed gave 0.100 m against 0.051 m. The CARMEN reader, the
// recordings and the DDS conversion call this on every scan they make.
inline void PutBeamsInBearingOrder(LaserScan* scan) {
  if (!(scan->angle_increment < 0.0) || scan->ranges.empty()) return;  // NaN stays as it is
  scan->angle_min += static_cast<double>(scan->ranges.size() - 1) * scan->angle_increment;
  scan->angle_increment = -scan->angle_increment;
  std::reverse(scan->ranges.begin(), scan->ranges.end());
}

// A line segment extracted from a scan, in the laser frame.
struct LineFeature {
  double rho = 0.0;    // m, >= 0
  double theta = 0.0;  // rad, (-pi, pi]
  // Covariance of (rho, theta): [rr, rt; rt, tt] in m^2, m rad, rad^2.
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
  Eigen::Vector2d first_point = Eigen::Vector2d::Zero();  // end points, m, laser frame
  Eigen::Vector2d last_point = Eigen::Vector2d::Zero();
  uint32_t n_points = 0;
};

// All lines of one scan; stamped with the scan's stamp.
struct LineScan {
  Time stamp;
  uint64_t seq = 0;
  uint64_t scan_seq = 0;
  Pose2D robot_from_laser;
  std::vector<LineFeature> lines;
};

// Data time published by replay and simulation so that a consumer's periodic work
// follows data time when no sensor speaks.
struct ClockTick {
  Time stamp;
  uint64_t seq = 0;
  double rate = 1.0;  // replay speed: data seconds per real second (0: as fast as possible)
};

}  // namespace mrslam

#endif  // MRSLAM_COMMON_SENSOR_SENSOR_DATA_H_
