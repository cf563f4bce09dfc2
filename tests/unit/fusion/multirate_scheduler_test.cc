#include "common/fusion/multirate_scheduler.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/options_loader.h"

namespace mrslam {
namespace {

using ::testing::HasSubstr;

Time Ms(int64_t ms) { return Time::FromNanoseconds(ms * 1000000); }
Time Us(int64_t us) { return Time::FromNanoseconds(us * 1000); }

// Records every call as text, so that runs can be compared call for call.
class RecordingFilter : public MultirateFilter {
 public:
  struct Call {
    bool is_update = false;
    Time from, to;  // predictions
    std::vector<HeldInput> inputs;
    int stream = -1;  // updates
    Time stamp;
  };
  void Predict(Time from, Time to, const std::vector<HeldInput>& inputs) override {
    Call c;
    c.from = from;
    c.to = to;
    c.inputs = inputs;
    calls.push_back(c);
    std::ostringstream os;
    os << "P " << from.ns() << " " << to.ns();
    for (const HeldInput& in : inputs) {
      os << " [" << HoldStatusName(in.status);
      for (int i = 0; i < in.value.size(); ++i) os << " " << in.value(i);
      os << "]";
    }
    log.push_back(os.str());
  }
  void Update(int stream, const LineScan& scan) override {
    Call c;
    c.is_update = true;
    c.stream = stream;
    c.stamp = scan.stamp;
    calls.push_back(c);
    log.push_back("U " + std::to_string(stream) + " " + std::to_string(scan.stamp.ns()) + " " +
                  std::to_string(scan.lines.size()));
  }
  std::vector<Call> calls;
  std::vector<std::string> log;
};

class MultirateSchedulerTest : public ::testing::Test {
 protected:
  void Make(const SchedulerOptions& options) {
    Status status;
    scheduler_ = MultirateScheduler::Create(options, &filter_, &status);
    ASSERT_TRUE(scheduler_.has_value()) << status.message();
    odometry_ = *scheduler_->AddInputStream("odometry", 2, &status);
    lines_ = *scheduler_->AddMeasurementStream("lines", &status);
  }
  static LineScan Scan(Time stamp, uint64_t seq, int n_lines = 1) {
    LineScan scan;
    scan.stamp = stamp;
    scan.seq = seq;
    scan.lines.resize(n_lines);
    return scan;
  }
  SchedulerOptions options_;
  RecordingFilter filter_;
  std::optional<MultirateScheduler> scheduler_;
  int odometry_ = -1, lines_ = -1;
};

TEST_F(MultirateSchedulerTest, PredictionsNeverMoreThanTsApartWhenInputsStop) {
  options_.set_prediction_period_s(0.1);
  options_.set_max_lag_s(0.2);
  options_.mutable_input_hold()->set_max_horizon_s(0.5);
  Make(options_);
  for (int k = 0; k <= 10; ++k) {
    ASSERT_TRUE(
        scheduler_->AddInput(odometry_, Ms(100 * k + 3 * (k % 3)), k, Eigen::Vector2d(0.5, 0.1 * k))
            .ok());
  }
  scheduler_->AdvanceTo(Ms(5000));  // inputs stopped; data time goes on
  ASSERT_FALSE(filter_.calls.empty());
  const Duration ts = Duration::Milliseconds(100);
  Time previous = filter_.calls.front().from;
  for (const RecordingFilter::Call& c : filter_.calls) {
    ASSERT_FALSE(c.is_update);
    EXPECT_EQ(c.from, previous);  // contiguous
    EXPECT_LE(c.to - c.from, ts);
    EXPECT_GT(c.to, c.from);
    previous = c.to;
  }
  // Released up to 5 s - lag, on the Ts grid from the last input at 1.003 s.
  EXPECT_EQ(*scheduler_->filter_time(), Ms(4703));
  EXPECT_LE(scheduler_->stats().longest_prediction_step, ts);
  // Past the hold's horizon the input stops being extrapolated, and says so.
  EXPECT_EQ(filter_.calls.back().inputs[0].status, HoldStatus::kHorizonExceeded);
}

TEST_F(MultirateSchedulerTest, UpdateIsFusedAtTheMeasurementStamp) {
  options_.set_prediction_period_s(0.1);
  Make(options_);
  for (int k = 0; k <= 10; ++k) {
    ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(100 * k), k, Eigen::Vector2d(1.0, 0.0)).ok());
    if (k == 4) {
      ASSERT_TRUE(scheduler_->AddMeasurement(lines_, Scan(Ms(437), 1)).ok());
    }
  }
  scheduler_->Flush();
  auto update = std::find_if(filter_.calls.begin(), filter_.calls.end(),
                             [](const RecordingFilter::Call& c) { return c.is_update; });
  ASSERT_NE(update, filter_.calls.end());
  EXPECT_EQ(update->stamp, Ms(437));
  ASSERT_NE(update, filter_.calls.begin());
  const RecordingFilter::Call& before = *(update - 1);
  EXPECT_FALSE(before.is_update);
  EXPECT_EQ(before.from, Ms(400));
  EXPECT_EQ(before.to, Ms(437));  // predicted to the scan's own stamp
  EXPECT_EQ((update + 1)->from, Ms(437));
  EXPECT_EQ((update + 1)->to, Ms(500));
}

