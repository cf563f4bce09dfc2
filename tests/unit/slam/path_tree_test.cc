#include "common/slam/path_tree.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/geometry/angle.h"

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

// root - a - (1.5 offset) - b1 | b2: a shared trunk, then two branches 1 m apart in y with
// headings pi - 0.1 and -pi + 0.1 (the same way, either side of the wrap).
struct TwoBranches {
  PathNodePtr root = std::make_shared<PathNode>(Time::FromSeconds(0), Pose2D(), nullptr);
  PathNodePtr a = std::make_shared<PathNode>(Time::FromSeconds(1), Pose2D(1, 0, 0), root);
  SharedOffsets offsets = std::make_shared<const std::vector<StampedOffset>>(
      std::vector<StampedOffset>{{Time::FromSeconds(1.5), Pose2D(0.5, 0, 0)}});
  PathNodePtr b1 =
      std::make_shared<PathNode>(Time::FromSeconds(2), Pose2D(2, 0, kPi - 0.1), a, offsets);
  PathNodePtr b2 =
      std::make_shared<PathNode>(Time::FromSeconds(2), Pose2D(2, 1, -kPi + 0.1), a, offsets);
  std::vector<StampedOffset> trailing{{Time::FromSeconds(3), Pose2D(1, 0, 0)}};
};

TEST(PathTreeTest, TheMeanPathIsTheSharedPathWhereThePathsMetAndTheMeanAfter) {
  const TwoBranches tree;
  const std::vector<PathPose> mean =
      MeanPath({tree.b1, tree.b2, tree.b1}, {1, 2, 1}, tree.trailing);
  const std::vector<PathPose> best = ExtractPath(tree.b1, tree.trailing);
  ASSERT_EQ(mean.size(), best.size());
  for (size_t i = 0; i < mean.size(); ++i) EXPECT_EQ(mean[i].stamp, best[i].stamp) << i;
  // The trunk and the offset after it (both from a): exactly the shared path.
  EXPECT_EQ(mean[0].map_from_robot.x, 1.0);
  EXPECT_EQ(mean[1].map_from_robot.x, 1.5);
  EXPECT_EQ(mean[1].map_from_robot.y, 0.0);
  // b1 twice (weight 1 each) and b2 (weight 2): half each. Headings meet at pi, not 0.
  EXPECT_DOUBLE_EQ(mean[2].map_from_robot.y, 0.5);
  EXPECT_NEAR(std::abs(mean[2].map_from_robot.theta), kPi, 1e-12);
  // The trailing row goes 1 m ahead of each leaf (heading about pi: x = 2 - 1).
  EXPECT_NEAR(mean[3].map_from_robot.x, 2.0 - std::cos(0.1), 1e-12);
  EXPECT_NEAR(mean[3].map_from_robot.y, 0.5, 1e-12);
}

TEST(PathTreeTest, TheMeanPathWeighsEachPath) {
  const TwoBranches tree;
  const std::vector<PathPose> mean = MeanPath({tree.b1, tree.b2}, {0.03, 0.01});
  ASSERT_EQ(mean.size(), 3u);
  EXPECT_DOUBLE_EQ(mean[2].map_from_robot.y, 0.25);
  // One leaf alone, or every weight on one: its own path, row for row.
  for (const std::vector<PathPose>& one : {MeanPath({tree.b2}, {5}, tree.trailing),
                                           MeanPath({tree.b1, tree.b2}, {0, 1}, tree.trailing)}) {
    const std::vector<PathPose> path = ExtractPath(tree.b2, tree.trailing);
    ASSERT_EQ(one.size(), path.size());
    for (size_t i = 0; i < one.size(); ++i) {
      EXPECT_NEAR(one[i].map_from_robot.x, path[i].map_from_robot.x, 1e-12) << i;
      EXPECT_NEAR(one[i].map_from_robot.y, path[i].map_from_robot.y, 1e-12) << i;
      EXPECT_NEAR(AngleDifference(one[i].map_from_robot.theta, path[i].map_from_robot.theta), 0.0,
                  1e-12)
          << i;
    }
  }
}

TEST(PathTreeTest, PathsFromDistinctRootsAreAveragedFromTheStart) {
  // An initial spread: each particle its own root, no shared trunk.
  const auto r1 = std::make_shared<PathNode>(Time::FromSeconds(0), Pose2D(0, 0, 0), nullptr);
  const auto r2 = std::make_shared<PathNode>(Time::FromSeconds(0), Pose2D(0, 2, 0), nullptr);
  const auto c1 = std::make_shared<PathNode>(Time::FromSeconds(1), Pose2D(1, 0, 0), r1);
  const auto c2 = std::make_shared<PathNode>(Time::FromSeconds(1), Pose2D(1, 2, 0), r2);
  const std::vector<PathPose> mean = MeanPath({c1, c2}, {1, 1});
  ASSERT_EQ(mean.size(), 1u);  // roots are start poses, not rows
  EXPECT_DOUBLE_EQ(mean[0].map_from_robot.y, 1.0);
}

TEST(PathTreeTest, PathsThatDoNotLineUpGiveTheHeaviestPath) {
  const TwoBranches tree;
  const auto deeper = std::make_shared<PathNode>(Time::FromSeconds(3), Pose2D(9, 9, 0), tree.b1);
  const auto b3 = std::make_shared<PathNode>(Time::FromSeconds(2), Pose2D(2, 5, 0), tree.a);
  const double nan = std::nan("");
  // Leaves at different depths; offsets that differ between branches; weights that are
  // not usable. Each gives the path of its heaviest leaf (the first one on a tie).
  EXPECT_EQ(MeanPath({deeper, tree.b2}, {2, 1}).back().map_from_robot.x, 9.0);
  EXPECT_EQ(MeanPath({tree.b1, b3}, {1, 3}).back().map_from_robot.y, 5.0);
  EXPECT_EQ(MeanPath({tree.b1, tree.b2}, {0, 0}).back().map_from_robot.y, 0.0);
  EXPECT_EQ(MeanPath({tree.b1, tree.b2}, {nan, 1}).back().map_from_robot.y, 1.0);
  EXPECT_TRUE(MeanPath({}, {}).empty());
  EXPECT_TRUE(MeanPath({tree.b1}, {1, 1}).empty());
}

}  // namespace
}  // namespace mrslam::slam
