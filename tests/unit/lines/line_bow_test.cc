#include "common/lines/line_bow.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/geometry/angle.h"
#include "tests/support/wall_scan.h"

namespace mrslam {
namespace {

using testing::ScanWalls;
using testing::Wall;

// The segment from a to b as a line feature (laser frame).
LineFeature Segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  LineFeature line;
  line.first_point = a;
  line.last_point = b;
  return line;
}

TEST(LineBowTest, AStraightWallDoesNotBow) {
  const LaserScan scan = ScanWalls({{{2, -3}, {2, 3}}}, Pose2D(), Time());
  EXPECT_LT(LineBow(scan, Segment({2, -1.5}, {2, 1.5}), 0.1), 1e-6);
}

TEST(LineBowTest, ACurvedWallBowsByItsSagitta) {
  // An arc of radius 6 m round the laser's left, 1-degree facets: its chord over 3 m
  // misses the middle by R (1 - cos(half angle)), 0.19 m.
  std::vector<Wall> arc;
  const double radius = 6.0;
  const Eigen::Vector2d centre(-4.0, 0.0);
  for (int deg = -30; deg < 30; ++deg) {
    const double a0 = DegToRad(deg), a1 = DegToRad(deg + 1);
    arc.push_back({centre + radius * Eigen::Vector2d(std::cos(a0), std::sin(a0)),
                   centre + radius * Eigen::Vector2d(std::cos(a1), std::sin(a1))});
  }
  const LaserScan scan = ScanWalls(arc, Pose2D(), Time(), 361, kPi);
  const double half = std::asin(1.5 / radius);
  const Eigen::Vector2d first = centre + radius * Eigen::Vector2d(std::cos(half), -std::sin(half));
  const Eigen::Vector2d last = centre + radius * Eigen::Vector2d(std::cos(half), std::sin(half));
  const double sagitta = radius * (1.0 - std::cos(half));
  // Beams within 0.3 m of the chord: the whole arc between its ends.
  EXPECT_NEAR(LineBow(scan, Segment(first, last), 0.3), sagitta, 0.01);
  // A band narrower than the bow keeps only the beams near the chord's ends: the
  // parabola through them still bends, but less. The bow is seen either way.
  EXPECT_GT(LineBow(scan, Segment(first, last), 0.1), 0.02);
}

TEST(LineBowTest, TooFewBeamsGiveNoAnswer) {
  const LaserScan scan = ScanWalls({{{2, -3}, {2, 3}}}, Pose2D(), Time());
  // A segment nowhere near the wall, and one of no length.
  EXPECT_TRUE(std::isnan(LineBow(scan, Segment({5, -1}, {5, 1}), 0.1)));
  EXPECT_TRUE(std::isnan(LineBow(scan, Segment({2, 0}, {2, 0}), 0.1)));
}

}  // namespace
}  // namespace mrslam
