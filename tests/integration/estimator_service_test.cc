// The estimator service driven in-process, as nav2 tests its nodes: a real participant on
// the test's own domain, the test writing the inputs and deciding when the service spins.

#include "services/estimator/estimator_service.h"

#include <gtest/gtest.h>

#include <thread>

#include "common/config/options_loader.h"
#include "common/dds/conversions.h"
#include "common/estimator/estimator_config.h"
#include "tests/support/service_processes.h"
#include "tests/support/test_domains.h"

namespace mrslam {
namespace {

EstimatorServiceOptions ShippedOptions(int domain) {
  EstimatorServiceOptions options;
  const std::string path = testing::DeployConfig("estimator");
  EXPECT_TRUE(LoadOptionsFile(path, &options).ok());
  EXPECT_TRUE(ResolveFastSlamFile(ConfigDirectory(path), options.mutable_estimator()).ok());
  options.mutable_dds()->set_domain_id(domain);
  options.mutable_dds()->set_cyclone_config(testing::LoopbackConfig());
  return options;
}

// A starved estimator (descheduled while a replay ran on) wakes to a backlog of reliable
// samples and, the clock being best effort and keep last 1, to the newest clock tick only.
// Every sample is taken: none is "from the future" of a clock that only lagged.
TEST(EstimatorServiceTest, AWakeWithABacklogOfSamplesAndTheNewestClockTickLosesNothing) {
  constexpr int kDomain = testing::kEstimatorInProcessDomain;
  const EstimatorServiceOptions options = ShippedOptions(kDomain);
  dds::Participant participant(kDomain, testing::LoopbackConfig());
  EstimatorService service(options, participant);

  dds::Participant peer(kDomain, testing::LoopbackConfig());
  dds::Topic<mrslam_WheelOdometry> odometry_topic(peer, dds::topics::kOdometry);
  dds::Topic<mrslam_Clock> clock_topic(peer, dds::topics::kClock);
  dds::Writer<mrslam_WheelOdometry> odometry(peer, odometry_topic);
  dds::Writer<mrslam_Clock> clock(peer, clock_topic);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while ((odometry.MatchedReaders() == 0 || clock.MatchedReaders() == 0) &&
         std::chrono::steady_clock::now() < until) {
    service.SpinOnce(Duration::Milliseconds(20));
  }
  ASSERT_GT(odometry.MatchedReaders(), 0u);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the service matched too
  // The data time the service has reached before it starves.
  const Time t0 = Time::FromSeconds(100.0);
  {
    ClockTick tick;
    tick.stamp = t0 - Duration::Milliseconds(10);
    mrslam_Clock c;
    dds::ToIdl(tick, "wheelchair", &c);
    ASSERT_TRUE(clock.Write(c).ok());
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  service.SpinOnce(Duration::Milliseconds(50));
  ASSERT_EQ(service.inputs().input("mrslam/clock").received, 1u);

  // 8 s of data while the service does not spin: odometry every 0.1 s, a clock tick
  // before each sample (as the acquisition publishes them).
  for (int k = 0; k <= 80; ++k) {
    const Time t = t0 + Duration::Milliseconds(100 * k);
    ClockTick tick;
    tick.stamp = t;
    tick.seq = k + 1;
    mrslam_Clock c;
    dds::ToIdl(tick, "wheelchair", &c);
    ASSERT_TRUE(clock.Write(c).ok());
    OdometrySample o;
    o.stamp = t;
    o.seq = k;
    o.velocity = Eigen::Vector2d(0.3, 0.0);
    mrslam_WheelOdometry m;
    dds::ToIdl(o, "wheelchair", &m);
    ASSERT_TRUE(odometry.Write(m).ok());
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));  // all delivered, not taken
  for (int i = 0; i < 5; ++i) service.SpinOnce(Duration::Milliseconds(20));

  const InputHealth& taken = service.inputs().input("mrslam/odometry");
  EXPECT_EQ(taken.received, 81u);
  EXPECT_EQ(taken.dropped_samples, 0u);
  EXPECT_EQ(service.inputs().lost("mrslam/odometry"), 0u);
}

// What a stranger on the domain did before there was DDS Security (issue #19): a clock an
// hour ahead, odometry at 50 m/s and 20 rad/s, lines 10 km away. None of it is taken, each
// is counted, and the real data goes on being fused.
TEST(EstimatorServiceTest, AForgedClockAndImplausibleInputsAreRefusedAndRealDataGoesOn) {
  constexpr int kDomain = testing::kForgedInputsDomain;
  const EstimatorServiceOptions options = ShippedOptions(kDomain);
  dds::Participant participant(kDomain, testing::LoopbackConfig());
  EstimatorService service(options, participant);

  dds::Participant peer(kDomain, testing::LoopbackConfig());
  dds::Topic<mrslam_WheelOdometry> odometry_topic(peer, dds::topics::kOdometry);
  dds::Topic<mrslam_Clock> clock_topic(peer, dds::topics::kClock);
  dds::Topic<mrslam_LineScan> lines_topic(peer, dds::topics::kLines);
  dds::Writer<mrslam_WheelOdometry> odometry(peer, odometry_topic);
  dds::Writer<mrslam_Clock> clock(peer, clock_topic);
  dds::Writer<mrslam_LineScan> lines(peer, lines_topic);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while ((odometry.MatchedReaders() == 0 || clock.MatchedReaders() == 0 ||
          lines.MatchedReaders() == 0) &&
         std::chrono::steady_clock::now() < until) {
    service.SpinOnce(Duration::Milliseconds(20));
  }
  ASSERT_GT(lines.MatchedReaders(), 0u);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));

