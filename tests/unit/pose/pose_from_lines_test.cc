#include "common/pose/pose_from_lines.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "common/geometry/angle.h"
#include "common/pose/araujo_pose.h"

namespace mrslam {
namespace {

constexpr double kExactTolerance = 1e-9;   // m, rad
constexpr double kAraujoTolerance = 1e-6;  // m, rad: through a companion-matrix root

// Pairs for `map_lines` seen from `map_from_robot`, noiseless unless sigmas are given.
std::vector<LinePair> SeeLines(const std::vector<Line2D>& map_lines, const Pose2D& map_from_robot,
                               double sigma_rho = 0.0, double sigma_theta = 0.0,
                               std::mt19937* rng = nullptr) {
  std::vector<LinePair> pairs;
  for (const Line2D& m : map_lines) {
    Line2D d = TransformLine(map_from_robot.inverse(), m);
    if (rng) {
      std::normal_distribution<double> n_rho(0.0, sigma_rho), n_theta(0.0, sigma_theta);
      d = Line2D{d.rho + n_rho(*rng), WrapAngle(d.theta + n_theta(*rng))};
    }
    pairs.push_back({d, m});
  }
  return pairs;
}

class PoseFromLinesTest : public ::testing::Test {
 protected:
  std::vector<Line2D> RandomLines(int n) {
    std::uniform_real_distribution<double> rho(0.5, 10.0), angle(-kPi, kPi);
    std::vector<Line2D> lines;
    for (int i = 0; i < n; ++i) lines.push_back(CanonicalLine(rho(rng_), angle(rng_)));
    return lines;
  }
  Pose2D RandomPose() {
    std::uniform_real_distribution<double> xy(-5.0, 5.0), angle(-kPi, kPi);
    return Pose2D(xy(rng_), xy(rng_), angle(rng_));
  }
  void ExpectPoseNear(const Pose2D& a, const Pose2D& b, double tolerance) {
    EXPECT_NEAR(a.x, b.x, tolerance);
    EXPECT_NEAR(a.y, b.y, tolerance);
    EXPECT_NEAR(AngleDifference(a.theta, b.theta), 0.0, tolerance);
  }
  std::mt19937 rng_{11};
  PoseFromLinesOptions options_;
  // A corridor along x: walls y = 1 and y = -1 (map frame).
  const std::vector<Line2D> corridor_ = {{1.0, kPi / 2.0}, {1.0, -kPi / 2.0}};
};

TEST_F(PoseFromLinesTest, RecoversTheExactPoseFromNoiselessLines) {
  for (int trial = 0; trial < 200; ++trial) {
    const Pose2D truth = RandomPose();
    const auto pairs = SeeLines(RandomLines(2 + trial % 5), truth);
    const auto without_prior = EstimatePoseFromLines(pairs, std::nullopt, options_);
    ASSERT_TRUE(without_prior.has_value());
    if (without_prior->position_rank < 2) continue;  // random lines nearly parallel
    if (pairs.size() >= 3) ExpectPoseNear(without_prior->map_from_robot, truth, kExactTolerance);
    // With a prior near the truth (resolves the 2-line mirror ambiguity), not fused.
    PoseFromLinesOptions no_fusion = options_;
    no_fusion.fuse_prior = false;
    const PosePrior prior{Pose2D(truth.x + 0.3, truth.y - 0.2, truth.theta + 0.3),
                          Eigen::Matrix3d::Identity()};
    const auto with_prior = EstimatePoseFromLines(pairs, prior, no_fusion);
    ASSERT_TRUE(with_prior.has_value());
    ExpectPoseNear(with_prior->map_from_robot, truth, kExactTolerance);
    EXPECT_EQ(with_prior->position_rank, 2);
    EXPECT_TRUE(with_prior->heading_observed);
  }
}

TEST_F(PoseFromLinesTest, AcceptsEitherRepresentationOfADetectedLine) {
  const Pose2D truth(1.0, 2.0, 2.5);
  auto pairs = SeeLines(RandomLines(4), truth);
  for (size_t i = 0; i < pairs.size(); i += 2) {
    pairs[i].detected = Line2D{-pairs[i].detected.rho, WrapAngle(pairs[i].detected.theta + kPi)};
  }
  const auto estimate = EstimatePoseFromLines(pairs, std::nullopt, options_);
  ASSERT_TRUE(estimate.has_value());
  ExpectPoseNear(estimate->map_from_robot, truth, kExactTolerance);
}

TEST_F(PoseFromLinesTest, ParallelLinesGiveHeadingAndAcrossCorridorPositionOnly) {
  const Pose2D truth(3.0, 0.25, 0.1);
  const auto pairs = SeeLines(corridor_, truth);
  const auto estimate = EstimatePoseFromLines(pairs, std::nullopt, options_);
  ASSERT_TRUE(estimate.has_value());
  EXPECT_EQ(estimate->position_rank, 1);
  EXPECT_TRUE(estimate->heading_observed);
  EXPECT_NEAR(estimate->map_from_robot.theta, truth.theta, kExactTolerance);
  EXPECT_NEAR(estimate->map_from_robot.y, truth.y, kExactTolerance);  // across: observed
  EXPECT_NEAR(std::abs(estimate->observed_direction.y()), 1.0, kExactTolerance);
  // Along the corridor nothing is known: no information, a huge reported variance.
  EXPECT_NEAR(estimate->line_information(0, 0), 0.0, kExactTolerance);
  EXPECT_GE(estimate->covariance(0, 0), options_.unobserved_variance * 0.99);

  // With a prior (not fused), the prior is kept along the corridor.
  PoseFromLinesOptions keep = options_;
  keep.fuse_prior = false;
  const PosePrior prior{Pose2D(2.0, 0.0, 0.0), Eigen::Matrix3d::Identity() * 0.25};
  const auto kept = EstimatePoseFromLines(pairs, prior, keep);
  ASSERT_TRUE(kept.has_value());
  EXPECT_NEAR(kept->map_from_robot.x, 2.0, kExactTolerance);
  EXPECT_NEAR(kept->map_from_robot.y, truth.y, kExactTolerance);
  EXPECT_NEAR(kept->covariance(0, 0), 0.25, kExactTolerance);
}

TEST_F(PoseFromLinesTest, FusionInACorridorConstrainsOnlyTheAcrossDirection) {
  const Pose2D truth(3.0, 0.25, 0.1);
  const auto pairs = SeeLines(corridor_, truth);
  const PosePrior prior{
      Pose2D(2.5, -0.1, 0.05),
      Eigen::DiagonalMatrix<double, 3>(0.5 * 0.5, 0.5 * 0.5, 0.1 * 0.1).toDenseMatrix()};
  const auto fused = EstimatePoseFromLines(pairs, prior, options_);
  ASSERT_TRUE(fused.has_value());
  EXPECT_TRUE(fused->prior_used);
  EXPECT_NEAR(fused->map_from_robot.x, 2.5, kExactTolerance);  // along: the prior's
  // Across and heading: the lines' (much more precise than the prior), pulled slightly.
  EXPECT_NEAR(fused->map_from_robot.y, truth.y, 1e-3);
  EXPECT_NEAR(fused->map_from_robot.theta, truth.theta, 1e-3);
  EXPECT_NEAR(fused->covariance(0, 0), 0.25, kExactTolerance);
  EXPECT_LT(fused->covariance(1, 1), 1e-3);
}

TEST_F(PoseFromLinesTest, FusionWithAVagueCentredPriorEqualsTheLinesAlone) {
  const Pose2D truth = RandomPose();
  const auto pairs = SeeLines(RandomLines(5), truth, 0.02, 0.01, &rng_);
  const auto alone = EstimatePoseFromLines(pairs, std::nullopt, options_);
  const PosePrior vague{alone->map_from_robot, Eigen::Matrix3d::Identity() * 1e8};
  const auto fused = EstimatePoseFromLines(pairs, vague, options_);
  ASSERT_TRUE(alone && fused);
  ExpectPoseNear(fused->map_from_robot, alone->map_from_robot, 1e-7);
  EXPECT_TRUE(fused->covariance.isApprox(alone->covariance, 1e-5));
}

TEST_F(PoseFromLinesTest, WithoutAssociationsThePriorIsKept) {
  const PosePrior prior{Pose2D(1.0, 2.0, 0.5), Eigen::Matrix3d::Identity() * 0.1};
  const auto kept = EstimatePoseFromLines({}, prior, options_);
  ASSERT_TRUE(kept.has_value());
  EXPECT_EQ(kept->position_rank, 0);
  EXPECT_FALSE(kept->heading_observed);
  ExpectPoseNear(kept->map_from_robot, prior.map_from_robot, 0.0);
  EXPECT_FALSE(EstimatePoseFromLines({}, std::nullopt, options_).has_value());
}

TEST_F(PoseFromLinesTest, RejectsAPriorThatIsNotPositiveDefinite) {
  const PosePrior bad{Pose2D(), Eigen::Matrix3d::Zero()};
  EXPECT_FALSE(EstimatePoseFromLines(SeeLines(corridor_, Pose2D()), bad, options_).has_value());
}

TEST_F(PoseFromLinesTest, CovarianceMatchesTheMonteCarloSpread) {
  constexpr int kTrials = 5000;
  constexpr double kRelativeTolerance = 0.1;
  const std::vector<Line2D> room = {{3.0, 0.0}, {2.0, kPi / 2.0}, {4.0, kPi}, {1.5, -kPi / 2.0}};
  const Pose2D truth(0.5, -0.2, 0.3);
  Eigen::Matrix3d empirical = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto pairs = SeeLines(room, truth, options_.sigma_rho, options_.sigma_theta, &rng_);
    const auto estimate = EstimatePoseFromLines(pairs, std::nullopt, options_);
    ASSERT_TRUE(estimate.has_value());
    const Eigen::Vector3d e(estimate->map_from_robot.x - truth.x,
                            estimate->map_from_robot.y - truth.y,
                            AngleDifference(estimate->map_from_robot.theta, truth.theta));
    empirical += e * e.transpose() / kTrials;
    predicted = estimate->covariance;  // the same for every trial
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(empirical(k, k), predicted(k, k), kRelativeTolerance * predicted(k, k)) << k;
  }
  // Off-diagonal terms: heading and position are independent in this model.
  EXPECT_LT(std::abs(empirical(0, 2)), 0.1 * std::sqrt(predicted(0, 0) * predicted(2, 2)));
}

class AraujoPoseTest : public PoseFromLinesTest {};

TEST_F(AraujoPoseTest, RecoversTheExactPoseFromNoiselessLines) {
  for (int trial = 0; trial < 200; ++trial) {
    const Pose2D truth = RandomPose();
    const auto pairs = SeeLines(RandomLines(2 + trial % 5), truth);
    const PosePrior prior{Pose2D(truth.x, truth.y, truth.theta + 0.2), Eigen::Matrix3d::Identity()};
    const auto ls = EstimatePoseFromLines(pairs, std::nullopt, options_);
    if (ls->position_rank < 2) continue;
    SCOPED_TRACE("trial " + std::to_string(trial) + ", lines " + std::to_string(pairs.size()));
    const auto estimate = EstimatePoseAraujo(pairs, prior);
    ASSERT_TRUE(estimate.has_value()) << trial;
    ExpectPoseNear(*estimate, truth, kAraujoTolerance);
  }
}

TEST_F(AraujoPoseTest, WithTwoLinesThePlainIndexCannotTellTheMirrorPose) {
  // Two lines: the pose turned by pi (with its own position) makes the index zero too.
  // The plain method picks it for some cases; the heading check never does.
  int mirrored = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Pose2D truth = RandomPose();
    const auto pairs = SeeLines(RandomLines(2), truth);
    if (EstimatePoseFromLines(pairs, std::nullopt, options_)->position_rank < 2) continue;
    const PosePrior prior{truth, Eigen::Matrix3d::Identity()};
    const auto plain = EstimatePoseAraujo(pairs, prior, /*prefer_reference_heading=*/false);
    ASSERT_TRUE(plain.has_value());
    if (std::abs(AngleDifference(plain->theta, truth.theta)) < 1e-6) continue;
    ++mirrored;
    EXPECT_NEAR(std::abs(AngleDifference(plain->theta, truth.theta)), kPi, kAraujoTolerance);
    // Its Cartesian projection residuals vanish as well: a genuine ambiguity of the index.
    for (const LinePair& pair : pairs) {
      const Eigen::Vector2d foot_map = pair.map.rho * pair.map.normal();
      const Eigen::Vector2d predicted =
          pair.detected.rho * (Pose2D(0, 0, plain->theta) * pair.detected.normal()) +
          pair.map.normal() * pair.map.normal().dot(plain->translation());
      EXPECT_LT((foot_map - predicted).norm(), 1e-6);
    }
  }
  EXPECT_GT(mirrored, 0);
}

TEST_F(AraujoPoseTest, FailsForParallelLines) {
  EXPECT_FALSE(EstimatePoseAraujo(SeeLines(corridor_, Pose2D(1.0, 0.2, 0.1)), std::nullopt));
  EXPECT_FALSE(EstimatePoseAraujo({}, std::nullopt));
}

TEST_F(AraujoPoseTest, QuarticRootsAreFound) {
  // (x - 1)(x - 2)(x - 3)(x + 4) = x^4 - 2x^3 - 13x^2 + 38x - 24.
  double roots[4];
  ASSERT_EQ(RealQuarticRoots(-2.0, -13.0, 38.0, -24.0, roots), 4);
  std::sort(roots, roots + 4);
  EXPECT_NEAR(roots[0], -4.0, 1e-9);
  EXPECT_NEAR(roots[3], 3.0, 1e-9);
  // (x^2 + 1)(x - 2)(x - 5) = x^4 - 7x^3 + 11x^2 - 7x + 10: two real roots.
  EXPECT_EQ(RealQuarticRoots(-7.0, 11.0, -7.0, 10.0, roots), 2);
}

}  // namespace
}  // namespace mrslam
