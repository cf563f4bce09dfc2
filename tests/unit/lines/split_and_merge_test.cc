#include "common/lines/split_and_merge.h"

#include <gtest/gtest.h>

#include <vector>

#include "common/geometry/angle.h"
#include "common/lines/adaptive_breakpoints.h"

namespace mrslam {
namespace {

class SplitAndMergeTest : public ::testing::Test {
 protected:
  std::vector<IndexRange> Run(const std::vector<Eigen::Vector2d>& points,
                              const SplitMergeParams& params) {
    std::vector<IndexRange> groups = {{0, static_cast<int>(points.size())}};
    std::vector<IndexRange> segments;
    split_and_merge_.Run(points.data(), groups, params, &segments);
    return segments;
  }
  SplitAndMerge split_and_merge_;
};

TEST_F(SplitAndMergeTest, SplitsAnLAtItsCornerAndGivesTheCornerToOnePiece) {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i <= 10; ++i) points.emplace_back(2.0, -1.0 + 0.1 * i);  // up to (2, 0)
  for (int i = 1; i <= 10; ++i) points.emplace_back(2.0 - 0.1 * i, 0.0);
  const auto segments = Run(points, SplitMergeParams());
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].begin, 0);
  EXPECT_EQ(segments[0].end, 11);
  EXPECT_EQ(segments[1].begin, 11);  // (2, 0) is on both lines: the first keeps it
  EXPECT_EQ(segments[1].end, 21);
}

TEST_F(SplitAndMergeTest, ACornerPointOffOneWallGoesToTheOther) {
  // The beam nearest the corner hit the second wall 3 cm from the first.
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 10; ++i) points.emplace_back(2.0, -1.0 + 0.1 * i);  // up to (2, -0.1)
  for (int i = 0; i <= 10; ++i) points.emplace_back(1.97 - 0.1 * i, 0.0);
  const auto segments = Run(points, SplitMergeParams());
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].end, 10);
  EXPECT_EQ(segments[1].begin, 10);
}

TEST_F(SplitAndMergeTest, MergeStepRejoinsPiecesThatTheChordTestSplit) {
  // A shallow V, 6 cm deep: the chord test splits it at 5 cm; its joint LS line is
  // within 4 cm of every point, so a merge distance of 5 cm rejoins it, 2 cm does not.
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i <= 40; ++i) {
    const double s = -1.0 + 0.05 * i;
    points.emplace_back(2.0 + 0.06 * (1.0 - std::abs(s)), s);
  }
  ASSERT_LT(MaxDistanceFromFit(points.data(), {0, 41}), 0.05);
  SplitMergeParams params;
  params.split_distance = 0.05;
  params.merge_distance = 0.05;
  EXPECT_EQ(Run(points, params).size(), 1u);
  params.merge_distance = 0.02;
  EXPECT_EQ(Run(points, params).size(), 2u);
}

TEST_F(SplitAndMergeTest, GroupsAreNeverMergedAcross) {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 10; ++i) points.emplace_back(2.0, 0.1 * i);
  std::vector<IndexRange> groups = {{0, 5}, {5, 10}, {9, 10}};  // the last too small
  std::vector<IndexRange> segments;
  split_and_merge_.Run(points.data(), groups, SplitMergeParams(), &segments);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[1].begin, 5);
}

class AdaptiveBreakpointsTest : public ::testing::Test {
 protected:
  // Points of beams `beams` with ranges `ranges`, beams 1 deg apart from 0.
  std::vector<IndexRange> Groups(const std::vector<float>& ranges, const std::vector<int>& beams) {
    std::vector<Eigen::Vector2d> points;
    for (size_t i = 0; i < ranges.size(); ++i) {
      const double a = DegToRad(1.0) * beams[i];
      points.emplace_back(ranges[i] * std::cos(a), ranges[i] * std::sin(a));
    }
    std::vector<IndexRange> groups;
    FindBreakpointGroups(points.data(), ranges.data(), beams.data(), points.size(), DegToRad(1.0),
                         params_, &groups);
    return groups;
  }
  BreakpointParams params_;
};

TEST_F(AdaptiveBreakpointsTest, KeepsASmoothSurfaceAndSplitsAtADepthJump) {
  const auto groups = Groups({2.0f, 2.0f, 2.0f, 2.0f, 3.0f, 3.0f, 3.0f}, {0, 1, 2, 3, 4, 5, 6});
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].end, 4);
  EXPECT_EQ(groups[1].begin, 4);
}

TEST_F(AdaptiveBreakpointsTest, ThresholdGrowsWithRange) {
  // A 20 cm step between neighbours is a break at 1 m (D_max = 1 m sin(1 deg) /
  // sin(9 deg) + 3 sigma_r = 0.14 m) but not at 10 m (D_max = 1.15 m).
  EXPECT_EQ(Groups({1.0f, 1.0f, 1.2f, 1.2f}, {0, 1, 2, 3}).size(), 2u);
  EXPECT_EQ(Groups({10.0f, 10.0f, 10.2f, 10.2f}, {0, 1, 2, 3}).size(), 1u);
}

TEST_F(AdaptiveBreakpointsTest, SplitsAcrossMissingBeamsWiderThanLambda) {
  EXPECT_EQ(Groups({2.0f, 2.0f, 2.0f, 2.0f}, {0, 1, 20, 21}).size(), 2u);
  EXPECT_TRUE(Groups({}, {}).empty());
}

}  // namespace
}  // namespace mrslam