TEST_F(MultirateSchedulerTest, EachStepUsesTheHoldAtItsMidpointBeforeTheNewSampleEntersIt) {
  options_.mutable_input_hold()->set_primitive(HoldOptions::LAGRANGE);
  options_.mutable_input_hold()->set_order(1);
  options_.set_prediction_period_s(1.0);
  Make(options_);
  // v = t: samples at 0 and 0.2 s; the step [0.2, 0.3] before the sample at 0.3 uses the
  // FOH extrapolation at 0.25 s, i.e. 0.25.
  ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(0), 0, Eigen::Vector2d(0.0, 0.0)).ok());
  ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(200), 1, Eigen::Vector2d(0.2, 0.0)).ok());
  ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(300), 2, Eigen::Vector2d(9.0, 0.0)).ok());
  scheduler_->Flush();
  ASSERT_EQ(filter_.calls.size(), 2u);
  EXPECT_EQ(filter_.calls[1].from, Ms(200));
  EXPECT_EQ(filter_.calls[1].to, Ms(300));
  EXPECT_NEAR(filter_.calls[1].inputs[0].value(0), 0.25, 1e-12);
  EXPECT_EQ(filter_.calls[1].inputs[0].status, HoldStatus::kExtrapolated);
}

// Three streams at their own rates with jitter: odometry ~100 ms, gyro ~20 ms, lines
// ~400 ms. Each sample arrives after a random delay below the lag (lines later: their
// extraction takes time).
struct Sample {
  int stream;  // 0 odometry, 1 gyro, 2 lines
  Time stamp;
  uint64_t seq;
  double value;
  Time arrival;
};

std::vector<Sample> MakeSamples(std::mt19937_64& rng, Duration max_delay, bool in_order) {
  std::vector<Sample> samples;
  std::uniform_int_distribution<int64_t> jitter_us(-8000, 8000);
  std::uniform_int_distribution<int64_t> delay_us(0, max_delay.ns() / 1000 - 1);
  const int64_t periods_us[3] = {100000, 20000, 400000};
  for (int stream = 0; stream < 3; ++stream) {
    Time last_arrival = Time::Min();
    uint64_t seq = 0;
    for (int64_t t = 1000 + stream * 777; t < 3000000; t += periods_us[stream]) {
      Sample s;
      s.stream = stream;
      s.stamp = Us(t + jitter_us(rng));
      s.seq = seq++;
      s.value = std::sin(1e-6 * t * (stream + 1));
      s.arrival = s.stamp + Duration::Microseconds(delay_us(rng));
      // In-order streams: a sample never overtakes the previous one of its stream.
      if (in_order && s.arrival < last_arrival) s.arrival = last_arrival;
      last_arrival = s.arrival;
      samples.push_back(s);
    }
  }
  return samples;
}

