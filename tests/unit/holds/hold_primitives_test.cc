#include "common/holds/hold_primitives.h"

#include <gtest/gtest.h>

#include <vector>

namespace mrslam {
namespace {

constexpr double kTolerance = 1e-12;

// Register of u = t^2 sampled at t = 0, 1, 2, newest first: tau = (0, -1, -2),
// values (4, 1, 0). These are the hand values documented in hold_primitives.h.
class HoldPrimitivesTest : public ::testing::Test {
 protected:
  double Evaluate(const Eigen::MatrixXd& coeffs, double tau) const {
    double u = 0.0, p = 1.0;
    for (int k = 0; k < coeffs.cols(); ++k, p *= tau) u += coeffs(0, k) * p;
    return u;
  }
  const std::vector<double> tau_ = {0.0, -1.0, -2.0};
  const Eigen::MatrixXd values_ = (Eigen::MatrixXd(1, 3) << 4.0, 1.0, 0.0).finished();
  Eigen::MatrixXd coeffs_ = Eigen::MatrixXd::Zero(1, 3);
};

TEST_F(HoldPrimitivesTest, LagrangeOfAParabolaIsTheParabola) {
  LagrangeCoefficients(tau_.data(), values_, 2, &coeffs_);
  // u = (tau + 2)^2 = 4 + 4 tau + tau^2.
  EXPECT_NEAR(coeffs_(0, 0), 4.0, kTolerance);
  EXPECT_NEAR(coeffs_(0, 1), 4.0, kTolerance);
  EXPECT_NEAR(coeffs_(0, 2), 1.0, kTolerance);
  EXPECT_NEAR(Evaluate(coeffs_, 1.0), 9.0, kTolerance);
}

TEST_F(HoldPrimitivesTest, TaylorBackwardDifferencesMatchHandValue) {
  TaylorBackwardDifferenceCoefficients(tau_.data(), values_, 2, &coeffs_);
  // u'_j = (4 - 1) / 1 = 3, u''_j = (3 - 1) / 1 = 2: u(3) = 4 + 3 + 2/2 = 8.
  EXPECT_NEAR(coeffs_(0, 1), 3.0, kTolerance);
  EXPECT_NEAR(coeffs_(0, 2), 1.0, kTolerance);
  EXPECT_NEAR(Evaluate(coeffs_, 1.0), 8.0, kTolerance);
}

TEST_F(HoldPrimitivesTest, TaylorUsesDividedDifferencesForNonUniformStamps) {
  // u = t^2 at t = 0, 1, 3: the second derivative from divided differences is exact (2);
  // the printed denominator t_j - t_{j-1} would give 3/2.
  const std::vector<double> tau = {0.0, -2.0, -3.0};
  const Eigen::MatrixXd values = (Eigen::MatrixXd(1, 3) << 9.0, 1.0, 0.0).finished();
  TaylorBackwardDifferenceCoefficients(tau.data(), values, 2, &coeffs_);
  EXPECT_NEAR(2.0 * coeffs_(0, 2), 2.0, kTolerance);
  EXPECT_NEAR(coeffs_(0, 1), 4.0, kTolerance);  // (9 - 1) / 2
}

TEST_F(HoldPrimitivesTest, BezierReadingMatchesHandValue) {
  BezierCoefficients(tau_.data(), values_, 2, &coeffs_);
  // s = (t_j - t) / (t_j - t_{j-2}) = -1/2 at t = 3:
  // (3/2)^2 * 4 + 2 * (3/2) * (-1/2) * 1 + (1/4) * 0 = 7.5.
  EXPECT_NEAR(Evaluate(coeffs_, 1.0), 7.5, kTolerance);
  // Anchored at the newest sample, ends at the oldest one.
  EXPECT_NEAR(Evaluate(coeffs_, 0.0), 4.0, kTolerance);
  EXPECT_NEAR(Evaluate(coeffs_, -2.0), 0.0, kTolerance);
  // Halfway back (s = 1/2): 1/4 * 4 + 1/2 * 1 + 1/4 * 0 = 1.5 (the control point at t = 1
  // is not interpolated).
  EXPECT_NEAR(Evaluate(coeffs_, -1.0), 1.5, kTolerance);
  // Slope at the newest sample: 2 (u_j - u_{j-1}) / 2 = 3.
  EXPECT_NEAR(coeffs_(0, 1), 3.0, kTolerance);
}

TEST_F(HoldPrimitivesTest, SplineReadingMatchesHandValue) {
  SplineCoefficients(tau_.data(), values_, 2, &coeffs_);
  // First piece u = t on [0, 1]; second u = 1 + (t - 1) + 2 (t - 1)^2 = 4 + 5 tau + 2 tau^2.
  EXPECT_NEAR(coeffs_(0, 0), 4.0, kTolerance);
  EXPECT_NEAR(coeffs_(0, 1), 5.0, kTolerance);
  EXPECT_NEAR(coeffs_(0, 2), 2.0, kTolerance);
  EXPECT_NEAR(Evaluate(coeffs_, 1.0), 11.0, kTolerance);
}

TEST_F(HoldPrimitivesTest, CubicSplineIsC2AtInnerSamplesAndInterpolates) {
  // u = 0, 1, 0, 2 at t = 0, 1, 2, 4: first piece linear (slope 1), then cubics.
  // Hand: piece 2 on [1, 2]: 1 + (t-1) + 0 (t-1)^2 + c (t-1)^3 through 0 at t = 2: c = -2.
  //   At t = 2: u' = 1 - 6 = -5, u''/2 = -6.
  // Piece 3 on [2, 4]: 0 - 5 z - 6 z^2 + d z^3 = 2 at z = 2: -10 - 24 + 8 d = 2, d = 4.5.
  //   At t = 4 (tau = 0): u = 2, u' = -5 - 24 + 54 = 25, u''/2 = -6 + 27 = 21, c3 = 4.5.
  const std::vector<double> tau = {0.0, -2.0, -3.0, -4.0};
  const Eigen::MatrixXd values = (Eigen::MatrixXd(1, 4) << 2.0, 0.0, 1.0, 0.0).finished();
  Eigen::MatrixXd coeffs = Eigen::MatrixXd::Zero(1, 4);
  SplineCoefficients(tau.data(), values, 3, &coeffs);
  EXPECT_NEAR(coeffs(0, 0), 2.0, kTolerance);
  EXPECT_NEAR(coeffs(0, 1), 25.0, kTolerance);
  EXPECT_NEAR(coeffs(0, 2), 21.0, kTolerance);
  EXPECT_NEAR(coeffs(0, 3), 4.5, kTolerance);
}

TEST_F(HoldPrimitivesTest, OrderOneOfEveryPrimitiveIsTheFoh) {
  const std::vector<double> tau = {0.0, -0.3};
  const Eigen::MatrixXd values = (Eigen::MatrixXd(1, 2) << 2.0, 0.5).finished();
  const double slope = (2.0 - 0.5) / 0.3;
  using Fn = void (*)(const double*, const Eigen::MatrixXd&, int, Eigen::MatrixXd*);
  for (Fn fn : {&LagrangeCoefficients, &TaylorBackwardDifferenceCoefficients, &BezierCoefficients,
                &SplineCoefficients}) {
    Eigen::MatrixXd coeffs = Eigen::MatrixXd::Zero(1, 2);
    fn(tau.data(), values, 1, &coeffs);
    EXPECT_NEAR(coeffs(0, 0), 2.0, kTolerance);
    EXPECT_NEAR(coeffs(0, 1), slope, 1e-12);
  }
}

}  // namespace
}  // namespace mrslam
