#include "common/slam/path_tree.h"

#include <gtest/gtest.h>

namespace mrslam::slam {
namespace {

TEST(PathTreeTest, BranchesShareTheirPastAndExpandOffsets) {
  const auto root = std::make_shared<PathNode>(Time::FromSeconds(0), Pose2D(), nullptr);
  const auto a = std::make_shared<PathNode>(Time::FromSeconds(1), Pose2D(1, 0, 0), root);
  auto offsets = std::make_shared<const std::vector<StampedOffset>>(
      std::vector<StampedOffset>{{Time::FromSeconds(1.5), Pose2D(0.5, 0, 0)}});
  const auto b1 = std::make_shared<PathNode>(Time::FromSeconds(2), Pose2D(2, 0, 0), a, offsets);
  const auto b2 = std::make_shared<PathNode>(Time::FromSeconds(2), Pose2D(2, 1, 0), a, offsets);
  const std::vector<PathPose> path1 = ExtractPath(b1, {{Time::FromSeconds(3), Pose2D(0, 1, 0)}});
  ASSERT_EQ(path1.size(), 4u);  // the root is the start pose, not a row
  EXPECT_EQ(path1[0].stamp, Time::FromSeconds(1));
  EXPECT_EQ(path1[1].stamp, Time::FromSeconds(1.5));
  EXPECT_DOUBLE_EQ(path1[1].map_from_robot.x, 1.5);
  EXPECT_DOUBLE_EQ(path1[3].map_from_robot.y, 1.0);
  const std::vector<PathPose> path2 = ExtractPath(b2);
  ASSERT_EQ(path2.size(), 3u);
  EXPECT_DOUBLE_EQ(path2[2].map_from_robot.y, 1.0);
  EXPECT_EQ(b1->parent(), b2->parent());
}

TEST(PathTreeTest, ReleasesAVeryLongChainWithoutDeepRecursion) {
  PathNodePtr leaf = std::make_shared<PathNode>(Time(), Pose2D(), nullptr);
  for (int i = 1; i <= 1000000; ++i) {
    leaf = std::make_shared<PathNode>(Time::FromNanoseconds(i), Pose2D(), leaf);
  }
  EXPECT_EQ(ExtractPath(leaf).size(), 1000000u);
  leaf.reset();  // would overflow the stack with the default recursive destruction
  SUCCEED();
}

}  // namespace
}  // namespace mrslam::slam
