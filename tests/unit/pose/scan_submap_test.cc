#include "common/pose/scan_submap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "common/geometry/angle.h"
#include "tests/support/wall_scan.h"

namespace mrslam {
namespace {

using testing::ScanWalls;
using testing::Wall;

// One point with a normal and one without, in the robot frame, seen by a scanner looking
// ahead over +-45 degrees.
ScanPoints TwoPoints(const Eigen::Vector2d& with_normal, const Eigen::Vector2d& without) {
  ScanPoints scan;
  scan.points = {with_normal, without};
  scan.normals = {Eigen::Vector2d::UnitX(), Eigen::Vector2d::Zero()};
  scan.view_center = 0.0;
  scan.view_half_width = DegToRad(45.0);
  return scan;
}

TEST(ScanSubmapTest, FindsTheNearestPointWithANormalAcrossItsScansInTheirPlaces) {
  ScanSubmap submap(0.5);
  submap.Add(TwoPoints({1, 0}, {1.1, 0}), Pose2D());
  submap.Add(TwoPoints({1, 0}, {1.1, 0}), Pose2D(2, 0, kPi / 2));  // its point lands at (2, 1)
  EXPECT_EQ(submap.scans(), 2);
  EXPECT_EQ(submap.size(), 2);  // the points without a normal are left out
  double d2 = 0.0;
  const int j = submap.Nearest({2.1, 1.2}, 0.5, &d2, nullptr);
  ASSERT_GE(j, 0);
  EXPECT_NEAR(submap.point(j).x(), 2.0, 1e-12);
  EXPECT_NEAR(submap.point(j).y(), 1.0, 1e-12);
  EXPECT_NEAR(d2, 0.05, 1e-12);
  // The second scan's normal turned with it.
  EXPECT_NEAR(submap.normal(j).x(), 0.0, 1e-12);
  EXPECT_NEAR(submap.normal(j).y(), 1.0, 1e-12);
  EXPECT_EQ(submap.Nearest({1.0, 0.1}, 0.5, &d2, nullptr), 0);
  // Nothing within the radius's cells.
  EXPECT_EQ(submap.Nearest({5.0, 5.0}, 0.5, &d2, nullptr), -1);
  submap.Clear();
  EXPECT_TRUE(submap.empty());
  EXPECT_EQ(submap.Nearest({1.0, 0.0}, 0.5, &d2, nullptr), -1);
}

TEST(ScanSubmapTest, APointIsInViewWhenAnyOfItsScansCouldHaveSeenIt) {
  ScanSubmap submap(0.5);
  submap.Add(TwoPoints({1, 0}, {1.1, 0}), Pose2D());
  double d2 = 0.0;
  bool in_view = true;
  submap.Nearest({-1.0, 0.0}, 0.5, &d2, &in_view);  // behind the first scanner
  EXPECT_FALSE(in_view);
  submap.Nearest({1.0, 0.5}, 0.5, &d2, &in_view);
  EXPECT_TRUE(in_view);
  submap.Add(TwoPoints({1, 0}, {1.1, 0}), Pose2D(0, 0, kPi));  // the second looks back
  submap.Nearest({-1.0, 0.0}, 0.5, &d2, &in_view);
  EXPECT_TRUE(in_view);
}

// A corridor 2 m wide that ends in a wall at x = 5.
std::vector<Wall> DeadEnd() { return {{{-100, -1}, {5, -1}}, {{5, -1}, {5, 1}}, {{5, 1}, {-100, 1}}}; }

// A 90-degree scanner with a 6 m range: it sees little of the corridor at a time.
ScanPoints NarrowScanAt(const Pose2D& pose) {
  return MakeScanPoints(ScanWalls(DeadEnd(), pose, Time(), 181, kPi / 2, 6.0), ScanMatchOptions());
}

TEST(ScanSubmapTest, AnOlderScanHoldsWhatThePreviousOneDidNotSee) {
  // The robot looked down the corridor at its end (a), turned to the side wall (b: only
  // that wall, no end in sight), and turned back (c). Matched against b alone, nothing
  // fixes c along the corridor; the submap of a and b has the end wall.
  const Pose2D a(0.0, 0.0, 0.0), b(0.4, 0.0, kPi / 2), c(0.6, 0.05, DegToRad(3.0));
  const Pose2D motion = RelativePose(b, c);
  // The odometry is 0.15 m short along the corridor.
  const Pose2D prior = motion * Pose2D(-0.15, 0.0, 0.0);
  const Eigen::Matrix3d prior_cov = testing::DiagonalCovariance(0.2, 5.0);
  const ScanPoints current = NarrowScanAt(c);

  const std::optional<ScanMatch> previous_only =
      MatchScans(NarrowScanAt(b), Pose2D(), current, prior, prior_cov, ScanMatchOptions());
  EXPECT_TRUE(!previous_only || std::abs((b * previous_only->base_from_current).x - c.x) > 0.05);

  ScanSubmap submap(ScanMatchOptions().max_correspondence_m());
  const Pose2D b_from_a = RelativePose(b, a);
  submap.Add(NarrowScanAt(a), b_from_a);
  submap.Add(NarrowScanAt(b), Pose2D());
  const std::optional<ScanMatch> match =
      MatchToReference(submap, Pose2D(), current, prior, prior_cov, ScanMatchOptions());
  ASSERT_TRUE(match.has_value());
  const Pose2D found = b * match->base_from_current;
  EXPECT_NEAR(found.x, c.x, 0.01);
  EXPECT_NEAR(found.y, c.y, 0.01);
  EXPECT_NEAR(found.theta, c.theta, DegToRad(0.2));
}

}  // namespace
}  // namespace mrslam
