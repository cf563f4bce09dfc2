#include "common/lines/line_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "common/geometry/angle.h"

namespace mrslam {
namespace {

constexpr double kExactTolerance = 1e-9;  // m, rad: noiseless fits
constexpr int kTrials = 200;

// Points on `line` at tangential positions [s0, s0 + length], with isotropic noise.
std::vector<Eigen::Vector2d> PointsOnLine(const Line2D& line, double s0, double length, int n,
                                          double sigma, std::mt19937* rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  const Eigen::Vector2d normal = line.normal();
  const Eigen::Vector2d tangent(-normal.y(), normal.x());
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < n; ++i) {
    const double s = s0 + length * i / (n - 1);
    Eigen::Vector2d p = line.rho * normal + s * tangent;
    if (sigma > 0.0) p += Eigen::Vector2d(noise(*rng), noise(*rng));
    points.push_back(p);
  }
  return points;
}

class LineFitTest : public ::testing::Test {
 protected:
  Line2D Fit(const std::vector<Eigen::Vector2d>& points) {
    return FitLineFromMoments(ComputeMoments(points.data(), points.size()));
  }
  std::mt19937 rng_{42};
};

TEST_F(LineFitTest, NoiselessPointsGiveTheLineExactlyAtAnyAngle) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> rho(0.01, 20.0);
  std::uniform_real_distribution<double> offset(-10.0, 10.0);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Line2D truth = CanonicalLine(rho(rng_), angle(rng_));
    const Line2D fit = Fit(PointsOnLine(truth, offset(rng_), 2.0, 30, 0.0, &rng_));
    EXPECT_NEAR(fit.rho, truth.rho, kExactTolerance) << trial;
    EXPECT_NEAR(AngleDifference(fit.theta, truth.theta), 0.0, kExactTolerance) << trial;
    EXPECT_GE(fit.rho, 0.0);
  }
}

TEST_F(LineFitTest, FlipsToNonNegativeRhoWhateverSideTheOriginIsOn) {
  // Given as (-rho, theta): the canonical form is (rho, theta + pi).
  for (double theta : {0.0, kPi / 2.0, kPi, -kPi / 2.0, 0.3, -2.9}) {
    const Line2D truth = CanonicalLine(-3.0, theta);
    const Line2D fit = Fit(PointsOnLine(truth, -1.0, 2.0, 10, 0.0, &rng_));
    EXPECT_NEAR(fit.rho, 3.0, kExactTolerance);
    EXPECT_NEAR(AngleDifference(fit.theta, theta + kPi), 0.0, kExactTolerance) << theta;
  }
}

TEST_F(LineFitTest, LinesThroughTheSensorAreRecoveredUpToTheFlip) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Line2D truth{0.0, angle(rng_)};
    const Line2D fit = Fit(PointsOnLine(truth, 0.5, 3.0, 20, 0.0, &rng_));
    const Eigen::Vector2d residual = LineResidual(fit, truth);
    EXPECT_NEAR(residual.x(), 0.0, kExactTolerance);
    EXPECT_NEAR(residual.y(), 0.0, kExactTolerance);
  }
}

TEST_F(LineFitTest, TrigFreeNormalIsTheSameLine) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto points = PointsOnLine(CanonicalLine(3.0, angle(rng_)), -1.0, 2.0, 20, 0.02, &rng_);
    const SegmentMoments m = ComputeMoments(points.data(), points.size());
    const Line2D line = FitLineFromMoments(m);
    Eigen::Vector2d normal;
    double offset;
    FitNormalFromMoments(m, &normal, &offset);
    EXPECT_NEAR(normal.norm(), 1.0, kExactTolerance);
    const Eigen::Vector2d r =
        LineResidual(CanonicalLine(offset, std::atan2(normal.y(), normal.x())), line);
    EXPECT_NEAR(r.norm(), 0.0, kExactTolerance) << trial;
  }
  // Axis-aligned and degenerate scatter.
  for (const SegmentMoments& m :
       {SegmentMoments{3, 1.0, 2.0, 1.0, 0.0, 0.0}, SegmentMoments{3, 1.0, 2.0, 0.0, 1.0, 0.0},
        SegmentMoments{1, 1.0, 2.0, 0.0, 0.0, 0.0}}) {
    const Line2D line = FitLineFromMoments(m);
    Eigen::Vector2d normal;
    double offset;
    FitNormalFromMoments(m, &normal, &offset);
    EXPECT_NEAR(
        LineResidual(CanonicalLine(offset, std::atan2(normal.y(), normal.x())), line).norm(), 0.0,
        kExactTolerance);
  }
}

