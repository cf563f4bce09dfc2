#include "common/sim/sensor_models.h"

#include <cmath>

namespace mrslam::sim {

WheelEncoders::WheelEncoders(const EncoderOptions& options, const RobotOptions& robot,
                             std::mt19937_64& rng)
    : options_(options),
      nominal_radius_(robot.wheel_radius()),
      nominal_wheelbase_(robot.wheelbase()),
      true_radius_{robot.wheel_radius() * (1.0 + options.left_radius_error()),
                   robot.wheel_radius() * (1.0 + options.right_radius_error())},
      true_wheelbase_(robot.wheelbase() * (1.0 + options.wheelbase_error())),
      rng_(rng()) {}

void WheelEncoders::Move(double left_travel, double right_travel) {
  travel_since_sample_[0] += left_travel;
  travel_since_sample_[1] += right_travel;
}

OdometrySample WheelEncoders::Sample(Time stamp) {
  std::normal_distribution<double> slip(0.0, options_.slip_sigma());
  const double ticks_per_rad = options_.ticks_per_revolution() / (2.0 * kPi);
  double distance[2];
  for (int side = 0; side < 2; ++side) {
    const double factor = options_.slip_sigma() > 0.0 ? 1.0 + slip(rng_) : 1.0;
    rotation_[side] += travel_since_sample_[side] * factor / true_radius_[side];
    travel_since_sample_[side] = 0.0;
    ticks_[side] = static_cast<int64_t>(std::floor(rotation_[side] * ticks_per_rad));
    const int64_t delta = ticks_[side] - ticks_at_sample_[side];
    ticks_at_sample_[side] = ticks_[side];
    distance[side] = static_cast<double>(delta) / ticks_per_rad * nominal_radius_;
  }
  const double d = 0.5 * (distance[0] + distance[1]);
  const double dtheta = (distance[1] - distance[0]) / nominal_wheelbase_;
  // Midpoint integration of the odometry pose, as a wheelchair's computer would do it.
  const double heading = odom_from_robot_.theta + 0.5 * dtheta;
  odom_from_robot_ =
      Pose2D(odom_from_robot_.x + d * std::cos(heading), odom_from_robot_.y + d * std::sin(heading),
             odom_from_robot_.theta + dtheta);
  OdometrySample sample;
  sample.stamp = stamp;
  sample.seq = seq_++;
  sample.odom_from_robot = odom_from_robot_;
  if (has_sample_) {
    const double dt = SecondsBetween(last_stamp_, stamp);
    if (dt > 0.0) {
      sample.wheel_speeds = Eigen::Vector2d(distance[0] / dt, distance[1] / dt);
      sample.velocity = Eigen::Vector2d(d / dt, dtheta / dt);
    }
  }
  has_sample_ = true;
  last_stamp_ = stamp;
  return sample;
}

FibreOpticGyro::FibreOpticGyro(const GyroOptions& options, std::mt19937_64& rng)
    : options_(options), rng_(rng()), bias_(options.bias()) {}

YawRateSample FibreOpticGyro::Sample(Time stamp, double true_yaw_rate) {
  if (has_sample_ && options_.bias_walk_sigma() > 0.0) {
    const double dt = SecondsBetween(last_stamp_, stamp);
    std::normal_distribution<double> walk(0.0, options_.bias_walk_sigma() * std::sqrt(dt));
    bias_ += walk(rng_);
  }
  double noise = 0.0;
  if (options_.noise_sigma() > 0.0) {
    std::normal_distribution<double> white(0.0, options_.noise_sigma());
    noise = white(rng_);
  }
  has_sample_ = true;
  last_stamp_ = stamp;
  YawRateSample sample;
  sample.stamp = stamp;
  sample.seq = seq_++;
  sample.yaw_rate = true_yaw_rate + bias_ + noise;
  return sample;
}

LaserScanner::LaserScanner(const LaserOptions& options, std::mt19937_64& rng)
    : options_(options),
      robot_from_laser_(options.robot_from_laser().x(), options.robot_from_laser().y(),
                        options.robot_from_laser().theta()),
      rng_(rng()) {}

LaserScan LaserScanner::Scan(Time stamp, const LineWorld& world, const Pose2D& world_from_robot) {
  LaserScan scan;
  scan.stamp = stamp;
  scan.seq = seq_++;
  scan.angle_min = options_.angle_min_deg() * kPi / 180.0;
  scan.angle_increment = options_.angle_increment_deg() * kPi / 180.0;
  scan.range_min = options_.range_min();
  scan.range_max = options_.range_max();
  scan.robot_from_laser = robot_from_laser_;
  const Pose2D world_from_laser = world_from_robot * robot_from_laser_;
  const Eigen::Vector2d origin = world_from_laser.translation();
  std::normal_distribution<double> noise(0.0, options_.range_sigma());
  const double quantum = options_.range_quantum();
  scan.ranges.reserve(options_.num_beams());
  for (int i = 0; i < options_.num_beams(); ++i) {
    const double bearing = world_from_laser.theta + scan.angle_min + i * scan.angle_increment;
    const Eigen::Vector2d direction(std::cos(bearing), std::sin(bearing));
    // Draw noise for every beam, hit or not, so a change of the world does not shift the
    // noise of the other beams.
    const double e = options_.range_sigma() > 0.0 ? noise(rng_) : 0.0;
    const std::optional<RayHit> hit = world.CastRay(origin, direction, options_.range_max());
    double range = options_.no_return_value();
    if (hit) {
      double measured = hit->range + e;
      if (quantum > 0.0) measured = std::round(measured / quantum) * quantum;
      if (measured >= options_.range_min() && measured < options_.range_max()) range = measured;
    }
    scan.ranges.push_back(static_cast<float>(range));
  }
  return scan;
}

}  // namespace mrslam::sim