std::vector<std::string> RunScheduler(const SchedulerOptions& options, std::vector<Sample> samples,
                                      bool sort_by_arrival,
                                      MultirateScheduler::Stats* stats = nullptr) {
  if (sort_by_arrival) {
    std::stable_sort(samples.begin(), samples.end(),
                     [](const Sample& a, const Sample& b) { return a.arrival < b.arrival; });
  } else {
    std::sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) {
      return a.stamp != b.stamp ? a.stamp < b.stamp : a.stream < b.stream;
    });
  }
  RecordingFilter filter;
  Status status;
  std::optional<MultirateScheduler> scheduler =
      MultirateScheduler::Create(options, &filter, &status);
  EXPECT_TRUE(scheduler.has_value()) << status.message();
  const int odometry = *scheduler->AddInputStream("odometry", 2, &status);
  const int gyro = *scheduler->AddInputStream("gyro", 1, &status);
  const int lines = *scheduler->AddMeasurementStream("lines", &status);
  for (const Sample& s : samples) {
    Status added;
    if (s.stream == 0) {
      added = scheduler->AddInput(odometry, s.stamp, s.seq, Eigen::Vector2d(s.value, -s.value));
    } else if (s.stream == 1) {
      added = scheduler->AddInput(gyro, s.stamp, s.seq, Eigen::VectorXd::Constant(1, s.value));
    } else {
      LineScan scan;
      scan.stamp = s.stamp;
      scan.seq = s.seq;
      added = scheduler->AddMeasurement(lines, scan);
    }
    EXPECT_TRUE(added.ok()) << added.message();
  }
  scheduler->Flush();
  if (stats) *stats = scheduler->stats();
  return filter.log;
}

TEST_F(MultirateSchedulerTest, SameCallsWhateverTheArrivalOrderWithinTheLagWindow) {
  for (bool in_order : {false, true}) {
    SchedulerOptions options;
    options.set_max_lag_s(0.25);
    options.set_prediction_period_s(0.05);
    options.set_streams_in_order(in_order);
    options.mutable_input_hold()->set_primitive(HoldOptions::LAGRANGE);
    options.mutable_input_hold()->set_order(2);
    std::mt19937_64 rng(2008);
    const std::vector<Sample> base = MakeSamples(rng, Duration::Milliseconds(250), in_order);
    const std::vector<std::string> reference =
        RunScheduler(options, base, /*sort_by_arrival=*/false);
    ASSERT_GT(reference.size(), 100u);
    for (int trial = 0; trial < 5; ++trial) {
      // Same stamps and values, new arrival delays.
      std::vector<Sample> shuffled = base;
      std::uniform_int_distribution<int64_t> delay_us(0, 249999);
      Time last[3] = {Time::Min(), Time::Min(), Time::Min()};
      for (Sample& s : shuffled) {
        s.arrival = s.stamp + Duration::Microseconds(delay_us(rng));
        if (in_order) {
          s.arrival = std::max(s.arrival, last[s.stream]);
          last[s.stream] = s.arrival;
        }
      }
      MultirateScheduler::Stats stats;
      const std::vector<std::string> got = RunScheduler(options, shuffled, true, &stats);
      EXPECT_EQ(got, reference) << "in_order " << in_order << " trial " << trial;
      for (const MultirateScheduler::StreamStats& s : stats.streams) EXPECT_EQ(s.late, 0u);
    }
  }
}

TEST_F(MultirateSchedulerTest, LateSamplesAreDroppedAndCounted) {
  options_.set_max_lag_s(0.1);
  Make(options_);
  for (int k = 0; k <= 10; ++k) {
    ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(100 * k), k, Eigen::Vector2d(1.0, 0.0)).ok());
  }
  ASSERT_EQ(*scheduler_->filter_time(), Ms(900));
  const size_t calls = filter_.calls.size();
  const Status late = scheduler_->AddMeasurement(lines_, Scan(Ms(450), 7));
  EXPECT_FALSE(late.ok());
  EXPECT_THAT(late.message(), HasSubstr("late"));
  EXPECT_EQ(scheduler_->stats().streams[lines_].late, 1u);
  EXPECT_EQ(filter_.calls.size(), calls);  // nothing happened
  // After the filter time it is fused even though it came late relative to the lag.
  EXPECT_TRUE(scheduler_->AddMeasurement(lines_, Scan(Ms(950), 8)).ok());
  scheduler_->Flush();
  EXPECT_EQ(scheduler_->stats().updates, 1u);
}

