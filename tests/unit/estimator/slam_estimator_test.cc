#include "common/estimator/slam_estimator.h"

#include <gtest/gtest.h>

#include <set>

#include "tests/support/wall_world.h"

namespace mrslam {
namespace {

using testing::MapOf;
using testing::SeeWalls;
using testing::Wall;

const std::vector<Wall> kRoom = {{{-4, -3}, {6, -3}}, {{6, -3}, {6, 4}},
                                 {{6, 4}, {-4, 4}}, {{-4, 4}, {-4, -3}}};

// Drives straight along x at 0.25 m/s for `seconds`: odometry (body velocity) every 0.1 s,
// the room's lines every 0.4 s.
void DriveStraight(SlamEstimator* estimator, double seconds) {
  for (int k = 0; k * 0.1 <= seconds + 1e-9; ++k) {
    const Time t = Time::FromSeconds(0.1 * k);
    OdometrySample odometry;
    odometry.stamp = t;
    odometry.seq = k;
    odometry.velocity = Eigen::Vector2d(0.25, 0.0);
    (void)estimator->AddOdometry(odometry);
    if (k % 4 == 0) {
      LineScan lines = SeeWalls(kRoom, Pose2D(0.025 * k, 0.0, 0.0), t);
      lines.seq = k / 4;
      (void)estimator->AddLines(std::move(lines));
    }
  }
  estimator->Flush();
}

EstimatorOptions StartedOffByTenCentimetres() {
  EstimatorOptions options;
  options.mutable_fastslam()->set_filter(slam::FastSlamOptions::FASTSLAM2);
  options.mutable_fastslam()->set_particles(20);
  options.set_initial_y_m(0.1);  // the truth starts at (0, 0, 0)
  return options;
}

TEST(SlamEstimatorTest, AResumedRunLocalisesOnTheMapItStartsFrom) {
  const LineMap room = MapOf(kRoom);
  Status status;
  auto resumed = SlamEstimator::Create(StartedOffByTenCentimetres(), &room, &status);
  ASSERT_TRUE(resumed) << status.message();
  DriveStraight(resumed.get(), 12.0);
  auto fresh = SlamEstimator::Create(StartedOffByTenCentimetres(), nullptr, &status);
  ASSERT_TRUE(fresh) << status.message();
  DriveStraight(fresh.get(), 12.0);

  // On the known walls the 10 cm start error is corrected; a fresh map is built around
  // the wrong start and keeps it.
  const PoseEstimate on_map = resumed->filter().Estimate();
  const PoseEstimate on_own = fresh->filter().Estimate();
  EXPECT_NEAR(on_map.map_from_robot.x, 3.0, 0.05);
  EXPECT_NEAR(on_map.map_from_robot.y, 0.0, 0.03);
  EXPECT_NEAR(on_own.map_from_robot.y, 0.1, 0.03);
  // The known walls are updated, not added again.
  const LineMap map = resumed->filter().BestMap();
  std::set<uint64_t> ids;
  for (const MapLandmark& m : map.landmarks) ids.insert(m.id);
  EXPECT_EQ(ids, (std::set<uint64_t>{1, 2, 3, 4}));
}

TEST(SlamEstimatorTest, NewLandmarksOfAResumedRunGetIdsAfterTheMapsOwn) {
  LineMap three_walls = MapOf({kRoom[0], kRoom[1], kRoom[2]});
  for (MapLandmark& m : three_walls.landmarks) m.id += 40;  // 41, 42, 43
  EstimatorOptions options = StartedOffByTenCentimetres();
  options.set_initial_y_m(0.0);
  Status status;
  auto estimator = SlamEstimator::Create(options, &three_walls, &status);
  ASSERT_TRUE(estimator) << status.message();
  DriveStraight(estimator.get(), 2.0);
  std::set<uint64_t> ids;
  for (const MapLandmark& m : estimator->filter().BestMap().landmarks) ids.insert(m.id);
  EXPECT_EQ(ids, (std::set<uint64_t>{41, 42, 43, 44}));
}

}  // namespace
}  // namespace mrslam
