#ifndef MRSLAM_COMMON_SIM_SENSOR_MODELS_H_
#define MRSLAM_COMMON_SIM_SENSOR_MODELS_H_

// The wheelchair's sensors (PAPER.md 5): two wheel encoders, a fibre-optic gyro and a
// SICK LMS200. Each model turns the true motion or pose into what the sensor reports.
// Every model owns a generator seeded from the one passed in, so the draws of one sensor
// do not depend on the others' settings.

#include <random>

#include "common/geometry/pose2d.h"
#include "common/sensor/sensor_data.h"
#include "common/sim/line_world.h"
#include "common/sim/scenario.pb.h"

namespace mrslam::sim {

// Two incremental encoders on the passive wheels. The simulator feeds the true travel of
// each wheel's contact point; a sample turns the tick counts since the previous sample into
// odometry using the NOMINAL radius and wheelbase, as the wheelchair's computer does:
//   rotation = travel * (1 + slip) / r_true,  ticks = floor(rotation * N / 2 pi),
//   d = dticks * 2 pi / N * r_nominal,  v = (d_l + d_r) / 2 / dt,  w = (d_r - d_l) / b_nominal /
//   dt.
// Thread-compatible.
class WheelEncoders {
 public:
  WheelEncoders(const EncoderOptions& options, const RobotOptions& robot, std::mt19937_64& rng);

  // True distance between the encoder wheels: the simulator uses it to split (v, w).
  double true_wheelbase() const { return true_wheelbase_; }

  // Sets the odometry pose the integration continues from (odom frame).
  void ResetPose(const Pose2D& odom_from_robot) { odom_from_robot_ = odom_from_robot; }

  // Adds the true ground travel of the left and right wheel, m.
  void Move(double left_travel, double right_travel);

  // Reads the counters at `stamp` and integrates the odometry pose (odom frame, starting at
  // the origin unless ResetPose). Every reading integrates, delivered or not: a lost message loses
  // no ticks.
  OdometrySample Sample(Time stamp);

  int64_t left_ticks() const { return ticks_[0]; }
  int64_t right_ticks() const { return ticks_[1]; }

 private:
  EncoderOptions options_;
  double nominal_radius_;
  double nominal_wheelbase_;
  double true_radius_[2];
  double true_wheelbase_;
  std::mt19937_64 rng_;
  double travel_since_sample_[2] = {0.0, 0.0};
  double rotation_[2] = {0.0, 0.0};  // accumulated wheel rotation, rad
  int64_t ticks_[2] = {0, 0};
  int64_t ticks_at_sample_[2] = {0, 0};
  bool has_sample_ = false;
  Time last_stamp_;
  Pose2D odom_from_robot_;
  uint64_t seq_ = 0;
};

// Fibre-optic gyro: yaw_rate = true + bias + N(0, noise_sigma^2); the bias walks by
// N(0, bias_walk_sigma^2 dt) between samples. Thread-compatible.
class FibreOpticGyro {
 public:
  FibreOpticGyro(const GyroOptions& options, std::mt19937_64& rng);
  YawRateSample Sample(Time stamp, double true_yaw_rate);
  double bias() const { return bias_; }

 private:
  GyroOptions options_;
  std::mt19937_64 rng_;
  double bias_;
  bool has_sample_ = false;
  Time last_stamp_;
  uint64_t seq_ = 0;
};

// SICK LMS200: beams from angle_min in steps of angle_increment (laser frame), the true
// range plus N(0, range_sigma^2), rounded to range_quantum; no_return_value when nothing is
// within [range_min, range_max). The whole scan is taken at the pose of its stamp (the
// sweep takes ~13 ms per half-degree interlace; ignored). Thread-compatible.
class LaserScanner {
 public:
  LaserScanner(const LaserOptions& options, std::mt19937_64& rng);
  LaserScan Scan(Time stamp, const LineWorld& world, const Pose2D& world_from_robot);
  const Pose2D& robot_from_laser() const { return robot_from_laser_; }

 private:
  LaserOptions options_;
  Pose2D robot_from_laser_;
  std::mt19937_64 rng_;
  uint64_t seq_ = 0;
};

}  // namespace mrslam::sim

#endif  // MRSLAM_COMMON_SIM_SENSOR_MODELS_H_