TEST_F(MultirateSchedulerTest, DuplicateSamplesAreDroppedAndCounted) {
  Make(options_);
  ASSERT_TRUE(scheduler_->AddMeasurement(lines_, Scan(Ms(100), 1)).ok());
  ASSERT_TRUE(scheduler_->AddMeasurement(lines_, Scan(Ms(100), 1)).ok());  // still queued
  scheduler_->Flush();
  EXPECT_EQ(scheduler_->stats().updates, 1u);
  EXPECT_EQ(scheduler_->stats().streams[lines_].duplicates, 1u);
  EXPECT_FALSE(scheduler_->AddMeasurement(lines_, Scan(Ms(100), 1)).ok());
  EXPECT_EQ(scheduler_->stats().streams[lines_].duplicates, 2u);
}

TEST_F(MultirateSchedulerTest, WaitsForTheSlowerStreamUpToTheLag) {
  options_.set_max_lag_s(0.5);
  options_.set_streams_in_order(true);
  Make(options_);
  for (int k = 0; k <= 4; ++k) {
    ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(100 * k), k, Eigen::Vector2d(1.0, 0.0)).ok());
  }
  // The lines stream has not spoken: nothing is released before 0.4 s - 0.5 s.
  EXPECT_FALSE(scheduler_->filter_time().has_value());
  EXPECT_EQ(scheduler_->queued(), 5u);
  // A scan stamped 0.25 s arrives late in wall time but within the lag: fused in order.
  ASSERT_TRUE(scheduler_->AddMeasurement(lines_, Scan(Ms(250), 1)).ok());
  // Now both streams have spoken: everything up to the scan is released at once (the
  // scan does not wait for its own stream's next sample), the odometry after it is not.
  EXPECT_EQ(*scheduler_->filter_time(), Ms(250));
  EXPECT_EQ(scheduler_->stats().updates, 1u);
  scheduler_->Flush();
  std::vector<std::string> expected = {"P 0 100000000",         "P 100000000 200000000",
                                       "P 200000000 250000000", "U 1 250000000 1",
                                       "P 250000000 300000000", "P 300000000 400000000"};
  ASSERT_EQ(filter_.log.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_THAT(filter_.log[i], HasSubstr(expected[i])) << i;
  }
}

TEST_F(MultirateSchedulerTest, AnInputsHoldIsReplacedOnlyBeforeItsFirstSample) {
  Make(options_);  // the default hold: lagrange1
  HoldOptions zoh;
  zoh.set_primitive(HoldOptions::ZOH);
  zoh.set_order(0);
  ASSERT_TRUE(scheduler_->SetInputHold(odometry_, zoh).ok());
  EXPECT_EQ(scheduler_->hold(odometry_).config().primitive, HoldPrimitive::kZoh);
  EXPECT_FALSE(scheduler_->SetInputHold(lines_, zoh).ok());  // not an input
  ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(0), 0, Eigen::Vector2d(1.0, 0.0)).ok());
  const Status late = scheduler_->SetInputHold(odometry_, HoldOptions());
  EXPECT_FALSE(late.ok());
  EXPECT_THAT(late.message(), HasSubstr("before its first sample"));
  EXPECT_EQ(scheduler_->hold(odometry_).config().primitive, HoldPrimitive::kZoh);
}

TEST_F(MultirateSchedulerTest, ARaisedLagKeepsTheClockFromPassingASlowInput) {
  options_.set_max_lag_s(0.5);
  Make(options_);
  ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(0), 0, Eigen::Vector2d(1.0, 0.0)).ok());
  scheduler_->RaiseMaxLag(Duration::Seconds(2.0));
  scheduler_->RaiseMaxLag(Duration::Seconds(1.0));  // never lowered
  EXPECT_EQ(scheduler_->max_lag(), Duration::Seconds(2.0));
  // The data clock at 1.5 s: with the 0.5 s lag the filter would be predicted to 1.0 s and
  // an input stamped 0.8 s (known only now, as a pose increment is) would be late.
  scheduler_->AdvanceTo(Ms(1500));
  ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(800), 1, Eigen::Vector2d(2.0, 0.0)).ok());
  EXPECT_EQ(scheduler_->stats().streams[odometry_].late_held, 0u);
  scheduler_->AdvanceTo(Ms(3000));
  EXPECT_EQ(*scheduler_->filter_time(), Ms(1000));
}

