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

TEST(PathTreeTest, CommonAncestorIsWhereTheBranchesMeet) {
  const auto root = std::make_shared<PathNode>(Time::FromSeconds(0), Pose2D(), nullptr);
  const auto a = std::make_shared<PathNode>(Time::FromSeconds(1), Pose2D(), root);
  const auto b = std::make_shared<PathNode>(Time::FromSeconds(2), Pose2D(), a);
  const auto c1 = std::make_shared<PathNode>(Time::FromSeconds(3), Pose2D(), b);
  const auto c2 = std::make_shared<PathNode>(Time::FromSeconds(3), Pose2D(), b);
  const auto d1 = std::make_shared<PathNode>(Time::FromSeconds(4), Pose2D(), c1);
  const auto e = std::make_shared<PathNode>(Time::FromSeconds(2), Pose2D(), a);
  EXPECT_EQ(root->depth(), 0u);
  EXPECT_EQ(d1->depth(), 4u);
  // Branches of different depths; a leaf that is itself the ancestor; one leaf alone.
  EXPECT_EQ(CommonAncestor({d1.get(), c2.get()}), b.get());
  EXPECT_EQ(CommonAncestor({d1.get(), c2.get(), e.get()}), a.get());
  EXPECT_EQ(CommonAncestor({d1.get(), b.get()}), b.get());
  EXPECT_EQ(CommonAncestor({d1.get(), d1.get()}), d1.get());
  EXPECT_EQ(CommonAncestor({c1.get()}), c1.get());
  // Different trees, no leaves, a null leaf.
  const auto other = std::make_shared<PathNode>(Time::FromSeconds(1), Pose2D(), nullptr);
  EXPECT_EQ(CommonAncestor({d1.get(), other.get()}), nullptr);
  EXPECT_EQ(CommonAncestor({}), nullptr);
  EXPECT_EQ(CommonAncestor({d1.get(), nullptr}), nullptr);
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
