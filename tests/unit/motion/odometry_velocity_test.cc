#include "common/motion/odometry_velocity.h"

#include <gtest/gtest.h>

#include "common/geometry/angle.h"
#include "common/motion/arc_motion.h"

namespace mrslam {
namespace {

constexpr double kTolerance = 1e-9;

class OdometryVelocityTest : public ::testing::Test {
 protected:
  static OdometrySample PoseSample(double t, const Pose2D& pose) {
    OdometrySample s;
    s.stamp = Time::FromNanoseconds(static_cast<int64_t>(std::llround(t * 1e9)));
    s.odom_from_robot = pose;
    return s;
  }
  OdometryVelocityOptions options_;
};

TEST_F(OdometryVelocityTest, PoseIncrementsOnAnArcGiveTheExactVelocity) {
  OdometryVelocity velocity(options_, 0.5);
  const Pose2D start(2.0, 1.0, 0.4);
  Status why;
  EXPECT_FALSE(velocity.Add(PoseSample(10.0, start), &why).has_value());
  EXPECT_FALSE(why.ok());  // first pose: nothing to difference
  const std::optional<VelocitySample> out =
      velocity.Add(PoseSample(10.1, IntegrateArc(start, 0.9, -0.7, 0.1)), &why);
  ASSERT_TRUE(out.has_value()) << why.message();
  EXPECT_NEAR(out->v_w.x(), 0.9, kTolerance);
  EXPECT_NEAR(out->v_w.y(), -0.7, kTolerance);
  EXPECT_FALSE(out->yaw_from_gyro);
  // Midpoint stamp by default.
  EXPECT_EQ(out->stamp, Time::FromNanoseconds(10050000000));
}

TEST_F(OdometryVelocityTest, EndStampWhenAsked) {
  options_.set_increment_stamp(OdometryVelocityOptions::END);
  OdometryVelocity velocity(options_, 0.5);
  velocity.Add(PoseSample(1.0, Pose2D()));
  const std::optional<VelocitySample> out = velocity.Add(PoseSample(1.2, Pose2D(0.1, 0.0, 0.0)));
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->stamp, Time::FromNanoseconds(1200000000));
  EXPECT_NEAR(out->v_w.x(), 0.5, kTolerance);
}

TEST_F(OdometryVelocityTest, StartStampWhenAsked) {
  options_.set_increment_stamp(OdometryVelocityOptions::START);
  OdometryVelocity velocity(options_, 0.5);
  velocity.Add(PoseSample(1.0, Pose2D()));
  const std::optional<VelocitySample> out = velocity.Add(PoseSample(1.2, Pose2D(0.1, 0.0, 0.0)));
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->stamp, Time::FromNanoseconds(1000000000));
  EXPECT_NEAR(out->v_w.x(), 0.5, kTolerance);
}

TEST_F(OdometryVelocityTest, GyroYawRateReplacesTheEncoderYawRate) {
  OdometryVelocity velocity(options_, 0.5);
  velocity.Add(PoseSample(1.0, Pose2D()));
  YawRateSample gyro;
  gyro.stamp = Time::FromNanoseconds(1050000000);
  gyro.yaw_rate = 0.3;
  velocity.AddGyro(gyro);
  // The robot drove an arc of 0.1 m turning 0.03 rad; the encoders' heading says 0.005 rad
  // (slip), the gyro says 0.3 rad/s: the gyro gives both the yaw rate and the arc shape.
  const Pose2D arc = ArcIncrement(0.1, 0.03);
  const std::optional<VelocitySample> out =
      velocity.Add(PoseSample(1.1, Pose2D(arc.x, arc.y, 0.005)));
  ASSERT_TRUE(out.has_value());
  EXPECT_TRUE(out->yaw_from_gyro);
  EXPECT_NEAR(out->v_w.y(), 0.3, kTolerance);
  EXPECT_NEAR(out->v_w.x(), 1.0, kTolerance);
}

TEST_F(OdometryVelocityTest, OldGyroSamplesAreNotUsed) {
  OdometryVelocity velocity(options_, 0.5);
  YawRateSample gyro;
  gyro.stamp = Time::FromNanoseconds(0);
  gyro.yaw_rate = 5.0;
  velocity.AddGyro(gyro);
  velocity.Add(PoseSample(1.0, Pose2D()));
  const std::optional<VelocitySample> out = velocity.Add(PoseSample(1.1, Pose2D(0.1, 0, 0.02)));
  ASSERT_TRUE(out.has_value());
  EXPECT_FALSE(out->yaw_from_gyro);
  EXPECT_NEAR(out->v_w.y(), 0.2, kTolerance);
}

TEST_F(OdometryVelocityTest, WheelSpeedsArePreferredToPoses) {
  OdometryVelocity velocity(options_, 0.5);
  OdometrySample s = PoseSample(1.0, Pose2D(5.0, 5.0, 1.0));
  s.wheel_speeds = Eigen::Vector2d(0.4, 0.6);
  const std::optional<VelocitySample> out = velocity.Add(s);
  ASSERT_TRUE(out.has_value());
  EXPECT_NEAR(out->v_w.x(), 0.5, kTolerance);
  EXPECT_NEAR(out->v_w.y(), 0.4, kTolerance);
  EXPECT_EQ(out->stamp, s.stamp);
}

