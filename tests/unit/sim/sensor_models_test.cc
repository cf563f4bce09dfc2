#include "common/sim/sensor_models.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mrslam::sim {
namespace {

// Mean and standard deviation of a sample set.
struct Spread {
  double mean = 0.0;
  double sd = 0.0;
};
Spread SpreadOf(const std::vector<double>& x) {
  Spread s;
  for (double v : x) s.mean += v;
  s.mean /= x.size();
  for (double v : x) s.sd += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(s.sd / (x.size() - 1));
  return s;
}

// Relative tolerance on an estimated standard deviation from thousands of draws.
constexpr double kSpreadTolerance = 0.05;

class SensorModelsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    WorldProto proto;
    Polyline* room = proto.add_polyline();
    for (double v : {0.0, 0.0, 20.0, 0.0, 20.0, 6.0, 0.0, 6.0}) room->add_xy(v);
    room->set_closed(true);
    ASSERT_TRUE(LineWorld::FromProto(proto, &room_).ok());
  }
  LineWorld room_;
  std::mt19937_64 rng_{2008};
};

TEST_F(SensorModelsTest, LaserHasTheLms200GeometryAndNoReturnValue) {
  LaserOptions options;
  options.set_range_max(8.0);
  LaserScanner laser(options, rng_);
  const Time stamp = Time::FromNanoseconds(123456000);
  const LaserScan scan = laser.Scan(stamp, room_, Pose2D(2, 3, 0));
  EXPECT_EQ(scan.stamp, stamp);
  ASSERT_EQ(scan.ranges.size(), 361u);
  EXPECT_DOUBLE_EQ(scan.angle_min, -kPi / 2);
  EXPECT_DOUBLE_EQ(scan.angle_increment, kPi / 360);
  EXPECT_DOUBLE_EQ(scan.range_max, 8.0);
  // Straight ahead the wall x = 20 is 18 m away, beyond 8 m: no return (81.91).
  EXPECT_FLOAT_EQ(scan.ranges[180], 81.91f);
  // Right (-90 deg) and left (+90 deg): the walls y = 0 and y = 6, both 3 m away.
  EXPECT_NEAR(scan.ranges[0], 3.0, 0.06);
  EXPECT_NEAR(scan.ranges[360], 3.0, 0.06);
}

TEST_F(SensorModelsTest, LaserRangeNoiseHasTheConfiguredSpread) {
  LaserOptions options;
  options.set_range_sigma(0.01);
  options.set_range_quantum(0.0);
  LaserScanner laser(options, rng_);
  const Pose2D pose(5, 2, 0.3);
  std::vector<double> errors;
  for (int k = 0; k < 30; ++k) {
    const LaserScan scan = laser.Scan(Time(), room_, pose);
    for (size_t i = 0; i < scan.ranges.size(); ++i) {
      const double bearing = pose.theta + scan.angle_min + i * scan.angle_increment;
      const auto hit = room_.CastRay(pose.translation(), {std::cos(bearing), std::sin(bearing)},
                                     options.range_max());
      ASSERT_TRUE(hit);
      errors.push_back(scan.ranges[i] - hit->range);
    }
  }
  const Spread spread = SpreadOf(errors);
  EXPECT_NEAR(spread.mean, 0.0, 4.0 * 0.01 / std::sqrt(errors.size()) + 1e-6);
  EXPECT_NEAR(spread.sd, 0.01, kSpreadTolerance * 0.01);
}

TEST_F(SensorModelsTest, LaserRangesAreQuantisedAndSeenFromTheMounting) {
  LaserOptions options;
  options.set_range_sigma(0.0);
  options.set_range_quantum(0.01);
  options.mutable_robot_from_laser()->set_x(0.5);
  LaserScanner laser(options, rng_);
  const LaserScan scan = laser.Scan(Time(), room_, Pose2D(10, 3, 0));
  // Ahead: the wall x = 20 from the laser at x = 10.5.
  EXPECT_FLOAT_EQ(scan.ranges[180], 9.5f);
  EXPECT_DOUBLE_EQ(scan.robot_from_laser.x, 0.5);
  for (float r : scan.ranges) {
    EXPECT_NEAR(r * 100.0, std::round(r * 100.0), 1e-3) << "quantised to 1 cm";
  }
}

