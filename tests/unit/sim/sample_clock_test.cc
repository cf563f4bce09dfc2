#include "common/sim/sample_clock.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mrslam::sim {
namespace {

class SampleClockTest : public ::testing::Test {
 protected:
  static constexpr int kSamples = 20000;
  std::mt19937_64 rng_{42};
};

TEST_F(SampleClockTest, IntervalsStayWithinTheJitterBoundsAndAverageThePeriod) {
  SampleTiming timing;
  timing.period = Duration::Milliseconds(100);
  timing.jitter = Duration::Milliseconds(10);
  const Time start = Time::FromNanoseconds(5000000000LL);
  SampleClock clock(timing, start, rng_);
  EXPECT_GE(clock.next(), start);
  EXPECT_LE(clock.next(), start + timing.period);
  Time last = clock.Pop().stamp;
  double sum = 0.0, min_s = 1e9, max_s = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const SampleClock::Tick tick = clock.Pop();
    EXPECT_TRUE(tick.delivered);
    EXPECT_EQ(tick.stamp.ns() % 1000, 0) << "stamps are whole microseconds";
    const double dt = SecondsBetween(last, tick.stamp);
    sum += dt;
    min_s = std::min(min_s, dt);
    max_s = std::max(max_s, dt);
    last = tick.stamp;
  }
  EXPECT_GE(min_s, 0.090);
  EXPECT_LE(max_s, 0.110);
  // Uniform jitter: both bounds are approached, and the mean is the period within 4
  // standard errors (sd of U(-10, 10) ms is 5.77 ms).
  EXPECT_LT(min_s, 0.0905);
  EXPECT_GT(max_s, 0.1095);
  const double mean_tolerance = 4.0 * 0.00577 / std::sqrt(kSamples);
  EXPECT_NEAR(sum / kSamples, 0.100, mean_tolerance);
}

TEST_F(SampleClockTest, DropsSamplesAtTheConfiguredRate) {
  SampleTiming timing;
  timing.period = Duration::Milliseconds(20);
  timing.drop_probability = 0.1;
  SampleClock clock(timing, Time(), rng_);
  int dropped = 0;
  for (int i = 0; i < kSamples; ++i) dropped += clock.Pop().delivered ? 0 : 1;
  // Binomial(20000, 0.1): sd = 42.4; allow 5 sd.
  EXPECT_NEAR(dropped, 0.1 * kSamples, 5.0 * std::sqrt(kSamples * 0.1 * 0.9));
}

TEST_F(SampleClockTest, IsSilentDuringAnOutageAndOnlyThen) {
  SampleTiming timing;
  timing.period = Duration::Milliseconds(100);
  timing.jitter = Duration::Milliseconds(5);
  const Time begin = Time::FromNanoseconds(0) + Duration::Milliseconds(3000);
  const Time end = begin + Duration::Milliseconds(2000);
  timing.outages = {{begin, end}};
  SampleClock clock(timing, Time(), rng_);
  int silenced = 0;
  for (int i = 0; i < 100; ++i) {
    const SampleClock::Tick tick = clock.Pop();
    const bool inside = tick.stamp >= begin && tick.stamp < end;
    EXPECT_EQ(tick.in_outage, inside);
    EXPECT_EQ(tick.delivered, !inside);
    silenced += inside ? 1 : 0;
  }
  EXPECT_GE(silenced, 19);  // 2 s at 100 +- 5 ms
  EXPECT_LE(silenced, 21);
}

TEST_F(SampleClockTest, SameSeedGivesTheSameStampsAndOtherSeedsDoNot) {
  SampleTiming timing;
  timing.period = Duration::Milliseconds(400);
  timing.jitter = Duration::Milliseconds(20);
  std::mt19937_64 a(7), b(7), c(8);
  SampleClock ca(timing, Time(), a), cb(timing, Time(), b), cc(timing, Time(), c);
  bool differs = false;
  for (int i = 0; i < 50; ++i) {
    const Time ta = ca.Pop().stamp;
    EXPECT_EQ(ta, cb.Pop().stamp);
    differs |= ta != cc.Pop().stamp;
  }
  EXPECT_TRUE(differs);
}

TEST_F(SampleClockTest, RejectsJitterAsLargeAsThePeriod) {
  TimingOptions proto;
  proto.set_period_s(0.1);
  proto.set_jitter_s(0.1);
  SampleTiming timing;
  EXPECT_FALSE(
      TimingFromProto(&proto, Duration::Milliseconds(100), Duration::Zero(), Time(), &timing).ok());
  proto.set_jitter_s(0.01);
  Outage* outage = proto.add_outage();
  outage->set_start_s(10);
  outage->set_duration_s(2.5);
  ASSERT_TRUE(TimingFromProto(&proto, Duration::Milliseconds(1), Duration::Zero(),
                              Time::FromNanoseconds(1000000000), &timing)
                  .ok());
  EXPECT_EQ(timing.period, Duration::Milliseconds(100));
  ASSERT_EQ(timing.outages.size(), 1u);
  EXPECT_EQ(timing.outages[0].first, Time::FromNanoseconds(11000000000LL));
  EXPECT_EQ(timing.outages[0].second, Time::FromNanoseconds(13500000000LL));
}

}  // namespace
}  // namespace mrslam::sim
