#include "common/health/latency_tracker.h"

#include <gtest/gtest.h>

namespace mrslam {
namespace {

TEST(LatencyTrackerTest, PercentilesOverTheWindow) {
  LatencyTracker tracker(100);
  EXPECT_EQ(tracker.Percentile(0.5), 0.0);
  for (int i = 1; i <= 100; ++i) tracker.Add(i);
  EXPECT_DOUBLE_EQ(tracker.Percentile(0.5), 50.0);
  EXPECT_DOUBLE_EQ(tracker.Percentile(0.99), 99.0);
  EXPECT_DOUBLE_EQ(tracker.Max(), 100.0);
}

TEST(LatencyTrackerTest, OldValuesLeaveTheWindow) {
  LatencyTracker tracker(3);
  tracker.Add(1000);
  for (int i = 0; i < 3; ++i) tracker.Add(1);
  EXPECT_EQ(tracker.count(), 3u);
  EXPECT_DOUBLE_EQ(tracker.Max(), 1.0);
}

}  // namespace
}  // namespace mrslam
