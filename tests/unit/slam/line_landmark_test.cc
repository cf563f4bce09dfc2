#include "common/slam/line_landmark.h"

#include <gtest/gtest.h>

namespace mrslam::slam {
namespace {

constexpr double kTolerance = 1e-9;
constexpr double kHandTolerance = 1e-6;  // hand-computed values are given to 6-7 digits

LineMeasurement Measurement(double rho, double theta, double var_rho, double var_theta) {
  LineMeasurement z;
  z.line = CanonicalLine(rho, theta);
  z.covariance << var_rho, 0.0, 0.0, var_theta;
  return z;
}

TEST(LineLandmarkTest, UpdateAtTheOriginAveragesLikeAScalarFilter) {
  LineLandmark landmark;
  landmark.line = {2.0, 0.0};
  landmark.covariance << 0.04, 0.0, 0.0, 0.01;
  landmark.first_point = {2.0, -1.0};
  landmark.last_point = {2.0, 1.0};
  // H_m = I at the origin, S = P + R = 2P: K = I/2.
  UpdateLandmark(Measurement(2.1, 0.0, 0.04, 0.01), Pose2D(), &landmark);
  EXPECT_NEAR(landmark.line.rho, 2.05, kTolerance);
  EXPECT_NEAR(landmark.line.theta, 0.0, kTolerance);
  EXPECT_NEAR(landmark.covariance(0, 0), 0.02, kTolerance);
  EXPECT_NEAR(landmark.covariance(1, 1), 0.005, kTolerance);
  EXPECT_NEAR(landmark.covariance(0, 1), 0.0, kTolerance);
}

TEST(LineLandmarkTest, UpdateAwayFromTheOriginMatchesHandComputedEkf) {
  // Robot at (1, 1, 0), landmark (2, 0): H_m = [[1, x sin0 - y cos0], [0, 1]] = [[1, -1], [0, 1]],
  // predicted (1, 0). P = diag(0.04, 0.01), R = diag(0.01, 0.01), z = (1.1, 0.05):
  // S = [[0.06, -0.01], [-0.01, 0.02]], K = [[0.0008, 0.0004], [-0.0001, 0.0005]] / 0.0011,
  // K nu = (0.0001, 0.000015) / 0.0011, P' = (I - K H) P.
  LineLandmark landmark;
  landmark.line = {2.0, 0.0};
  landmark.covariance << 0.04, 0.0, 0.0, 0.01;
  landmark.first_point = {2.0, 0.0};
  landmark.last_point = {2.0, 2.0};
  UpdateLandmark(Measurement(1.1, 0.05, 0.01, 0.01), Pose2D(1.0, 1.0, 0.0), &landmark);
  EXPECT_NEAR(landmark.line.rho, 2.0 + 0.0001 / 0.0011, kHandTolerance);
  EXPECT_NEAR(landmark.line.theta, 0.000015 / 0.0011, kHandTolerance);
  EXPECT_NEAR(landmark.covariance(0, 0), 0.012 / 0.0011 * 0.001, kHandTolerance);  // 0.0109091
  EXPECT_NEAR(landmark.covariance(0, 1), 0.0036363636, kHandTolerance);
  EXPECT_NEAR(landmark.covariance(1, 1), 0.0045454545, kHandTolerance);
}

TEST(LineLandmarkTest, PredictionAndInverseModelAreInverses) {
  const Pose2D pose(3.0, -2.0, 0.7);
  const LineMeasurement z = Measurement(1.5, -2.0, 0.01, 0.001);
  const LineLandmark landmark = InitializeLandmark(z, pose, 7);
  EXPECT_EQ(landmark.id, 7u);
  EXPECT_GE(landmark.line.rho, 0.0);
  const Eigen::Vector2d residual = MeasurementResidual(z, PredictMeasurement(landmark.line, pose));
  EXPECT_NEAR(residual.norm(), 0.0, kTolerance);
}

TEST(LineLandmarkTest, InitialCovarianceIsTheMeasurementNoiseMappedByTheInverseJacobian) {
  // From (0, 5, 0) a wall x = 2 (measured rho 2, theta 0): G = [[1, -x sin + y cos], [0, 1]]
  // = [[1, 5], [0, 1]], so var(rho_m) = r + 25 t, cov = 5 t, var(theta_m) = t.
  const LineLandmark landmark =
      InitializeLandmark(Measurement(2.0, 0.0, 0.01, 0.001), Pose2D(0.0, 5.0, 0.0), 1);
  EXPECT_NEAR(landmark.line.rho, 2.0, kTolerance);
  EXPECT_NEAR(landmark.covariance(0, 0), 0.01 + 25 * 0.001, kTolerance);
  EXPECT_NEAR(landmark.covariance(0, 1), 5 * 0.001, kTolerance);
  EXPECT_NEAR(landmark.covariance(1, 1), 0.001, kTolerance);
}

TEST(LineLandmarkTest, FlippedMeasurementUpdatesWithoutJump) {
  // The map line y = 0.02 seen from just above it: the robot-frame line is (0.02, -pi/2),
  // the raw prediction (-0.02, pi/2). The update must treat them as the same line.
  LineLandmark landmark;
  landmark.line = {0.02, kPi / 2};
  landmark.covariance << 0.01, 0.0, 0.0, 0.01;
  landmark.first_point = {-1.0, 0.02};
  landmark.last_point = {1.0, 0.02};
  UpdateLandmark(Measurement(0.02, -kPi / 2, 0.01, 0.01), Pose2D(0.0, 0.04, 0.0), &landmark);
  EXPECT_NEAR(landmark.line.rho, 0.02, kTolerance);
  EXPECT_NEAR(landmark.line.theta, kPi / 2, kTolerance);
}

TEST(LineLandmarkTest, UpdateExtendsTheSegmentAlongTheLine) {
  LineLandmark landmark;
  landmark.line = {2.0, 0.0};
  landmark.covariance << 1e-4, 0.0, 0.0, 1e-6;
  landmark.first_point = {2.0, -1.0};
  landmark.last_point = {2.0, 1.0};
  LineMeasurement z = Measurement(2.0, 0.0, 1e-4, 1e-6);
  z.first_point = {2.0, 0.5};
  z.last_point = {2.0, 4.0};
  UpdateLandmark(z, Pose2D(), &landmark);
  const double a = AlongLine(landmark.line, landmark.first_point);
  const double b = AlongLine(landmark.line, landmark.last_point);
  EXPECT_NEAR(std::min(a, b), -1.0, 1e-6);
  EXPECT_NEAR(std::max(a, b), 4.0, 1e-6);
}

TEST(LineLandmarkTest, OverlapRequiresTheSegmentsToShareExtent) {
  LineLandmark landmark;
  landmark.line = {1.0, kPi / 2};  // y = 1
  landmark.first_point = {0.0, 1.0};
  landmark.last_point = {5.0, 1.0};
  EXPECT_TRUE(SegmentsOverlap(landmark, {4.0, 1.0}, {8.0, 1.0}, 0.0));
  EXPECT_TRUE(SegmentsOverlap(landmark, {5.4, 1.0}, {8.0, 1.0}, 0.5));
  EXPECT_FALSE(SegmentsOverlap(landmark, {6.0, 1.0}, {8.0, 1.0}, 0.5));
}

}  // namespace
}  // namespace mrslam::slam
