#include "common/slam/loop_closure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/support/wall_scan.h"

namespace mrslam::slam {
namespace {

using testing::ScanPointsAt;
using testing::Wall;

// A corridor 2 m wide round a 8 m x 4 m block, with a pillar in each leg (so that a match
// fixes the position along it), and the robot's path along its middle, once round and
// 6 m on: 0.3 m steps.
std::vector<Wall> RingCorridor() {
  std::vector<Wall> walls = {
      {{-6, -4}, {6, -4}}, {{6, -4}, {6, 4}}, {{6, 4}, {-6, 4}}, {{-6, 4}, {-6, -4}},
      {{-4, -2}, {4, -2}}, {{4, -2}, {4, 2}}, {{4, 2}, {-4, 2}}, {{-4, 2}, {-4, -2}},
  };
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(1, -3.8), Eigen::Vector2d(5.8, 1),
                                   Eigen::Vector2d(-1, 3.8), Eigen::Vector2d(-5.8, -1)}) {
    walls.push_back({{c.x() - 0.2, c.y() - 0.2}, {c.x() + 0.2, c.y() - 0.2}});
    walls.push_back({{c.x() + 0.2, c.y() - 0.2}, {c.x() + 0.2, c.y() + 0.2}});
    walls.push_back({{c.x() + 0.2, c.y() + 0.2}, {c.x() - 0.2, c.y() + 0.2}});
    walls.push_back({{c.x() - 0.2, c.y() + 0.2}, {c.x() - 0.2, c.y() - 0.2}});
  }
  return walls;
}

std::vector<Pose2D> RingPath(double extra_m) {
  const std::vector<Eigen::Vector2d> corners = {{-5, -3}, {5, -3},  {5, 3},
                                                {-5, 3},  {-5, -3}, {5, -3}};
  std::vector<Pose2D> poses;
  double left = 36.0 + extra_m;
  for (size_t c = 0; c + 1 < corners.size() && left > 0; ++c) {
    const Eigen::Vector2d d = corners[c + 1] - corners[c];
    const double heading = std::atan2(d.y(), d.x());
    for (double s = 0; s < d.norm() && left > 0; s += 0.3, left -= 0.3) {
      const Eigen::Vector2d p = corners[c] + s / d.norm() * d;
      poses.push_back(Pose2D(p.x(), p.y(), heading));
    }
  }
  return poses;
}

struct Case {
  std::vector<PathPose> truth, drifted;
  std::vector<LoopKeyframe> keyframes;
};

// The filter's path drifting from the truth: each step 1 % long and turned 0.05 deg.
Case MakeCase(double extra_m) {
  Case c;
  const std::vector<Pose2D> truth = RingPath(extra_m);
  Pose2D drifted = truth[0];
  for (size_t i = 0; i < truth.size(); ++i) {
    const Time stamp = Time::FromSeconds(0.5 * static_cast<double>(i));
    if (i > 0) {
      Pose2D step = RelativePose(truth[i - 1], truth[i]);
      step.x *= 1.01;
      step.y *= 1.01;
      step.theta += DegToRad(0.05);
      drifted = drifted * step;
    }
    c.truth.push_back({stamp, truth[i]});
    c.drifted.push_back({stamp, drifted});
    c.keyframes.push_back({stamp, ScanPointsAt(RingCorridor(), truth[i])});
  }
  return c;
}

// Over rows [from, end).
double WorstError(const std::vector<PathPose>& path, const std::vector<PathPose>& truth,
                  size_t from = 0) {
  double worst = 0.0;
  for (size_t i = from; i < path.size(); ++i) {
    worst = std::max(
        worst,
        (path[i].map_from_robot.translation() - truth[i].map_from_robot.translation()).norm());
  }
  return worst;
}

LoopClosureOptions Enabled() {
  LoopClosureOptions options;
  options.set_enabled(true);
  return options;
}

TEST(LoopClosureTest, ComingBackToTheStartBendsThePathBackOntoIt) {
  const Case c = MakeCase(6.0);
  LoopClosureStats stats;
  const std::vector<PathPose> closed =
      CloseLoops(c.drifted, c.keyframes, Enabled(), ScanMatchOptions(), &stats);
  ASSERT_EQ(closed.size(), c.drifted.size());
  const double before = WorstError(c.drifted, c.truth);
  EXPECT_GT(before, 0.5);
  EXPECT_GT(stats.kept, 5);
  EXPECT_LE(stats.kept, stats.matched);
  EXPECT_LT(WorstError(closed, c.truth), 0.5 * before);
  // Where the path runs over its start again (its last 6 m), it lies on it.
  const size_t again = closed.size() - 20;
  EXPECT_GT(WorstError(c.drifted, c.truth, again), 0.5);
  EXPECT_LT(WorstError(closed, c.truth, again), 0.15) << WorstError(c.drifted, c.truth, again);
  // The rows keep their stamps and order.
  for (size_t i = 0; i < closed.size(); ++i) EXPECT_EQ(closed[i].stamp, c.drifted[i].stamp);
}

TEST(LoopClosureTest, APathThatNeverComesBackIsLeftAsItIs) {
  Case c = MakeCase(0.0);
  c.truth.resize(100);  // three legs: never back where it started
  c.drifted.resize(100);
  c.keyframes.resize(100);
  LoopClosureStats stats;
  const std::vector<PathPose> closed =
      CloseLoops(c.drifted, c.keyframes, Enabled(), ScanMatchOptions(), &stats);
  EXPECT_EQ(stats.matched, 0);
  for (size_t i = 0; i < closed.size(); ++i) {
    EXPECT_EQ(closed[i].map_from_robot.x, c.drifted[i].map_from_robot.x);
  }
}

TEST(LoopClosureTest, RowsBetweenKeyframesMoveWithTheKeyframeBeforeThem) {
  Case c = MakeCase(6.0);
  // Keep every third row as a keyframe; the rows between keep their offset from it.
  std::vector<LoopKeyframe> sparse;
  for (size_t i = 0; i < c.keyframes.size(); i += 3) sparse.push_back(c.keyframes[i]);
  const std::vector<PathPose> closed = CloseLoops(c.drifted, sparse, Enabled(), ScanMatchOptions());
  for (size_t i = 0; i + 1 < closed.size(); ++i) {
    if (i % 3 == 2) continue;
    const Pose2D before =
        RelativePose(c.drifted[i].map_from_robot, c.drifted[i + 1].map_from_robot);
    const Pose2D after = RelativePose(closed[i].map_from_robot, closed[i + 1].map_from_robot);
    EXPECT_NEAR(after.x, before.x, 1e-9) << i;
    EXPECT_NEAR(after.theta, before.theta, 1e-9) << i;
  }
  EXPECT_LT(WorstError(closed, c.truth), WorstError(c.drifted, c.truth));
}

}  // namespace
}  // namespace mrslam::slam