TEST_F(MultirateSchedulerTest, AScanDoesNotWaitForItsOwnStreamsNextSample) {
  options_.set_max_lag_s(10.0);
  options_.set_streams_in_order(true);
  Make(options_);
  ASSERT_TRUE(scheduler_->AddMeasurement(lines_, Scan(Ms(100), 1)).ok());
  ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(50), 0, Eigen::Vector2d(1.0, 0.0)).ok());
  EXPECT_EQ(scheduler_->stats().updates, 0u);  // the odometry may still deliver before 0.1 s
  ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(150), 1, Eigen::Vector2d(1.0, 0.0)).ok());
  EXPECT_EQ(scheduler_->stats().updates, 1u);  // not waiting for the scan at 0.5 s
  EXPECT_EQ(*scheduler_->filter_time(), Ms(100));
  // Same stamp on two streams: the smaller stream id sorts first and need not wait; the
  // scan waits, since the odometry may deliver a second sample at 0.3 s.
  ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(300), 2, Eigen::Vector2d(1.0, 0.0)).ok());
  ASSERT_TRUE(scheduler_->AddMeasurement(lines_, Scan(Ms(300), 2)).ok());
  EXPECT_EQ(*scheduler_->filter_time(), Ms(300));
  EXPECT_EQ(scheduler_->stats().updates, 1u);
  ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(301), 3, Eigen::Vector2d(1.0, 0.0)).ok());
  EXPECT_EQ(scheduler_->stats().updates, 2u);
}

TEST_F(MultirateSchedulerTest, AStreamNeverHeardFromIsNotWaitedOnAfterTheGrace) {
  options_.set_max_lag_s(100.0);
  options_.set_streams_in_order(true);
  options_.set_unheard_stream_grace_s(1.0);
  Status status;
  scheduler_ = MultirateScheduler::Create(options_, &filter_, &status);
  ASSERT_TRUE(scheduler_.has_value());
  odometry_ = *scheduler_->AddInputStream("odometry", 2, &status);
  ASSERT_TRUE(scheduler_->AddInputStream("gyro", 1, &status).has_value());  // never speaks
  lines_ = *scheduler_->AddMeasurementStream("lines", &status);
  for (int k = 0; k <= 10; ++k) {
    ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(100 * k), k, Eigen::Vector2d(1.0, 0.0)).ok());
    if (k % 4 == 0) {
      ASSERT_TRUE(scheduler_->AddMeasurement(lines_, Scan(Ms(100 * k), k)).ok());
    }
  }
  // Within the first second the gyro might still start: everything waits.
  EXPECT_FALSE(scheduler_->filter_time().has_value());
  ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(1100), 11, Eigen::Vector2d(1.0, 0.0)).ok());
  // Past the grace it is not waited on: released up to the scan at 0.8 s and the odometry
  // before the lines' newest stamp, without the 100 s lag.
  EXPECT_EQ(scheduler_->stats().updates, 3u);
  EXPECT_EQ(*scheduler_->filter_time(), Ms(800));
}

