#include "common/geometry/pose2d.h"

#include <gtest/gtest.h>

namespace mrslam {
namespace {

constexpr double kTolerance = 1e-12;

void ExpectPoseNear(const Pose2D& a, const Pose2D& b) {
  EXPECT_NEAR(a.x, b.x, kTolerance);
  EXPECT_NEAR(a.y, b.y, kTolerance);
  EXPECT_NEAR(AngleDifference(a.theta, b.theta), 0.0, kTolerance);
}

TEST(Pose2DTest, ComposeWithInverseIsIdentity) {
  for (double th : {0.0, 0.3, kPi, -kPi / 2, 1e-9}) {
    const Pose2D p(1.5, -2.0, th);
    ExpectPoseNear(p * p.inverse(), Pose2D());
    ExpectPoseNear(p.inverse() * p, Pose2D());
  }
}

TEST(Pose2DTest, TransformsPointsFromChildToParent) {
  const Pose2D map_from_robot(1.0, 2.0, kPi / 2);
  const Eigen::Vector2d p = map_from_robot * Eigen::Vector2d(1.0, 0.0);
  EXPECT_NEAR(p.x(), 1.0, kTolerance);
  EXPECT_NEAR(p.y(), 3.0, kTolerance);
}

TEST(Pose2DTest, RelativePoseIsMotionInFirstFrame) {
  const Pose2D a(1.0, 1.0, kPi / 2), b(1.0, 3.0, kPi);
  ExpectPoseNear(RelativePose(a, b), Pose2D(2.0, 0.0, kPi / 2));
  ExpectPoseNear(a * RelativePose(a, b), b);
}

}  // namespace
}  // namespace mrslam
