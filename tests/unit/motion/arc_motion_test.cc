#include "common/motion/arc_motion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mrslam {
namespace {

constexpr double kTolerance = 1e-12;

class ArcMotionTest : public ::testing::Test {
 protected:
  // The end of the circular arc, from its centre (independent of the formulas tested).
  static Pose2D CircleEnd(const Pose2D& start, double v, double w, double dt) {
    const double r = v / w;
    const double cx = start.x - r * std::sin(start.theta);
    const double cy = start.y + r * std::cos(start.theta);
    const double end = start.theta + w * dt;
    return Pose2D(cx + r * std::sin(end), cy - r * std::cos(end), end);
  }
};

TEST_F(ArcMotionTest, IntegrationIsExactOnArcs) {
  const Pose2D start(1.0, -2.0, 0.7);
  for (double w : {-3.0, -1.0, -0.02, 0.05, 0.3, 1.5, 6.0}) {
    for (double dt : {0.01, 0.1, 1.0}) {
      const Pose2D got = IntegrateArc(start, 0.8, w, dt);
      const Pose2D want = CircleEnd(start, 0.8, w, dt);
      EXPECT_NEAR(got.x, want.x, 1e-10) << w << " " << dt;
      EXPECT_NEAR(got.y, want.y, 1e-10) << w << " " << dt;
      EXPECT_NEAR(AngleDifference(got.theta, want.theta), 0.0, kTolerance);
    }
  }
}

TEST_F(ArcMotionTest, StraightLineIsExactAndTheLimitIsContinuous) {
  const Pose2D start(0.5, 0.5, -2.0);
  const Pose2D straight = IntegrateArc(start, 1.2, 0.0, 0.5);
  EXPECT_NEAR(straight.x, 0.5 + 0.6 * std::cos(-2.0), kTolerance);
  EXPECT_NEAR(straight.y, 0.5 + 0.6 * std::sin(-2.0), kTolerance);
  EXPECT_NEAR(straight.theta, -2.0, kTolerance);
  // A tiny turn gives (nearly) the straight line, and the circle agrees.
  const Pose2D tiny = IntegrateArc(start, 1.2, 1e-9, 0.5);
  EXPECT_NEAR(tiny.x, straight.x, 1e-9);
  EXPECT_NEAR(tiny.y, straight.y, 1e-9);
}

TEST_F(ArcMotionTest, SeriesAndClosedFormsAgreeAtTheSwitch) {
  const double below = std::nextafter(kArcSeriesAngle, 0.0);
  const double above = kArcSeriesAngle;
  for (double phi : {below, -below}) {
    EXPECT_NEAR(ArcA(phi), std::sin(phi) / phi, 1e-15);
    EXPECT_NEAR(ArcB(phi), (1.0 - std::cos(phi)) / phi, 1e-13);
    EXPECT_NEAR(ArcADerivative(phi), (phi * std::cos(phi) - std::sin(phi)) / (phi * phi), 1e-11);
    EXPECT_NEAR(ArcBDerivative(phi), (phi * std::sin(phi) - (1.0 - std::cos(phi))) / (phi * phi),
                1e-11);
  }
  EXPECT_NEAR(ArcA(below), ArcA(above), 1e-15);
  EXPECT_NEAR(ArcB(below), ArcB(above), 1e-15);
  EXPECT_NEAR(ArcADerivative(below), ArcADerivative(above), 1e-12);
  EXPECT_NEAR(ArcBDerivative(below), ArcBDerivative(above), 1e-12);
  EXPECT_EQ(ArcA(0.0), 1.0);
  EXPECT_EQ(ArcB(0.0), 0.0);
}

TEST_F(ArcMotionTest, ManySmallStepsEqualOneStepForAConstantInput) {
  const Pose2D start(3.0, 1.0, 2.5);
  Pose2D stepped = start;
  for (int i = 0; i < 40; ++i) stepped = IntegrateArc(stepped, 0.6, -0.9, 0.025);
  const Pose2D once = IntegrateArc(start, 0.6, -0.9, 1.0);
  EXPECT_NEAR(stepped.x, once.x, 1e-12);
  EXPECT_NEAR(stepped.y, once.y, 1e-12);
  EXPECT_NEAR(AngleDifference(stepped.theta, once.theta), 0.0, 1e-12);
}

TEST_F(ArcMotionTest, ArcLengthFromIncrementInvertsTheArc) {
  for (double phi : {0.0, 1e-6, 0.2, -1.3, 3.0}) {
    const Pose2D step = ArcIncrement(0.75, phi);
    EXPECT_NEAR(ArcLengthFromIncrement(step.x, step.y, phi), 0.75, 1e-12) << phi;
  }
  // Backwards motion keeps its sign.
  const Pose2D back = ArcIncrement(-0.4, 0.1);
  EXPECT_NEAR(ArcLengthFromIncrement(back.x, back.y, 0.1), -0.4, 1e-12);
}

}  // namespace
}  // namespace mrslam