TEST_F(MultirateSchedulerTest, ASlowLasersFirstScanIsWaitedForLongerThanAnInput) {
  // A 1.6 s laser: its first lines come after the inputs' grace of 1 s. They are waited
  // for (the measurements' grace), so the scan at 1.2 s is fused, not dropped as late.
  options_.set_max_lag_s(100.0);
  options_.set_streams_in_order(true);
  options_.set_unheard_stream_grace_s(1.0);
  options_.set_measurement_release(SchedulerOptions::ON_ARRIVAL);
  Make(options_);
  for (int k = 0; k <= 15; ++k) {
    ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(100 * k), k, Eigen::Vector2d(1.0, 0.0)).ok());
  }
  EXPECT_FALSE(scheduler_->filter_time().has_value());
  ASSERT_TRUE(scheduler_->AddMeasurement(lines_, Scan(Ms(1200), 1)).ok());
  EXPECT_EQ(scheduler_->stats().updates, 1u);
  EXPECT_EQ(*scheduler_->filter_time(), Ms(1200));
  // With the inputs' grace for every stream, the odometry had gone past it.
  options_.set_unheard_measurement_grace_s(1.0);
  Make(options_);
  for (int k = 0; k <= 15; ++k) {
    ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(100 * k), k, Eigen::Vector2d(1.0, 0.0)).ok());
  }
  EXPECT_FALSE(scheduler_->AddMeasurement(lines_, Scan(Ms(1200), 1)).ok());
  EXPECT_EQ(scheduler_->stats().updates, 0u);
}

TEST_F(MultirateSchedulerTest, OnArrivalFusesAScanAtOnceThroughTheHolds) {
  options_.set_max_lag_s(0.5);
  options_.set_prediction_period_s(1.0);
  options_.set_streams_in_order(true);
  options_.set_measurement_release(SchedulerOptions::ON_ARRIVAL);
  options_.mutable_input_hold()->set_primitive(HoldOptions::LAGRANGE);
  options_.mutable_input_hold()->set_order(1);
  Make(options_);
  // v = t at 0, 0.1, 0.2 s.
  for (int k = 0; k <= 2; ++k) {
    ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(100 * k), k, Eigen::Vector2d(0.1 * k, 0)).ok());
  }
  EXPECT_EQ(scheduler_->stats().updates, 0u);  // inputs still wait for the lines stream
  ASSERT_TRUE(scheduler_->AddMeasurement(lines_, Scan(Ms(250), 1)).ok());
  // Fused at once, although no odometry is newer than 0.25 s.
  EXPECT_EQ(scheduler_->stats().updates, 1u);
  EXPECT_EQ(*scheduler_->filter_time(), Ms(250));
  const RecordingFilter::Call& step = filter_.calls[filter_.calls.size() - 2];
  EXPECT_EQ(step.from, Ms(200));
  EXPECT_EQ(step.to, Ms(250));
  EXPECT_NEAR(step.inputs[0].value(0), 0.225, 1e-12);  // the FOH extrapolated to 0.225 s
  // The odometry sample at 0.24 s missed its step: it enters the hold for the next ones.
  EXPECT_TRUE(scheduler_->AddInput(odometry_, Ms(240), 3, Eigen::Vector2d(0.24, 0)).ok());
  EXPECT_EQ(scheduler_->stats().streams[odometry_].late_held, 1u);
  EXPECT_EQ(scheduler_->stats().streams[odometry_].late, 0u);
  EXPECT_EQ(scheduler_->hold(odometry_).newest_stamp(), Ms(240));
  // Older than the hold's newest sample: nothing to take, dropped and counted.
  EXPECT_FALSE(scheduler_->AddInput(odometry_, Ms(230), 4, Eigen::Vector2d(0.23, 0)).ok());
  EXPECT_EQ(scheduler_->stats().streams[odometry_].late, 1u);
  // A late scan is still refused.
  EXPECT_FALSE(scheduler_->AddMeasurement(lines_, Scan(Ms(245), 2)).ok());
  EXPECT_EQ(scheduler_->stats().streams[lines_].late, 1u);
}

