#include "common/slam/scan_match_odometry.h"

#include <gtest/gtest.h>

#include "tests/support/wall_scan.h"

namespace mrslam::slam {
namespace {

using testing::RoomWithPillar;
using testing::ScanWalls;

class ScanMatchOdometryTest : public ::testing::Test {
 protected:
  std::optional<ScanPoints> PointsAt(const Pose2D& pose) {
    return MakeScanPoints(ScanWalls(RoomWithPillar(), pose, Time::FromSeconds(0)), options_);
  }
  ScanMatchOptions options_;
  Eigen::Matrix3d prior_ = testing::DiagonalCovariance(0.1, 5.0);
};

TEST_F(ScanMatchOdometryTest, TheFirstScanOnlyBecomesTheKeyframeThenTheNextIsMatchedToIt) {
  ScanMatchOdometry odometry(options_);
  Pose2D delta(0.25, 0.0, 0.0);  // the wheels say 25 cm; the robot went 20
  Eigen::Matrix3d delta_covariance = prior_;
  std::vector<StampedOffset> pending;
  EXPECT_FALSE(odometry.Refine(PointsAt(Pose2D()), prior_, Time::FromSeconds(0),
                               Time::FromSeconds(1), &delta, &delta_covariance, &pending));
  EXPECT_EQ(odometry.stats().matches, 0u);
  EXPECT_TRUE(odometry.Refine(PointsAt(Pose2D(0.2, 0.0, 0.0)), prior_, Time::FromSeconds(0),
                              Time::FromSeconds(1), &delta, &delta_covariance, &pending));
  EXPECT_EQ(odometry.stats().matches, 1u);
  EXPECT_NEAR(delta.x, 0.2, 0.01);
  EXPECT_NEAR(delta.y, 0.0, 0.01);
}

TEST_F(ScanMatchOdometryTest, ACorrectionIsSpreadOverTheSkippedScansByTime) {
  ScanMatchOdometry odometry(options_);
  Pose2D delta;
  Eigen::Matrix3d delta_covariance = prior_;
  std::vector<StampedOffset> pending;
  odometry.Refine(PointsAt(Pose2D()), prior_, Time::FromSeconds(0), Time::FromSeconds(0), &delta,
                  &delta_covariance, &pending);
  delta = Pose2D(0.3, 0.0, 0.0);  // odometry; the robot went 0.2 m
  pending = {{Time::FromSeconds(0.5), Pose2D(0.15, 0.0, 0.0)}};
  ASSERT_TRUE(odometry.Refine(PointsAt(Pose2D(0.2, 0.0, 0.0)), prior_, Time::FromSeconds(0),
                              Time::FromSeconds(1), &delta, &delta_covariance, &pending));
  // Half way in time, half the -0.1 m correction.
  EXPECT_NEAR(pending[0].parent_from_robot.x, 0.15 - 0.05, 0.01);
}

TEST_F(ScanMatchOdometryTest, AScanWithoutBeamsDropsTheKeyframeAndResetForgetsTheCounts) {
  ScanMatchOdometry odometry(options_);
  Pose2D delta;
  Eigen::Matrix3d delta_covariance = prior_;
  std::vector<StampedOffset> pending;
  odometry.Refine(PointsAt(Pose2D()), prior_, Time(), Time(), &delta, &delta_covariance, &pending);
  EXPECT_FALSE(
      odometry.Refine(std::nullopt, prior_, Time(), Time(), &delta, &delta_covariance, &pending));
  // No keyframe left: the next scan only becomes one.
  EXPECT_FALSE(odometry.Refine(PointsAt(Pose2D()), prior_, Time(), Time(), &delta,
                               &delta_covariance, &pending));
  EXPECT_TRUE(odometry.Refine(PointsAt(Pose2D()), prior_, Time(), Time(), &delta, &delta_covariance,
                              &pending));
  EXPECT_EQ(odometry.stats().matches, 1u);
  odometry.Reset();
  EXPECT_EQ(odometry.stats().matches, 0u);
  EXPECT_FALSE(odometry.Refine(PointsAt(Pose2D()), prior_, Time(), Time(), &delta,
                               &delta_covariance, &pending));
}

TEST_F(ScanMatchOdometryTest, ASubmapKeepsRecentScansSpacedApartAndStartsAgainOnARefusal) {
  options_.set_submap_scans(3);
  options_.set_submap_spacing_m(0.25);
  ScanMatchOdometry odometry(options_);
  std::vector<StampedOffset> pending;
  Pose2D truth(-2.0, -1.0, 0.0);
  Pose2D estimate = truth;
  std::vector<int> reference_scans;
  for (int step = 0; step < 12; ++step) {
    const Pose2D motion(0.1, 0.0, DegToRad(1.0));
    Pose2D delta = motion * Pose2D(0.02, 0.005, DegToRad(0.3));  // the wheels' error
    Eigen::Matrix3d delta_covariance = prior_;
    if (step > 0) truth = truth * motion;
    const bool matched = odometry.Refine(PointsAt(truth), prior_, Time(), Time(), &delta,
                                         &delta_covariance, &pending);
    EXPECT_EQ(matched, step > 0);
    if (step > 0) estimate = estimate * delta;
    reference_scans.push_back(odometry.reference_scans());
  }
  // The previous scan and the older ones at least 0.25 m apart (0.1 m steps: every third
  // scan), up to three.
  EXPECT_EQ(reference_scans, (std::vector<int>{1, 2, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3}));
  // Eleven matched steps, with the wheels 2 cm and 0.3 deg off at each.
  EXPECT_NEAR(estimate.x, truth.x, 0.01);
  EXPECT_NEAR(estimate.y, truth.y, 0.01);
  EXPECT_NEAR(estimate.theta, truth.theta, DegToRad(0.2));
  // Every match from the third scan on had older scans to refine it (no gate).
  EXPECT_EQ(odometry.stats().submap_matches, 10u);
  EXPECT_EQ(odometry.stats().submap_disagreements, 0u);

  // A scan of somewhere else is refused and the submap starts again from it.
  Pose2D delta;
  Eigen::Matrix3d delta_covariance = prior_;
  EXPECT_FALSE(odometry.Refine(PointsAt(Pose2D(2.0, 2.0, 2.5)), prior_, Time(), Time(), &delta,
                               &delta_covariance, &pending));
  EXPECT_EQ(odometry.reference_scans(), 1);
  EXPECT_EQ(odometry.stats().refusals, 1u);
}

TEST_F(ScanMatchOdometryTest, WhereTheSubmapDisagreesThePreviousScansMatchStands) {
  // A gate nothing passes: every step is the match against the previous scan alone, the
  // same as without a submap, to the bit.
  ScanMatchOptions gated = options_;
  gated.set_submap_scans(4);
  gated.set_submap_spacing_m(0.15);
  gated.set_submap_gate_chi2(1e-12);
  ScanMatchOdometry with_submap(gated);
  ScanMatchOdometry previous_only(options_);
  std::vector<StampedOffset> pending;
  Pose2D truth(-2.0, -1.0, 0.0);
  for (int step = 0; step < 8; ++step) {
    const Pose2D motion(0.1, 0.02, DegToRad(-2.0));
    if (step > 0) truth = truth * motion;
    const Pose2D odometry = motion * Pose2D(0.02, 0.005, DegToRad(0.3));
    Pose2D a = odometry, b = odometry;
    Eigen::Matrix3d a_cov = prior_, b_cov = prior_;
    with_submap.Refine(PointsAt(truth), prior_, Time(), Time(), &a, &a_cov, &pending);
    previous_only.Refine(PointsAt(truth), prior_, Time(), Time(), &b, &b_cov, &pending);
    EXPECT_EQ(a.vector(), b.vector()) << "step " << step;
    EXPECT_EQ(a_cov, b_cov) << "step " << step;
  }
  EXPECT_EQ(with_submap.stats().matches, 7u);
  EXPECT_EQ(with_submap.stats().submap_matches, 0u);
  EXPECT_EQ(with_submap.stats().submap_disagreements, 6u);
}

TEST_F(ScanMatchOdometryTest, WhereTheSubmapDisagreesAnEvenMixtureTakesTheMiddle) {
  // Four odometers fed the same scans: one that always takes the submap's match, one that
  // always keeps the previous scan's (a gate nothing passes), and the mixture and the
  // widened previous scan's with that gate. The first two scans leave all four alike (the
  // submap has one scan); at the third the mixture takes the middle of the first two, and
  // a covariance that holds both, and the widened one the previous scan's pose.
  ScanMatchOptions always_submap = options_;
  always_submap.set_submap_scans(4);
  always_submap.set_submap_spacing_m(0.15);
  ScanMatchOptions never_submap = always_submap;
  never_submap.set_submap_gate_chi2(1e-12);
  ScanMatchOptions mixture = never_submap;
  mixture.set_submap_disagreement(ScanMatchOptions::EVEN_MIXTURE);
  ScanMatchOptions widened = never_submap;
  widened.set_submap_disagreement(ScanMatchOptions::PREVIOUS_SCAN_WIDENED);
  std::vector<ScanMatchOdometry> odometers = {
      ScanMatchOdometry(always_submap), ScanMatchOdometry(never_submap), ScanMatchOdometry(mixture),
      ScanMatchOdometry(widened)};
  std::vector<StampedOffset> pending;
  Pose2D truth(-2.0, -1.0, 0.0);
  const Pose2D motion(0.2, 0.02, DegToRad(-2.0));
  std::vector<Pose2D> delta(4);
  std::vector<Eigen::Matrix3d> covariance(4);
  for (int step = 0; step < 3; ++step) {
    if (step > 0) truth = truth * motion;
    for (int k = 0; k < 4; ++k) {
      delta[k] = motion * Pose2D(0.03, 0.01, DegToRad(0.5));
      covariance[k] = prior_;
      odometers[k].Refine(PointsAt(truth), prior_, Time(), Time(), &delta[k], &covariance[k],
                          &pending);
    }
  }
  EXPECT_EQ(odometers[0].stats().submap_matches, 1u);
  EXPECT_EQ(odometers[2].stats().submap_disagreements, 1u);
  const Eigen::Vector3d change = PoseInnovation(delta[0].vector(), delta[1]);
  ASSERT_GT(change.norm(), 1e-5);  // the two matches differ, if only a little
  const Eigen::Vector3d middle = delta[1].vector() + 0.5 * change;
  EXPECT_NEAR(delta[2].x, middle.x(), 1e-12);
  EXPECT_NEAR(delta[2].y, middle.y(), 1e-12);
  EXPECT_NEAR(delta[2].theta, middle.z(), 1e-12);
  const Eigen::Matrix3d expected =
      0.5 * (covariance[0] + covariance[1]) + 0.25 * change * change.transpose();
  EXPECT_TRUE(covariance[2].isApprox(expected, 1e-12));
  EXPECT_EQ(delta[3].vector(), delta[1].vector());
  EXPECT_TRUE(covariance[3].isApprox(covariance[1] + change * change.transpose(), 1e-12));
}

}  // namespace
}  // namespace mrslam::slam
