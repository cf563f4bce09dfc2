#include "common/sim/line_world.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mrslam::sim {
namespace {

constexpr double kRangeTolerance = 1e-9;

class LineWorldTest : public ::testing::Test {
 protected:
  // A 10 m x 6 m room with its corner at the origin, a pillar (1 m box centred at (7, 3))
  // and a clutter segment.
  void SetUp() override {
    WorldProto proto;
    Polyline* room = proto.add_polyline();
    room->set_kind(WALL);
    for (double v : {0.0, 0.0, 10.0, 0.0, 10.0, 6.0, 0.0, 6.0}) room->add_xy(v);
    room->set_closed(true);
    Box* pillar = proto.add_box();
    pillar->set_kind(PILLAR);
    pillar->set_cx(7.0);
    pillar->set_cy(3.0);
    pillar->set_width(1.0);
    pillar->set_depth(1.0);
    Polyline* clutter = proto.add_polyline();
    clutter->set_kind(CLUTTER);
    for (double v : {2.0, 4.0, 3.0, 5.0}) clutter->add_xy(v);
    ASSERT_TRUE(LineWorld::FromProto(proto, &world_).ok());
  }
  LineWorld world_;
};

TEST_F(LineWorldTest, BuildsEverySegmentOfPolylinesAndBoxes) {
  EXPECT_EQ(world_.segments().size(), 4u + 4u + 1u);
  const Eigen::Vector4d bounds = world_.Bounds();
  EXPECT_EQ(bounds, Eigen::Vector4d(0, 0, 10, 6));
}

TEST_F(LineWorldTest, RayAlongAnAxisHitsTheWallAtTheHandComputedRange) {
  // From (1, 3) east: the pillar's west face is at x = 6.5.
  auto hit = world_.CastRay({1, 3}, {1, 0}, 30.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range, 5.5, kRangeTolerance);
  EXPECT_EQ(world_.segments()[hit->segment].kind, SegmentKind::kPillar);
  // West: the wall x = 0 at 1 m. South: y = 0 at 3 m.
  EXPECT_NEAR(world_.CastRay({1, 3}, {-1, 0}, 30.0)->range, 1.0, kRangeTolerance);
  EXPECT_NEAR(world_.CastRay({1, 3}, {0, -1}, 30.0)->range, 3.0, kRangeTolerance);
}

TEST_F(LineWorldTest, AFanCastsEachBeamAtItsBearingInTheLasersFrame) {
  // From (1, 3) facing north, three beams at -90, 0 and +90 deg of the laser: east to the
  // pillar (5.5 m), north to the wall (3 m), west to the wall (1 m); with 2 m of range the
  // first two see nothing.
  const Pose2D laser(1.0, 3.0, M_PI / 2.0);
  const std::vector<double> ranges = world_.CastFan(laser, -M_PI / 2.0, M_PI / 2.0, 3, 30.0);
  ASSERT_EQ(ranges.size(), 3u);
  EXPECT_NEAR(ranges[0], 5.5, kRangeTolerance);
  EXPECT_NEAR(ranges[1], 3.0, kRangeTolerance);
  EXPECT_NEAR(ranges[2], 1.0, kRangeTolerance);
  const std::vector<double> near = world_.CastFan(laser, -M_PI / 2.0, M_PI / 2.0, 3, 2.0);
  EXPECT_TRUE(std::isinf(near[0]));
  EXPECT_TRUE(std::isinf(near[1]));
  EXPECT_NEAR(near[2], 1.0, kRangeTolerance);
}

TEST_F(LineWorldTest, DiagonalRayHitsAtTheHandComputedRange) {
  // From (1, 1) at 45 deg: the clutter (on y = x + 2) is parallel and the pillar
  // (x 6.5..7.5, y 2.5..3.5) off the ray, so it meets the top wall y = 6 at (6, 6).
  const Eigen::Vector2d d = Eigen::Vector2d(1, 1).normalized();
  auto hit = world_.CastRay({1, 1}, d, 30.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range, 5.0 * std::sqrt(2.0), kRangeTolerance);
  EXPECT_EQ(world_.segments()[hit->segment].kind, SegmentKind::kWall);
}

TEST_F(LineWorldTest, RayHitsTheNearestOfSeveralSegments) {
  // From (0.5, 4.5) east: the clutter segment (2, 4)-(3, 5) at x = 2.5 comes before the
  // wall x = 10 (the pillar is below y = 3.5).
  auto hit = world_.CastRay({0.5, 4.5}, {1, 0}, 30.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range, 2.0, kRangeTolerance);
  EXPECT_EQ(world_.segments()[hit->segment].kind, SegmentKind::kClutter);
  // From (9, 3) west: the pillar's east face x = 7.5 at 1.5 m.
  hit = world_.CastRay({9, 3}, {-1, 0}, 30.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range, 1.5, kRangeTolerance);
}

TEST_F(LineWorldTest, NothingWithinMaxRangeIsAMiss) {
  EXPECT_FALSE(world_.CastRay({1, 3}, {1, 0}, 5.0));
  EXPECT_TRUE(world_.CastRay({1, 3}, {1, 0}, 5.5));
}

TEST_F(LineWorldTest, RayThroughACornerHitsAndARayAlongASegmentDoesNot) {
  // From (5, 3) straight at the room corner (10, 6), passing above the pillar.
  const Eigen::Vector2d to_corner = Eigen::Vector2d(5, 3).normalized();
  auto hit = world_.CastRay({5, 3}, to_corner, 30.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range, std::sqrt(34.0), kRangeTolerance);
  // Inside the wall y = 0, heading along it: the side walls still stop it at x = 10.
  WorldProto proto;
  Polyline* line = proto.add_polyline();
  for (double v : {0.0, 0.0, 10.0, 0.0}) line->add_xy(v);
  LineWorld single;
  ASSERT_TRUE(LineWorld::FromProto(proto, &single).ok());
  EXPECT_FALSE(single.CastRay({-1, 0}, {1, 0}, 30.0));
}

TEST_F(LineWorldTest, KnownMapHasStructureOnlyWithCanonicalLines) {
  const LineMap map = world_.KnownMap(0.01, 0.002);
  EXPECT_EQ(map.landmarks.size(), 8u);  // 4 walls + 4 pillar faces, no clutter
  for (const MapLandmark& l : map.landmarks) {
    EXPECT_GE(l.line.rho, 0.0);
    EXPECT_NEAR(l.line.SignedDistance(l.first_point), 0.0, 1e-12);
    EXPECT_NEAR(l.line.SignedDistance(l.last_point), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(l.covariance(0, 0), 1e-4);
    EXPECT_DOUBLE_EQ(l.covariance(1, 1), 4e-6);
  }
  // The wall y = 6 is (rho 6, theta pi/2); the wall x = 10 is (10, 0).
  EXPECT_NEAR(map.landmarks[2].line.rho, 6.0, 1e-12);
  EXPECT_NEAR(map.landmarks[2].line.theta, kPi / 2, 1e-12);
  EXPECT_NEAR(map.landmarks[1].line.rho, 10.0, 1e-12);
  EXPECT_NEAR(map.landmarks[1].line.theta, 0.0, 1e-12);
}

TEST_F(LineWorldTest, RejectsABadPolylineAndNamesIt) {
  WorldProto proto;
  Polyline* line = proto.add_polyline();
  line->set_name("stub");
  for (double v : {0.0, 0.0, 1.0}) line->add_xy(v);
  LineWorld world;
  Status status = LineWorld::FromProto(proto, &world);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("stub"), std::string::npos);
  line->add_xy(0.0);
  line->set_xy(2, 0.0);  // (0, 0) to (0, 0)
  status = LineWorld::FromProto(proto, &world);
  EXPECT_NE(status.message().find("zero-length"), std::string::npos);
}

TEST(GlassTest, AGlassWallStopsTheBeamsNearItsNormalAndLetsTheOthersThrough) {
  WorldProto proto;
  proto.set_glass_max_incidence_deg(20);
  Polyline* glass = proto.add_polyline();
  glass->set_kind(GLASS);
  for (double v : {-50.0, 2.0, 50.0, 2.0}) glass->add_xy(v);
  Polyline* wall = proto.add_polyline();
  for (double v : {-50.0, 5.0, 50.0, 5.0}) wall->add_xy(v);
  LineWorld world;
  ASSERT_TRUE(LineWorld::FromProto(proto, &world).ok());
  const Eigen::Vector2d origin(0, 0);
  auto range_at = [&](double incidence_deg) {
    const double a = (90.0 - incidence_deg) * kPi / 180.0;
    return world.CastRay(origin, Eigen::Vector2d(std::cos(a), std::sin(a)), 30.0)->range;
  };
  EXPECT_NEAR(range_at(0), 2.0, kRangeTolerance);
  EXPECT_NEAR(range_at(19), 2.0 / std::cos(19 * kPi / 180), kRangeTolerance);
  EXPECT_NEAR(range_at(21), 5.0 / std::cos(21 * kPi / 180), kRangeTolerance);  // through
  EXPECT_NEAR(range_at(-60), 5.0 / std::cos(60 * kPi / 180), kRangeTolerance);
  EXPECT_TRUE(IsStructure(SegmentKind::kGlass));  // on the floor's plan, so in the known map
}

}  // namespace
}  // namespace mrslam::sim