// Pose increments as the estimator feeds them: the velocity of [t0, t1] is stamped t0 (a ZOH
// applies it over that interval) and known at t1, its raw sample's stamp.
TEST_F(MultirateSchedulerTest, OnArrivalWaitsForAnInputWithAWatermarkToReachTheScan) {
  options_.set_max_lag_s(5.0);
  options_.set_prediction_period_s(1.0);
  options_.set_measurement_release(SchedulerOptions::ON_ARRIVAL);
  options_.mutable_input_hold()->set_primitive(HoldOptions::ZOH);
  options_.mutable_input_hold()->set_order(0);
  Make(options_);
  // Raw samples at 0 and 0.2 s: the arc of [0, 0.2] at 1 m/s, known at 0.2 s.
  scheduler_->SetWatermark(odometry_, Ms(0));
  ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(0), 1, Eigen::Vector2d(1.0, 0)).ok());
  scheduler_->SetWatermark(odometry_, Ms(200));
  // A scan at 0.3 s: the motion of [0.2, 0.3] is known only with the raw sample after it.
  ASSERT_TRUE(scheduler_->AddMeasurement(lines_, Scan(Ms(300), 1)).ok());
  EXPECT_EQ(scheduler_->stats().updates, 0u);
  // The raw sample at 0.45 s brings the arc of [0.2, 0.45] at 3 m/s: now the scan is fused,
  // with it, as the ordered run would.
  ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(200), 2, Eigen::Vector2d(3.0, 0)).ok());
  EXPECT_EQ(scheduler_->stats().updates, 0u);
  scheduler_->SetWatermark(odometry_, Ms(450));
  EXPECT_EQ(scheduler_->stats().updates, 1u);
  const RecordingFilter::Call& step = filter_.calls[filter_.calls.size() - 2];
  EXPECT_EQ(step.from, Ms(200));
  EXPECT_EQ(step.to, Ms(300));
  EXPECT_EQ(step.inputs[0].value(0), 3.0);
  EXPECT_EQ(scheduler_->stats().streams[odometry_].late_held, 0u);
  // Without the watermark's wait the scan would have taken [0.2, 0.3] at the 1 m/s of the
  // interval before (what the deployed estimator did on fr079 before watermarks).
}

TEST_F(MultirateSchedulerTest, OnArrivalGivesTheOrderedCallsWhenSamplesComeInStampOrder) {
  SchedulerOptions options;
  options.set_max_lag_s(0.25);
  options.set_prediction_period_s(0.05);
  options.mutable_input_hold()->set_primitive(HoldOptions::LAGRANGE);
  options.mutable_input_hold()->set_order(2);
  std::mt19937_64 rng(7);
  const std::vector<Sample> samples = MakeSamples(rng, Duration::Milliseconds(250), true);
  const std::vector<std::string> ordered = RunScheduler(options, samples, false);
  options.set_measurement_release(SchedulerOptions::ON_ARRIVAL);
  EXPECT_EQ(RunScheduler(options, samples, false), ordered);
}

TEST_F(MultirateSchedulerTest, SingleRateModePredictsOnlyAtScansWithTheInputHeldByZoh) {
  options_.set_rate_mode(SchedulerOptions::SINGLE_RATE);
  options_.mutable_input_hold()->set_primitive(HoldOptions::LAGRANGE);  // forced to ZOH
  options_.mutable_input_hold()->set_order(2);
  options_.mutable_input_hold()->set_max_horizon_s(10.0);
  Make(options_);
  EXPECT_EQ(scheduler_->hold(odometry_).config().primitive, HoldPrimitive::kZoh);
  for (int k = 0; k <= 12; ++k) {
    ASSERT_TRUE(
        scheduler_->AddInput(odometry_, Ms(100 * k), k, Eigen::Vector2d(0.1 * k, 0.0)).ok());
    if (k % 4 == 0 && k > 0) {
      ASSERT_TRUE(scheduler_->AddMeasurement(lines_, Scan(Ms(100 * k), k / 4)).ok());
    }
  }
  scheduler_->Flush();
  // P [0, 0.4] with the input at 0, U, P [0.4, 0.8] with the input at 0.4, U, ...
  ASSERT_EQ(filter_.calls.size(), 6u);
  const double expected_v[3] = {0.0, 0.4, 0.8};
  for (int i = 0; i < 3; ++i) {
    const RecordingFilter::Call& p = filter_.calls[2 * i];
    ASSERT_FALSE(p.is_update);
    EXPECT_EQ(p.from, Ms(400 * i));
    EXPECT_EQ(p.to, Ms(400 * (i + 1)));
    EXPECT_NEAR(p.inputs[0].value(0), expected_v[i], 1e-12) << i;
    EXPECT_TRUE(filter_.calls[2 * i + 1].is_update);
  }
}

