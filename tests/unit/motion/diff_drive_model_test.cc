#include "common/motion/diff_drive_model.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "common/config/options_loader.h"
#include "common/geometry/angle.h"

namespace mrslam {
namespace {

constexpr double kJacobianTolerance = 1e-7;
constexpr double kStep = 1e-6;  // central differences

class DiffDriveModelTest : public ::testing::Test {
 protected:
  struct Case {
    Pose2D pose;
    Eigen::Vector2d v_w;
    double dt;
  };
  std::vector<Case> Cases() const {
    return {{Pose2D(0.0, 0.0, 0.0), {1.0, 0.0}, 0.1},     // straight
            {Pose2D(1.0, 2.0, 0.5), {0.5, 1e-7}, 0.1},    // series branch
            {Pose2D(-3.0, 1.0, 3.1), {0.8, 0.09}, 0.1},   // near the switch
            {Pose2D(2.0, -1.0, -1.2), {0.3, -1.5}, 0.4},  // arc
            {Pose2D(0.0, 5.0, kPi), {-0.4, 2.0}, 1.0},    // backwards, large turn
            {Pose2D(0.0, 0.0, 1.0), {0.0, 0.7}, 0.2}};    // turning on the spot
  }
  static Eigen::Vector3d Diff(const Pose2D& a, const Pose2D& b) {
    return {a.x - b.x, a.y - b.y, AngleDifference(a.theta, b.theta)};
  }
  DiffDriveModel model_{MotionModelOptions()};
};

TEST_F(DiffDriveModelTest, WheelSpeedsGiveForwardSpeedAndYawRate) {
  MotionModelOptions options;
  options.set_wheelbase_m(0.5);
  const DiffDriveModel model(options);
  const Eigen::Vector2d v_w = model.VelocityFromWheelSpeeds({0.4, 0.6});
  EXPECT_NEAR(v_w.x(), 0.5, 1e-15);
  EXPECT_NEAR(v_w.y(), 0.4, 1e-15);  // (0.6 - 0.4) / 0.5
}

TEST_F(DiffDriveModelTest, StateJacobianMatchesNumericDifferences) {
  for (const Case& c : Cases()) {
    const Eigen::Matrix3d analytic = model_.StateJacobian(c.pose, c.v_w, c.dt);
    Eigen::Matrix3d numeric;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d plus = c.pose.vector(), minus = c.pose.vector();
      plus(i) += kStep;
      minus(i) -= kStep;
      numeric.col(i) = Diff(model_.Predict(Pose2D(plus.x(), plus.y(), plus.z()), c.v_w, c.dt),
                            model_.Predict(Pose2D(minus.x(), minus.y(), minus.z()), c.v_w, c.dt)) /
                       (2 * kStep);
    }
    EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), kJacobianTolerance) << analytic << "\n"
                                                                              << numeric;
  }
}

TEST_F(DiffDriveModelTest, InputJacobianMatchesNumericDifferences) {
  for (const Case& c : Cases()) {
    const Eigen::Matrix<double, 3, 2> analytic = model_.InputJacobian(c.pose, c.v_w, c.dt);
    Eigen::Matrix<double, 3, 2> numeric;
    for (int i = 0; i < 2; ++i) {
      Eigen::Vector2d plus = c.v_w, minus = c.v_w;
      plus(i) += kStep;
      minus(i) -= kStep;
      numeric.col(i) =
          Diff(model_.Predict(c.pose, plus, c.dt), model_.Predict(c.pose, minus, c.dt)) /
          (2 * kStep);
    }
    EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), kJacobianTolerance) << analytic << "\n"
                                                                              << numeric;
  }
}

TEST_F(DiffDriveModelTest, NoiseOfOneStepEqualsTheSumOverItsHalves) {
  const Eigen::Vector2d v_w(0.7, -0.4);
  const Eigen::Matrix3d whole = model_.IncrementNoiseCovariance(v_w, 0.4);
  const Eigen::Matrix3d halves = 2.0 * model_.IncrementNoiseCovariance(v_w, 0.2);
  EXPECT_LT((whole - halves).cwiseAbs().maxCoeff(), 1e-18);
  EXPECT_GT(whole(0, 0), 0.0);
  EXPECT_GT(whole(1, 1), 0.0);
}

