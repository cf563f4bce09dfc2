#include "common/slam/curve_chords.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/geometry/angle.h"
#include "tests/support/wall_world.h"

namespace mrslam::slam {
namespace {

// A segment from a to b as the laser at the origin sees it (tests/support/wall_world.h).
LineFeature Segment(Eigen::Vector2d a, Eigen::Vector2d b) {
  return testing::SeeWalls({{a, b}}, Pose2D(), Time()).lines.front();
}

constexpr double kGap = 0.2;
const double kMinTurn = DegToRad(1.0);
const double kMaxTurn = DegToRad(15.0);

TEST(CurveChordsTest, ChordsOfAnArcTurnByTheAngleBetweenThem) {
  // Three chords of a circle of radius 20 m, each spanning 6 deg: neighbours turn by 6 deg.
  std::vector<LineFeature> chords;
  const double r = 20.0;
  for (int i = 0; i < 3; ++i) {
    const double a0 = DegToRad(6.0 * i), a1 = DegToRad(6.0 * (i + 1));
    chords.push_back(
        Segment({r * std::cos(a0), r * std::sin(a0)}, {r * std::cos(a1), r * std::sin(a1)}));
  }
  const std::vector<double> turns = ChordTurns(chords, kGap, kMinTurn, kMaxTurn);
  ASSERT_EQ(turns.size(), 3u);
  for (double t : turns) EXPECT_NEAR(RadToDeg(t), 6.0, 1e-9);
}

TEST(CurveChordsTest, ACornerAStraightWallAndLinesThatDoNotMeetAreNotChords) {
  const std::vector<LineFeature> lines = {
      Segment({0, 0}, {3, 0}), Segment({3, 0}, {3, 3}),      // a corner: 90 deg
      Segment({5, 1}, {8, 1}), Segment({8.05, 1}, {10, 1}),  // one wall cut in two: 0 deg
      Segment({0, 5}, {3, 5}), Segment({3.5, 5}, {6, 5.3}),  // 6.8 deg, but 0.5 m apart
  };
  for (double t : ChordTurns(lines, kGap, kMinTurn, kMaxTurn)) EXPECT_EQ(t, 0.0);
}

TEST(CurveChordsTest, ALineTakesTheLargestTurnOfItsNeighboursInTheBand) {
  const std::vector<LineFeature> lines = {
      Segment({0, 0}, {3, 0}),
      Segment({3, 0}, {6, 3 * std::tan(DegToRad(4.0))}),    // 4 deg from the first
      Segment({-3, -3 * std::tan(DegToRad(9.0))}, {0, 0}),  // 9 deg from the first
  };
  const std::vector<double> turns = ChordTurns(lines, kGap, kMinTurn, kMaxTurn);
  EXPECT_NEAR(RadToDeg(turns[0]), 9.0, 1e-9);
  EXPECT_NEAR(RadToDeg(turns[1]), 4.0, 1e-9);
  EXPECT_NEAR(RadToDeg(turns[2]), 9.0, 1e-9);
}

TEST(CurveChordsTest, ALineEndingAtTheFirstOrLastBeamIsCutByTheView) {
  LaserScan scan;
  scan.angle_min = -kPi / 2.0;
  scan.angle_increment = DegToRad(1.0);
  scan.ranges.assign(181, 5.0f);  // -90 to +90 deg
  // Beside the robot on the right (-90 deg), on the left (+90 deg), and ahead.
  EXPECT_TRUE(EndsAtEdgeOfView(Segment({0.0, -1.5}, {3, -1.2}), &scan));
  EXPECT_TRUE(EndsAtEdgeOfView(Segment({3, 1.2}, {0.05, 1.5}), &scan));
  EXPECT_FALSE(EndsAtEdgeOfView(Segment({3, -1}, {3, 1}), &scan));
  // 3 deg inside the edge is not cut; without a scan nothing is.
  const double inside = DegToRad(-87.0);
  EXPECT_FALSE(
      EndsAtEdgeOfView(Segment({2 * std::cos(inside), 2 * std::sin(inside)}, {3, 0}), &scan));
  EXPECT_FALSE(EndsAtEdgeOfView(Segment({0.0, -1.5}, {3, -1.2}), nullptr));
  // A scan that runs the other way round has the same edges.
  scan.angle_min = kPi / 2.0;
  scan.angle_increment = -DegToRad(1.0);
  EXPECT_TRUE(EndsAtEdgeOfView(Segment({0.0, -1.5}, {3, -1.2}), &scan));
  EXPECT_FALSE(EndsAtEdgeOfView(Segment({3, -1}, {3, 1}), &scan));
}

TEST(CurveChordsTest, TheViewsEdgesHoldWhereverTheViewLiesAndALaserThatSeesAllRoundHasNone) {
  const auto at = [](double bearing_deg, double range) {
    return Eigen::Vector2d(range * std::cos(DegToRad(bearing_deg)),
                           range * std::sin(DegToRad(bearing_deg)));
  };
  // 271 beams at 1 deg from 0 deg: the view runs from 0 to 270 deg, through 180 deg, where
  // the bearing wraps.
  LaserScan scan;
  scan.angle_min = 0.0;
  scan.angle_increment = DegToRad(1.0);
  scan.ranges.assign(271, 5.0f);
  EXPECT_FALSE(EndsAtEdgeOfView(Segment(at(150, 3), at(200, 3)), &scan));
  EXPECT_TRUE(EndsAtEdgeOfView(Segment(at(200, 3), at(269, 3)), &scan));
  EXPECT_TRUE(EndsAtEdgeOfView(Segment(at(1, 3), at(40, 3)), &scan));
  // 360 beams at 1 deg: the first and the last beam are neighbours, so nothing is cut.
  scan.angle_min = -kPi;
  scan.ranges.assign(360, 5.0f);
  EXPECT_FALSE(EndsAtEdgeOfView(Segment(at(170, 3), at(-170, 3)), &scan));
  EXPECT_FALSE(EndsAtEdgeOfView(Segment(at(-179, 3), at(-150, 3)), &scan));
  // A scan without bearings has no edges either.
  scan.angle_increment = 0.0;
  EXPECT_FALSE(EndsAtEdgeOfView(Segment(at(-179, 3), at(-150, 3)), &scan));
}

}  // namespace
}  // namespace mrslam::slam