TEST_F(MultirateSchedulerTest, FirstEventMayBeAMeasurementAndInputsStartEmpty) {
  options_.set_prediction_period_s(0.1);
  Make(options_);
  ASSERT_TRUE(scheduler_->AddMeasurement(lines_, Scan(Ms(1000), 1)).ok());
  ASSERT_TRUE(scheduler_->AddMeasurement(lines_, Scan(Ms(1150), 2)).ok());
  scheduler_->Flush();
  ASSERT_EQ(filter_.calls.size(), 4u);
  EXPECT_TRUE(filter_.calls[0].is_update);
  EXPECT_EQ(filter_.calls[1].inputs[0].status, HoldStatus::kEmpty);
  EXPECT_EQ(filter_.calls[1].to, Ms(1100));
  EXPECT_EQ(filter_.calls[2].to, Ms(1150));
  EXPECT_TRUE(filter_.calls[3].is_update);
}

TEST_F(MultirateSchedulerTest, BadInputsAndLateRegistrationAreRefused) {
  Make(options_);
  EXPECT_FALSE(scheduler_->AddInput(odometry_, Ms(0), 0, Eigen::Vector3d(1, 2, 3)).ok());
  EXPECT_FALSE(scheduler_->AddInput(odometry_, Ms(0), 0, Eigen::Vector2d(NAN, 0)).ok());
  EXPECT_FALSE(scheduler_->AddInput(lines_, Ms(0), 0, Eigen::Vector2d(1, 0)).ok());
  EXPECT_FALSE(scheduler_->AddMeasurement(odometry_, Scan(Ms(0), 0)).ok());
  EXPECT_EQ(scheduler_->stats().streams[odometry_].rejected, 2u);
  ASSERT_TRUE(scheduler_->AddInput(odometry_, Ms(0), 0, Eigen::Vector2d(1, 0)).ok());
  Status status;
  EXPECT_FALSE(scheduler_->AddInputStream("gyro", 1, &status).has_value());
  EXPECT_THAT(status.message(), HasSubstr("before the first sample"));
}

TEST_F(MultirateSchedulerTest, InvalidOptionsNameTheField) {
  options_.set_prediction_period_s(0.0);
  Status status;
  EXPECT_FALSE(MultirateScheduler::Create(options_, &filter_, &status).has_value());
  EXPECT_THAT(status.message(), HasSubstr("prediction_period_s"));
  options_.set_prediction_period_s(0.1);
  options_.mutable_input_hold()->set_order(42);
  EXPECT_FALSE(MultirateScheduler::Create(options_, &filter_, &status).has_value());
  EXPECT_THAT(status.message(), HasSubstr("input_hold.order"));
}

TEST(CallbackFilterTest, SchedulerDrivesTheCallables) {
  Time last_to;
  int updates = 0;
  CallbackFilter filter([&](Time, Time to, const std::vector<HeldInput>&) { last_to = to; },
                        [&](int, const LineScan&) { ++updates; });
  Status status;
  std::optional<MultirateScheduler> scheduler =
      MultirateScheduler::Create(SchedulerOptions(), &filter, &status);
  ASSERT_TRUE(scheduler.has_value());
  const int lines = *scheduler->AddMeasurementStream("lines", &status);
  for (int k = 0; k < 3; ++k) {
    LineScan scan;
    scan.stamp = Ms(400 * k);
    scan.seq = k;
    ASSERT_TRUE(scheduler->AddMeasurement(lines, scan).ok());
  }
  scheduler->Flush();
  EXPECT_EQ(updates, 3);
  EXPECT_EQ(last_to, Ms(800));
}

TEST(SchedulerOptionsTest, DeployedTimingConfigLoadsAndIsValid) {
  SchedulerOptions options;
  const Status status =
      LoadOptionsFile(MRSLAM_SOURCE_DIR "/deploy/config/estimator_timing.pbtxt", &options);
  ASSERT_TRUE(status.ok()) << status.message();
  RecordingFilter filter;
  Status created;
  EXPECT_TRUE(MultirateScheduler::Create(options, &filter, &created).has_value())
      << created.message();
  EXPECT_EQ(options.input_hold().order(), 1);
}

}  // namespace
}  // namespace mrslam