TEST_F(LineFitTest, IsInvariantToPointOrder) {
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Eigen::Vector2d> points =
        PointsOnLine(CanonicalLine(2.0, 0.1 * trial), -1.0, 2.0, 40, 0.02, &rng_);
    const Line2D before = Fit(points);
    std::shuffle(points.begin(), points.end(), rng_);
    const Line2D after = Fit(points);
    EXPECT_NEAR(after.rho, before.rho, kExactTolerance);
    EXPECT_NEAR(AngleDifference(after.theta, before.theta), 0.0, kExactTolerance);
  }
}

TEST_F(LineFitTest, RotatingTheScanRotatesTheLine) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<Eigen::Vector2d> points =
        PointsOnLine(CanonicalLine(1.5, angle(rng_)), -0.5, 2.0, 40, 0.02, &rng_);
    const double rotation = angle(rng_);
    const Pose2D rotate(0.0, 0.0, rotation);
    std::vector<Eigen::Vector2d> rotated;
    for (const Eigen::Vector2d& p : points) rotated.push_back(rotate * p);
    const Line2D fit = Fit(points);
    const Line2D fit_rotated = Fit(rotated);
    EXPECT_NEAR(fit_rotated.rho, fit.rho, kExactTolerance);
    EXPECT_NEAR(AngleDifference(fit_rotated.theta, fit.theta + rotation), 0.0, kExactTolerance);
  }
}

TEST_F(LineFitTest, CovarianceMatchesTheEmpiricalSpread) {
  // A 2 m wall off to the side (so rho and theta are correlated), 50 points, 1 cm noise.
  constexpr double kSigma = 0.01;
  constexpr int kMonteCarlo = 4000;
  constexpr double kRelativeTolerance = 0.1;
  const Line2D truth = CanonicalLine(2.0, 0.4);
  std::vector<double> rhos, thetas;
  Eigen::Matrix2d predicted = Eigen::Matrix2d::Zero();
  for (int trial = 0; trial < kMonteCarlo; ++trial) {
    // Isotropic 2D noise of kSigma per axis has kSigma across the line.
    const auto points = PointsOnLine(truth, 1.0, 2.0, 50, kSigma, &rng_);
    const SegmentMoments m = ComputeMoments(points.data(), points.size());
    const Line2D fit = FitLineFromMoments(m);
    const Eigen::Vector2d r = LineResidual(fit, truth);
    rhos.push_back(r.x());
    thetas.push_back(r.y());
    predicted += LineCovarianceFromMoments(m, fit.theta, kSigma) / kMonteCarlo;
  }
  Eigen::Matrix2d empirical = Eigen::Matrix2d::Zero();
  for (int i = 0; i < kMonteCarlo; ++i) {
    const Eigen::Vector2d e(rhos[i], thetas[i]);
    empirical += e * e.transpose() / kMonteCarlo;
  }
  EXPECT_NEAR(empirical(0, 0), predicted(0, 0), kRelativeTolerance * predicted(0, 0));
  EXPECT_NEAR(empirical(1, 1), predicted(1, 1), kRelativeTolerance * predicted(1, 1));
  EXPECT_NEAR(empirical(0, 1), predicted(0, 1), kRelativeTolerance * std::abs(predicted(0, 1)));
  EXPECT_GT(std::abs(predicted(0, 1)), 0.5 * std::sqrt(predicted(0, 0) * predicted(1, 1)));
}

TEST_F(LineFitTest, FitSegmentProjectsEndPointsAndCountsPoints) {
  const auto points = PointsOnLine(CanonicalLine(2.0, 0.0), -1.0, 2.0, 11, 0.0, &rng_);
  SegmentFit fit;
  FitSegment(points.data(), points.size(), 0.01, true, &fit);
  EXPECT_EQ(fit.line.n_points, 11u);
  EXPECT_NEAR((fit.line.first_point - Eigen::Vector2d(2.0, -1.0)).norm(), 0.0, kExactTolerance);
  EXPECT_NEAR((fit.line.last_point - Eigen::Vector2d(2.0, 1.0)).norm(), 0.0, kExactTolerance);
  EXPECT_NEAR(fit.sigma, 0.01, kExactTolerance);  // no residual: sigma_r
}

TEST_F(LineFitTest, ResidualNoiseRaisesTheCovarianceOfARoughWall) {
  const auto points = PointsOnLine(CanonicalLine(2.0, 0.0), -1.0, 2.0, 50, 0.05, &rng_);
  SegmentFit with, without;
  FitSegment(points.data(), points.size(), 0.01, true, &with);
  FitSegment(points.data(), points.size(), 0.01, false, &without);
  EXPECT_GT(with.line.covariance(1, 1), 10.0 * without.line.covariance(1, 1));
}

}  // namespace
}  // namespace mrslam