TEST_F(DiffDriveModelTest, GyroScalesTheRotationNoise) {
  const Eigen::Vector2d v_w(0.7, 0.5);
  const double encoders = model_.IncrementNoiseCovariance(v_w, 0.1, false)(1, 1);
  const double gyro = model_.IncrementNoiseCovariance(v_w, 0.1, true)(1, 1);
  EXPECT_LT(gyro, encoders);
}

TEST_F(DiffDriveModelTest, StandingStillAddsOnlyTheTimeFloor) {
  const Eigen::Matrix3d q = model_.IncrementNoiseCovariance({0.0, 0.0}, 2.0);
  EXPECT_NEAR(q(0, 0), 2.0 * model_.options().noise().d_var_per_s(), 1e-18);
  EXPECT_NEAR(q(1, 1), 2.0 * model_.options().noise().phi_var_per_s(), 1e-18);
  EXPECT_EQ(q(2, 2), 0.0);
}

TEST_F(DiffDriveModelTest, SamplesHaveThePredictedMeanAndCovariance) {
  const Pose2D start(1.0, 1.0, 0.3);
  const Eigen::Vector2d v_w(1.0, 0.5);
  const double dt = 0.5;
  std::mt19937_64 rng(7);
  constexpr int kSamples = 40000;
  const Pose2D mean_pose = model_.Predict(start, v_w, dt);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::Vector3d e = Diff(model_.SamplePredict(start, v_w, dt, rng), mean_pose);
    mean += e / kSamples;
    cov += e * e.transpose() / kSamples;
  }
  const Eigen::Matrix3d expected = model_.ProcessNoiseCovariance(start, v_w, dt);
  // Mean: within 5 standard errors; covariance: within 5% of its scale (noise is small,
  // so the linearisation holds).
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(mean(i)), 5.0 * std::sqrt(expected(i, i) / kSamples)) << i;
  }
  EXPECT_LT((cov - expected).cwiseAbs().maxCoeff(), 0.05 * expected.diagonal().maxCoeff())
      << cov << "\n"
      << expected;
}

TEST_F(DiffDriveModelTest, SamplingIsReproducibleFromTheSeed) {
  std::mt19937_64 a(42), b(42);
  for (int i = 0; i < 10; ++i) {
    const Pose2D pa = model_.SamplePredict(Pose2D(), {0.5, 0.1}, 0.1, a);
    const Pose2D pb = model_.SamplePredict(Pose2D(), {0.5, 0.1}, 0.1, b);
    EXPECT_EQ(pa.x, pb.x);
    EXPECT_EQ(pa.theta, pb.theta);
  }
}

TEST_F(DiffDriveModelTest, InvalidOptionsAreReported) {
  MotionModelOptions options;
  options.set_wheelbase_m(0.0);
  Status status;
  EXPECT_FALSE(DiffDriveModel::Create(options, &status).has_value());
  EXPECT_NE(status.message().find("wheelbase_m"), std::string::npos) << status.message();
  options.set_wheelbase_m(0.5);
  options.mutable_noise()->set_phi_var_per_rad(-1.0);
  EXPECT_FALSE(DiffDriveModel::Create(options, &status).has_value());
  EXPECT_NE(status.message().find("noise.phi_var_per_rad"), std::string::npos);
}

TEST(MotionModelOptionsTest, DeployedConfigLoadsAndIsValid) {
  MotionModelOptions options;
  const Status status =
      LoadOptionsFile(MRSLAM_SOURCE_DIR "/deploy/config/motion_model.pbtxt", &options);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_TRUE(DiffDriveModel::Create(options, nullptr).has_value());
}

}  // namespace
}  // namespace mrslam