  uint64_t odometry_seq = 0, clock_seq = 0;
  auto tick = [&](Time t) {
    ClockTick c;
    c.stamp = t;
    c.seq = clock_seq++;
    mrslam_Clock m;
    dds::ToIdl(c, "wheelchair", &m);
    ASSERT_TRUE(clock.Write(m).ok());
  };
  auto drive = [&](Time t, double v, double w) {
    OdometrySample o;
    o.stamp = t;
    o.seq = odometry_seq++;
    o.velocity = Eigen::Vector2d(v, w);
    mrslam_WheelOdometry m;
    dds::ToIdl(o, "wheelchair", &m);
    ASSERT_TRUE(odometry.Write(m).ok());
  };
  auto spin = [&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (int i = 0; i < 3; ++i) service.SpinOnce(Duration::Milliseconds(10));
  };
  const Time t0 = Time::FromSeconds(100.0);
  int real = 0;
  for (int k = 0; k < 20; ++k, ++real) {
    tick(t0 + Duration::Milliseconds(100 * k));
    drive(t0 + Duration::Milliseconds(100 * k), 0.3, 0.0);
    if (k % 5 == 4) spin();
  }
  // The forgeries: a clock an hour ahead, then impossible motion and far walls.
  tick(t0 + Duration::Seconds(3600.0));
  spin();
  for (int k = 0; k < 5; ++k) drive(t0 + Duration::Milliseconds(2000 + 10 * k), 50.0, 20.0);
  LineScan far;
  far.stamp = t0 + Duration::Milliseconds(2050);
  LineFeature wall;
  wall.rho = 10000.0;
  wall.first_point = Eigen::Vector2d(10000.0, -1.0);
  wall.last_point = Eigen::Vector2d(10000.0, 1.0);
  wall.n_points = 20;
  far.lines = {wall};
  mrslam_LineScan far_msg;
  std::vector<mrslam_LineSegment> storage;
  dds::ToIdl(far, "wheelchair", &storage, &far_msg);
  ASSERT_TRUE(lines.Write(far_msg).ok());
  spin();
  // The real data goes on after the forgeries.
  for (int k = 21; k < 40; ++k, ++real) {
    tick(t0 + Duration::Milliseconds(100 * k));
    drive(t0 + Duration::Milliseconds(100 * k), 0.3, 0.0);
    if (k % 5 == 4) spin();
  }
  spin();

  const InputHealth& taken = service.inputs().input("mrslam/odometry");
  EXPECT_EQ(taken.received, static_cast<uint64_t>(real)) << "a real sample was refused";
  EXPECT_EQ(taken.dropped_samples, 5u) << "the impossible motion was taken";
  EXPECT_EQ(service.inputs().input("mrslam/lines").dropped_samples, 1u);
  EXPECT_EQ(service.implausible_samples(), 6u);
  EXPECT_EQ(service.clock_guard().clock_jumps(), 1u);
  ASSERT_TRUE(service.clock_guard().last_jump_lead());
  EXPECT_GT(service.clock_guard().last_jump_lead()->seconds(), 3590.0);
}

// A replay started over (or a sensor clock reset): after a run of samples from the far
// past, the estimator starts again at their time instead of refusing them for good.
TEST(EstimatorServiceTest, SensorsWhoseTimeJumpsBackAreFollowedAfterARun) {
  constexpr int kDomain = testing::kForgedInputsDomain + 1;
  const EstimatorServiceOptions options = ShippedOptions(kDomain);
  dds::Participant participant(kDomain, testing::LoopbackConfig());
  EstimatorService service(options, participant);
  dds::Participant peer(kDomain, testing::LoopbackConfig());
  dds::Topic<mrslam_WheelOdometry> odometry_topic(peer, dds::topics::kOdometry);
  dds::Topic<mrslam_Clock> clock_topic(peer, dds::topics::kClock);
  dds::Writer<mrslam_WheelOdometry> odometry(peer, odometry_topic);
  dds::Writer<mrslam_Clock> clock(peer, clock_topic);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while ((odometry.MatchedReaders() == 0 || clock.MatchedReaders() == 0) &&
         std::chrono::steady_clock::now() < until) {
    service.SpinOnce(Duration::Milliseconds(20));
  }
  ASSERT_GT(clock.MatchedReaders(), 0u);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  uint64_t seq = 0;
  auto sample = [&](double t) {
    ClockTick c;
    c.stamp = Time::FromSeconds(t);
    c.seq = seq;
    mrslam_Clock cm;
    dds::ToIdl(c, "wheelchair", &cm);
    ASSERT_TRUE(clock.Write(cm).ok());
    OdometrySample o;
    o.stamp = Time::FromSeconds(t);
    o.seq = seq++;
    o.velocity = Eigen::Vector2d(0.3, 0.0);
    mrslam_WheelOdometry m;
    dds::ToIdl(o, "wheelchair", &m);
    ASSERT_TRUE(odometry.Write(m).ok());
  };
  auto spin = [&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (int i = 0; i < 3; ++i) service.SpinOnce(Duration::Milliseconds(10));
  };
  for (int k = 0; k < 10; ++k) sample(500.0 + 0.1 * k);
  spin();
  const int run = options.rebase_after_samples();
  for (int k = 0; k < run + 10; ++k) {
    sample(1.0 + 0.1 * k);
    if (k % 5 == 4) spin();
  }
  spin();
  EXPECT_EQ(service.clock_guard().rebases(), 1u);
  const InputHealth& taken = service.inputs().input("mrslam/odometry");
  EXPECT_EQ(taken.dropped_samples, static_cast<uint32_t>(run)) << "only the run was refused";
  EXPECT_EQ(taken.received, 10u + 10u);
}

}  // namespace
}  // namespace mrslam