TEST_F(SensorModelsTest, EncodersWithoutErrorsMeasureTheTravelToATick) {
  EncoderOptions options;
  options.set_left_radius_error(0);
  options.set_right_radius_error(0);
  options.set_wheelbase_error(0);
  options.set_slip_sigma(0);
  RobotOptions robot;
  WheelEncoders encoders(options, robot, rng_);
  const double tick = 2 * kPi * robot.wheel_radius() / options.ticks_per_revolution();
  encoders.Sample(Time());
  for (int i = 1; i <= 10; ++i) {
    encoders.Move(0.1, 0.1);
    const OdometrySample s = encoders.Sample(Time() + Duration::Milliseconds(100 * i));
    ASSERT_TRUE(s.odom_from_robot && s.velocity && s.wheel_speeds);
    EXPECT_NEAR(s.odom_from_robot->x, 0.1 * i, tick);
    EXPECT_NEAR(s.velocity->x(), 1.0, 2 * tick / 0.1);
    EXPECT_NEAR(s.odom_from_robot->theta, 0.0, 2 * tick / robot.wheelbase());
    // Quantisation: each wheel's travel is a whole number of ticks.
    const double ticks = s.wheel_speeds->x() * 0.1 / tick;
    EXPECT_NEAR(ticks, std::round(ticks), 1e-6);
  }
  EXPECT_EQ(encoders.left_ticks(), static_cast<int64_t>(std::floor(1.0 / tick + 1e-9)));
}

TEST_F(SensorModelsTest, RadiusAndWheelbaseErrorsBiasTheOdometryAsModelled) {
  EncoderOptions options;
  options.set_left_radius_error(0.01);
  options.set_right_radius_error(0);
  options.set_wheelbase_error(0.02);
  options.set_slip_sigma(0);
  RobotOptions robot;
  WheelEncoders straight(options, robot, rng_);
  straight.Move(10.0, 10.0);
  const OdometrySample s = straight.Sample(Time());
  // The bigger left wheel turns less: it reports 10 / 1.01 m, and the odometry turns left.
  const double expected_turn = (10.0 - 10.0 / 1.01) / robot.wheelbase();
  EXPECT_NEAR(s.odom_from_robot->theta, expected_turn, 1e-3);

  options.set_left_radius_error(0);
  WheelEncoders turn(options, robot, rng_);
  // A true quarter turn on the spot: each wheel travels (pi/2) * b_true / 2.
  const double travel = kPi / 2 * turn.true_wheelbase() / 2;
  turn.Move(-travel, travel);
  EXPECT_NEAR(turn.Sample(Time()).odom_from_robot->theta, kPi / 2 * 1.02, 1e-3);
}

TEST_F(SensorModelsTest, SlipSpreadsTheWheelTravelByTheConfiguredSigma) {
  EncoderOptions options;
  options.set_left_radius_error(0);
  options.set_right_radius_error(0);
  options.set_slip_sigma(0.02);
  options.set_ticks_per_revolution(1 << 20);  // quantisation far below the slip
  RobotOptions robot;
  WheelEncoders encoders(options, robot, rng_);
  encoders.Sample(Time());
  std::vector<double> relative;
  for (int i = 1; i <= 5000; ++i) {
    encoders.Move(0.1, 0.1);
    const OdometrySample s = encoders.Sample(Time() + Duration::Milliseconds(100 * i));
    relative.push_back(s.wheel_speeds->x() * 0.1 / 0.1 - 1.0);
  }
  const Spread spread = SpreadOf(relative);
  EXPECT_NEAR(spread.mean, 0.0, 4 * 0.02 / std::sqrt(5000.0));
  EXPECT_NEAR(spread.sd, 0.02, kSpreadTolerance * 0.02);
}

TEST_F(SensorModelsTest, GyroNoiseAndBiasHaveTheConfiguredValues) {
  GyroOptions options;
  options.set_bias(0.003);
  options.set_noise_sigma(0.002);
  options.set_bias_walk_sigma(0);
  FibreOpticGyro gyro(options, rng_);
  std::vector<double> errors;
  for (int i = 0; i < 10000; ++i) {
    const YawRateSample s = gyro.Sample(Time() + Duration::Milliseconds(20 * i), 0.25);
    errors.push_back(s.yaw_rate - 0.25);
  }
  const Spread spread = SpreadOf(errors);
  EXPECT_NEAR(spread.mean, 0.003, 4 * 0.002 / std::sqrt(10000.0));
  EXPECT_NEAR(spread.sd, 0.002, kSpreadTolerance * 0.002);
}

TEST_F(SensorModelsTest, GyroBiasWalksWithVarianceGrowingWithTime) {
  GyroOptions options;
  options.set_bias(0);
  options.set_noise_sigma(0);
  options.set_bias_walk_sigma(1e-4);
  std::vector<double> final_bias;
  constexpr int kGyros = 4000;
  for (int g = 0; g < kGyros; ++g) {
    FibreOpticGyro gyro(options, rng_);
    for (int i = 0; i <= 100; ++i) gyro.Sample(Time() + Duration::Milliseconds(100 * i), 0.0);
    final_bias.push_back(gyro.bias());
  }
  // After 10 s: sd = 1e-4 * sqrt(10).
  const double expected_sd = 1e-4 * std::sqrt(10.0);
  EXPECT_NEAR(SpreadOf(final_bias).sd, expected_sd, 0.05 * expected_sd);
}

}  // namespace
}  // namespace mrslam::sim
