#include "common/slam/line_noise_estimator.h"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/geometry/angle.h"

namespace mrslam::slam {
namespace {

constexpr double kGate = 9.21;  // the association's 99 % gate (2 dof)

LineNoiseAdaptation Enabled(double memory_lines = 200) {
  LineNoiseAdaptation options;
  options.set_enabled(true);
  options.set_memory_lines(memory_lines);
  return options;
}

// Feeds `scans` scans of 5 lines whose innovations have covariance other + R_true, as the
// filter would: each one gated with the estimator's current noise (innovations beyond the
// gate never reach it), folded in at the end of each scan.
void FeedGated(LineNoiseEstimator* estimator, double true_rho, double true_theta, int scans,
               uint64_t seed, double gate = kGate) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix2d other;
  other << 4e-6, 0.0, 0.0, 1e-6;  // the extractor's and the landmark's share: 2 mm, 0.06 deg
  for (int scan = 0; scan < scans; ++scan) {
    for (int line = 0; line < 5; ++line) {
      const Eigen::Vector2d nu(normal(rng) * std::sqrt(other(0, 0) + true_rho * true_rho),
                               normal(rng) * std::sqrt(other(1, 1) + true_theta * true_theta));
      Eigen::Matrix2d s = other;
      s(0, 0) += estimator->sigma_rho() * estimator->sigma_rho();
      s(1, 1) += estimator->sigma_theta() * estimator->sigma_theta();
      if (nu.dot(s.inverse() * nu) > gate) continue;
      estimator->Add(nu, other);
    }
    estimator->EndScan();
  }
}

TEST(LineNoiseEstimatorTest, FindsTheTrueNoiseFromAboveAndFromBelowDespiteTheGate) {
  // A 90 % gate, so that the truncation matters (uncorrected, the estimate would come out
  // 13 % low), and a long memory, so that the estimate's own spread is about 2 %.
  constexpr double kNarrowGate = 4.61;
  const double true_rho = 0.02, true_theta = DegToRad(0.8);
  for (const auto& [rho0, theta0_deg] : {std::pair{0.1, 4.0}, std::pair{0.003, 0.15}}) {
    LineNoiseEstimator estimator(Enabled(2000), rho0, DegToRad(theta0_deg), kNarrowGate);
    FeedGated(&estimator, true_rho, true_theta, 20000, 7, kNarrowGate);
    EXPECT_NEAR(estimator.sigma_rho(), true_rho, 0.05 * true_rho) << "from " << rho0;
    EXPECT_NEAR(estimator.sigma_theta(), true_theta, 0.05 * true_theta) << "from " << theta0_deg;
  }
}

TEST(LineNoiseEstimatorTest, StaysWithinItsBounds) {
  LineNoiseAdaptation options = Enabled(20);
  options.set_min_sigma_rho_m(0.005);
  options.set_max_sigma_theta_deg(1.0);
  LineNoiseEstimator estimator(options, 0.05, DegToRad(0.5), kGate);
  // Straight walls below the floor in rho, a bent one above the ceiling in theta.
  FeedGated(&estimator, 0.0, DegToRad(3.0), 500, 3);
  EXPECT_DOUBLE_EQ(estimator.sigma_rho(), 0.005);
  EXPECT_NEAR(RadToDeg(estimator.sigma_theta()), 1.0, 1e-9);
}

TEST(LineNoiseEstimatorTest, ChangesNothingUntilTheScanEndsOrWhenDisabled) {
  LineNoiseEstimator estimator(Enabled(1), 0.05, DegToRad(2.0), kGate);
  estimator.Add(Eigen::Vector2d(0.0, 0.0), Eigen::Matrix2d::Zero());
  EXPECT_DOUBLE_EQ(estimator.sigma_rho(), 0.05);
  estimator.EndScan();
  EXPECT_LT(estimator.sigma_rho(), 0.05);

  LineNoiseEstimator fixed(LineNoiseAdaptation(), 0.05, DegToRad(2.0), kGate);
  FeedGated(&fixed, 0.0, 0.0, 100, 1);
  EXPECT_DOUBLE_EQ(fixed.sigma_rho(), 0.05);
  EXPECT_DOUBLE_EQ(fixed.sigma_theta(), DegToRad(2.0));
}

TEST(LineNoiseEstimatorTest, IgnoresAnInnovationThatIsNotFinite) {
  LineNoiseEstimator estimator(Enabled(1), 0.05, DegToRad(2.0), kGate);
  estimator.Add(Eigen::Vector2d(std::nan(""), 0.0), Eigen::Matrix2d::Zero());
  estimator.Add(Eigen::Vector2d(0.0, 0.0), Eigen::Matrix2d::Constant(INFINITY));
  estimator.EndScan();
  EXPECT_DOUBLE_EQ(estimator.sigma_rho(), 0.05);
  EXPECT_DOUBLE_EQ(estimator.sigma_theta(), DegToRad(2.0));
}

}  // namespace
}  // namespace mrslam::slam
