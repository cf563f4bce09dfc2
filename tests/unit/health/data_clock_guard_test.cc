#include "common/health/data_clock_guard.h"

#include <gtest/gtest.h>

namespace mrslam {
namespace {

Time At(double s) { return Time::FromSeconds(s); }

TEST(DataClockGuardTest, TicksFollowTheSensorsWithinTheLead) {
  DataClockGuard guard(Duration::Seconds(5.0), 20);
  EXPECT_TRUE(guard.AcceptTick(At(100.0))) << "before any sensor sample, ticks are taken";
  EXPECT_EQ(guard.clock_jumps(), 0u);
  guard.OnSensorSample(At(100.0));
  EXPECT_TRUE(guard.AcceptTick(At(100.01)));
  EXPECT_TRUE(guard.AcceptTick(At(104.9)));  // sensors silent: the clock goes on a while
}

TEST(DataClockGuardTest, ATickAnHourAheadIsAJumpAndChangesNothing) {
  DataClockGuard guard(Duration::Seconds(5.0), 20);
  guard.OnSensorSample(At(100.0));
  EXPECT_FALSE(guard.AcceptTick(At(3700.0)));
  EXPECT_EQ(guard.clock_jumps(), 1u);
  ASSERT_TRUE(guard.last_jump_lead());
  EXPECT_NEAR(guard.last_jump_lead()->seconds(), 3600.0, 1e-9);
  // The real clock, next, is taken as before.
  guard.OnSensorSample(At(100.1));
  EXPECT_TRUE(guard.AcceptTick(At(100.11)));
}

TEST(DataClockGuardTest, SensorsThatKeepComingFromThePastRebase) {
  DataClockGuard guard(Duration::Seconds(5.0), 3);
  guard.OnSensorSample(At(500.0));
  EXPECT_FALSE(guard.OnFarPastSample(At(1.0)));
  EXPECT_FALSE(guard.OnFarPastSample(At(0.5))) << "going back: a stray, the run starts over";
  EXPECT_FALSE(guard.OnFarPastSample(At(0.6)));
  EXPECT_TRUE(guard.OnFarPastSample(At(0.7)));
  guard.Rebase(At(0.7));
  EXPECT_EQ(guard.rebases(), 1u);
  EXPECT_TRUE(guard.AcceptTick(At(0.8)));
  EXPECT_FALSE(guard.AcceptTick(At(500.0)));
}

TEST(DataClockGuardTest, ATakenSampleEndsTheRun) {
  DataClockGuard guard(Duration::Seconds(5.0), 2);
  guard.OnSensorSample(At(500.0));
  EXPECT_FALSE(guard.OnFarPastSample(At(1.0)));
  guard.OnSensorSample(At(500.1));
  EXPECT_FALSE(guard.OnFarPastSample(At(1.1)));
}

}  // namespace
}  // namespace mrslam