TEST_F(OdometryVelocityTest, GapsAndStaleSamplesGiveNoVelocityAndSayWhy) {
  OdometryVelocity velocity(options_, 0.5);
  velocity.Add(PoseSample(1.0, Pose2D()));
  Status why;
  EXPECT_FALSE(velocity.Add(PoseSample(5.0, Pose2D(1.0, 0, 0)), &why).has_value());
  EXPECT_NE(why.message().find("gap"), std::string::npos) << why.message();
  // After the gap it differences from the sample at 5 s.
  const std::optional<VelocitySample> out = velocity.Add(PoseSample(5.1, Pose2D(1.05, 0, 0)));
  ASSERT_TRUE(out.has_value());
  EXPECT_NEAR(out->v_w.x(), 0.5, kTolerance);
  EXPECT_FALSE(velocity.Add(PoseSample(5.1, Pose2D(2.0, 0, 0)), &why).has_value());
  EXPECT_NE(why.message().find("not newer"), std::string::npos) << why.message();
}

TEST_F(OdometryVelocityTest, AJumpOfTheOdometryFrameIsNotMotion) {
  OdometryVelocity velocity(options_, 0.5);
  velocity.Add(PoseSample(1.0, Pose2D(3.0, 2.0, 0.5)));
  ASSERT_TRUE(velocity.Add(PoseSample(1.1, Pose2D(3.05, 2.0, 0.5))).has_value());
  // The driver restarts: its pose is back at the origin.
  Status why;
  EXPECT_FALSE(velocity.Add(PoseSample(1.2, Pose2D()), &why).has_value());
  EXPECT_NE(why.message().find("jump"), std::string::npos) << why.message();
  EXPECT_EQ(velocity.jumps(), 1u);
  // The next increment starts from the new frame's pose.
  const std::optional<VelocitySample> out = velocity.Add(PoseSample(1.3, Pose2D(0.05, 0, 0)));
  ASSERT_TRUE(out.has_value());
  EXPECT_NEAR(out->v_w.x(), 0.5, kTolerance);
  // A turn in place far faster than a robot turns is a jump too, with no translation.
  EXPECT_FALSE(velocity.Add(PoseSample(1.4, Pose2D(0.05, 0, 3.0))).has_value());
  EXPECT_EQ(velocity.jumps(), 2u);
}

TEST_F(OdometryVelocityTest, FastButPossibleMotionAndStampJitterAreNotJumps) {
  OdometryVelocity velocity(options_, 0.5);
  velocity.Add(PoseSample(1.0, Pose2D()));
  // fr079.clf's largest step: 0.13 m and 11 deg in 0.1 s.
  ASSERT_TRUE(velocity.Add(PoseSample(1.1, Pose2D(0.13, 0, DegToRad(11)))).has_value());
  // intel.clf's laser lines: 0.87 m, then 51 deg, each within 18 ms (motion under a wrong
  // stamp; left out, intel's relations went from 0.05 to 1.19 m).
  ASSERT_TRUE(velocity.Add(PoseSample(1.118, Pose2D(1.0, 0, DegToRad(11)))).has_value());
  ASSERT_TRUE(velocity.Add(PoseSample(1.136, Pose2D(1.0, 0, DegToRad(62)))).has_value());
  // 1.5 m/s over the longest interval (1 s) that gives a velocity.
  ASSERT_TRUE(velocity.Add(PoseSample(2.136, Pose2D(1.0, 1.5, DegToRad(62)))).has_value());
  EXPECT_EQ(velocity.jumps(), 0u);
}

TEST_F(OdometryVelocityTest, APauseIsMadeUpByATurnALineAndATurnBackingUpWhenBehind) {
  options_.set_increment_stamp(OdometryVelocityOptions::START);
  options_.set_max_interval_s(5.0);
  options_.set_catch_up_s(3.0);
  OdometryVelocity velocity(options_, 0.5);
  velocity.Add(PoseSample(1.0, Pose2D()));
  // Nothing for 20 s; then the robot is 2 m behind where it was, facing the same way.
  Status why;
  const std::optional<VelocitySample> first =
      velocity.Add(PoseSample(21.0, Pose2D(-2.0, 0, 0)), &why);
  ASSERT_TRUE(first.has_value()) << why.message();
  ASSERT_EQ(velocity.following().size(), 2u);
  EXPECT_EQ(velocity.catch_ups(), 1u);
  // Stamped over the last 3 s before the pose, a second each.
  EXPECT_NEAR(first->stamp.seconds(), 18.0, kTolerance);
  EXPECT_NEAR(velocity.following()[0].stamp.seconds(), 19.0, kTolerance);
  EXPECT_NEAR(velocity.following()[1].stamp.seconds(), 20.0, kTolerance);
  // No turn about: it backs up.
  EXPECT_NEAR(first->v_w.norm(), 0.0, kTolerance);
  EXPECT_NEAR(velocity.following()[0].v_w.x(), -2.0, kTolerance);
  EXPECT_NEAR(velocity.following()[0].v_w.y(), 0.0, kTolerance);
  EXPECT_NEAR(velocity.following()[1].v_w.norm(), 0.0, kTolerance);
  // The next increment is an ordinary one again.
  ASSERT_TRUE(velocity.Add(PoseSample(21.1, Pose2D(-2.05, 0, 0))).has_value());
  EXPECT_TRUE(velocity.following().empty());
}

TEST_F(OdometryVelocityTest, JumpCheckOff) {
  options_.set_jump_m(0.0);
  OdometryVelocity velocity(options_, 0.5);
  velocity.Add(PoseSample(1.0, Pose2D(3.0, 2.0, 0.5)));
  EXPECT_TRUE(velocity.Add(PoseSample(1.1, Pose2D())).has_value());
  EXPECT_EQ(velocity.jumps(), 0u);
}

}  // namespace
}  // namespace mrslam
