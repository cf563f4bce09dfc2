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
#include "tests/support/wall_world.h"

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

// The peer of an estimator under test: what the acquisition and the line extractor would
// publish, written when the test says.
class SensorPeer {
 public:
  SensorPeer(int domain, EstimatorService* service)
      : participant_(domain, testing::LoopbackConfig()),
        odometry_topic_(participant_, dds::topics::kOdometry),
        clock_topic_(participant_, dds::topics::kClock),
        lines_topic_(participant_, dds::topics::kLines),
        odometry_(participant_, odometry_topic_),
        clock_(participant_, clock_topic_),
        lines_(participant_, lines_topic_),
        service_(service) {}

  // Spins the service until it reads every writer of the peer, and a little longer, so
  // that the service has matched them too.
  bool Matched() {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(15);
    while ((odometry_.MatchedReaders() == 0 || clock_.MatchedReaders() == 0 ||
            lines_.MatchedReaders() == 0) &&
           std::chrono::steady_clock::now() < until) {
      service_->SpinOnce(Duration::Milliseconds(20));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    return lines_.MatchedReaders() > 0 && odometry_.MatchedReaders() > 0 &&
           clock_.MatchedReaders() > 0;
  }
  bool Tick(Time t, uint64_t seq) {
    ClockTick tick;
    tick.stamp = t;
    tick.seq = seq;
    mrslam_Clock m;
    dds::ToIdl(tick, "wheelchair", &m);
    return clock_.Write(m).ok();
  }
  // Odometry as a body velocity (v, w).
  bool Drive(Time t, uint64_t seq, double v, double w) {
    OdometrySample o;
    o.velocity = Eigen::Vector2d(v, w);
    return WriteOdometry(t, seq, &o);
  }
  // Odometry as an integrated pose only.
  bool DriveTo(Time t, uint64_t seq, const Pose2D& odom_from_robot) {
    OdometrySample o;
    o.odom_from_robot = odom_from_robot;
    return WriteOdometry(t, seq, &o);
  }
  bool See(const LineScan& scan) {
    std::vector<mrslam_LineSegment> storage;
    mrslam_LineScan m;
    dds::ToIdl(scan, "wheelchair", &storage, &m);
    return lines_.Write(m).ok();
  }
  bool WriteOdometry(Time t, uint64_t seq, OdometrySample* o) {
    o->stamp = t;
    o->seq = seq;
    mrslam_WheelOdometry m;
    dds::ToIdl(*o, "wheelchair", &m);
    return odometry_.Write(m).ok();
  }
  // Lets what was written arrive, then lets the service take it.
  void Spin() {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (int i = 0; i < 3; ++i) service_->SpinOnce(Duration::Milliseconds(10));
  }

 private:
  dds::Participant participant_;
  dds::Topic<mrslam_WheelOdometry> odometry_topic_;
  dds::Topic<mrslam_Clock> clock_topic_;
  dds::Topic<mrslam_LineScan> lines_topic_;
  dds::Writer<mrslam_WheelOdometry> odometry_;
  dds::Writer<mrslam_Clock> clock_;
  dds::Writer<mrslam_LineScan> lines_;
  EstimatorService* service_;
};

// The service with the shipped options on the test's own domain, and its peer.
struct ServiceUnderTest {
  explicit ServiceUnderTest(int domain)
      : options(ShippedOptions(domain)),
        participant(domain, testing::LoopbackConfig()),
        service(options, participant),
        peer(domain, &service) {}
  const EstimatorServiceOptions options;
  dds::Participant participant;
  EstimatorService service;
  SensorPeer peer;
};

// A starved estimator (descheduled while a replay ran on) wakes to a backlog of reliable
// samples and, the clock being best effort and keep last 1, to the newest clock tick only.
// Every sample is taken: none is "from the future" of a clock that only lagged.
TEST(EstimatorServiceTest, AWakeWithABacklogOfSamplesAndTheNewestClockTickLosesNothing) {
  ServiceUnderTest under_test(testing::kEstimatorInProcessDomain);
  EstimatorService& service = under_test.service;
  SensorPeer& peer = under_test.peer;
  ASSERT_TRUE(peer.Matched());
  // The data time the service has reached before it starves.
  const Time t0 = Time::FromSeconds(100.0);
  ASSERT_TRUE(peer.Tick(t0 - Duration::Milliseconds(10), 0));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  service.SpinOnce(Duration::Milliseconds(50));
  ASSERT_EQ(service.inputs().input("mrslam/clock").received, 1u);

  // 8 s of data while the service does not spin: odometry every 0.1 s, a clock tick
  // before each sample (as the acquisition publishes them).
  for (int k = 0; k <= 80; ++k) {
    const Time t = t0 + Duration::Milliseconds(100 * k);
    ASSERT_TRUE(peer.Tick(t, k + 1));
    ASSERT_TRUE(peer.Drive(t, k, 0.3, 0.0));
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
  ServiceUnderTest under_test(testing::kForgedInputsDomain);
  EstimatorService& service = under_test.service;
  SensorPeer& peer = under_test.peer;
  ASSERT_TRUE(peer.Matched());

  uint64_t odometry_seq = 0, clock_seq = 0;
  const Time t0 = Time::FromSeconds(100.0);
  int real = 0;
  for (int k = 0; k < 20; ++k, ++real) {
    ASSERT_TRUE(peer.Tick(t0 + Duration::Milliseconds(100 * k), clock_seq++));
    ASSERT_TRUE(peer.Drive(t0 + Duration::Milliseconds(100 * k), odometry_seq++, 0.3, 0.0));
    if (k % 5 == 4) peer.Spin();
  }
  // The forgeries: a clock an hour ahead, then impossible motion and far walls.
  ASSERT_TRUE(peer.Tick(t0 + Duration::Seconds(3600.0), clock_seq++));
  peer.Spin();
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(peer.Drive(t0 + Duration::Milliseconds(2000 + 10 * k), odometry_seq++, 50.0, 20.0));
  }
  LineScan far;
  far.stamp = t0 + Duration::Milliseconds(2050);
  LineFeature wall;
  wall.rho = 10000.0;
  wall.first_point = Eigen::Vector2d(10000.0, -1.0);
  wall.last_point = Eigen::Vector2d(10000.0, 1.0);
  wall.n_points = 20;
  far.lines = {wall};
  ASSERT_TRUE(peer.See(far));
  peer.Spin();
  // The real data goes on after the forgeries.
  for (int k = 21; k < 40; ++k, ++real) {
    ASSERT_TRUE(peer.Tick(t0 + Duration::Milliseconds(100 * k), clock_seq++));
    ASSERT_TRUE(peer.Drive(t0 + Duration::Milliseconds(100 * k), odometry_seq++, 0.3, 0.0));
    if (k % 5 == 4) peer.Spin();
  }
  peer.Spin();

  const InputHealth& taken = service.inputs().input("mrslam/odometry");
  EXPECT_EQ(taken.received, static_cast<uint64_t>(real)) << "a real sample was refused";
  EXPECT_EQ(taken.dropped_samples, 5u) << "the impossible motion was taken";
  EXPECT_EQ(service.inputs().input("mrslam/lines").dropped_samples, 1u);
  EXPECT_EQ(service.implausible_samples(), 6u);
  EXPECT_EQ(service.clock_guard().clock_jumps(), 1u);
  ASSERT_TRUE(service.clock_guard().last_jump_lead());
  EXPECT_GT(service.clock_guard().last_jump_lead()->seconds(), 3590.0);
}

// The wheelchair's odometry driver restarts mid-run: its pose starts again at the origin.
// The estimator takes that step for a reset of the odometry's frame, not for motion, and
// goes on from the new frame's poses.
TEST(EstimatorServiceTest, AnOdometryDriverRestartIsNotTakenAsMotion) {
  ServiceUnderTest under_test(testing::kOdometryResetDomain);
  EstimatorService& service = under_test.service;
  SensorPeer& peer = under_test.peer;
  ASSERT_TRUE(peer.Matched());

  uint64_t seq = 0;
  const Time t0 = Time::FromSeconds(100.0);
  // 0.3 m/s along x from (5, 3): 3 m in 10 s, then the restart at the origin, then 3 m more.
  for (int k = 0; k <= 200; ++k, ++seq) {
    const Time t = t0 + Duration::Milliseconds(100 * k);
    const Pose2D pose =
        k <= 100 ? Pose2D(5.0 + 0.03 * k, 3.0, 0.0) : Pose2D(0.03 * (k - 101), 0.0, 0.0);
    ASSERT_TRUE(peer.Tick(t, seq));
    ASSERT_TRUE(peer.DriveTo(t, seq, pose));
    if (k % 5 == 4) peer.Spin();
  }
  peer.Spin();
  ASSERT_NE(service.estimator(), nullptr);
  EXPECT_EQ(service.estimator()->odometry_jumps(), 1u);
  EXPECT_EQ(service.inputs().input("mrslam/odometry").received, seq);
}

// The odometry driver goes silent for 10 s while the laser goes on: the scans carry the
// pose through it (the estimator's health says so), and when the odometry is back its
// pause's increment is not applied on top.
TEST(EstimatorServiceTest, AnOdometrySilenceIsCarriedByTheScans) {
  ServiceUnderTest under_test(testing::kOdometrySilenceDomain);
  EstimatorService& service = under_test.service;
  SensorPeer& peer = under_test.peer;
  ASSERT_TRUE(peer.Matched());
  const std::vector<testing::Wall> room = {
      {{-4, -3}, {8, -3}}, {{8, -3}, {8, 4}}, {{8, 4}, {-4, 4}}, {{-4, 4}, {-4, -3}},
      {{1, 1}, {2, 1}},    {{2, 1}, {2, 2}}};
  const Time t0 = Time::FromSeconds(100.0);
  bool carried_in_silence = false;
  uint64_t odometry_seq = 0;
  // 0.25 m/s along x: odometry poses every 0.1 s, silent from 4 to 14 s; lines every 0.2 s.
  for (int k = 0; k <= 200; ++k) {
    const Time t = t0 + Duration::Milliseconds(100 * k);
    const Pose2D truth(0.025 * k, 0.0, 0.0);
    ASSERT_TRUE(peer.Tick(t, k));
    if (k < 40 || k > 140) {
      ASSERT_TRUE(peer.DriveTo(t, odometry_seq++, truth));
    }
    if (k % 2 == 0) {
      LineScan lines = testing::SeeWalls(room, truth, t);
      lines.seq = k / 2;
      ASSERT_TRUE(peer.See(lines));
    }
    if (k % 5 == 4) peer.Spin();
    if (k == 130) {
      ASSERT_NE(service.estimator(), nullptr);
      carried_in_silence = service.estimator()->motion_unknown() &&
                           service.estimator()->status() == EstimatorStatus::kDegraded;
    }
  }
  peer.Spin();
  ASSERT_NE(service.estimator(), nullptr);
  EXPECT_TRUE(carried_in_silence) << "the health would not say that the scans carry the pose";
  EXPECT_GE(service.estimator()->unknown_motion_updates(), 30u);
  EXPECT_EQ(service.estimator()->odometry_pauses_tracked(), 1u);
  EXPECT_EQ(service.estimator()->odometry_pauses_bridged(), 0u);
  // The filter lags the data by the lag: where it is, against where the robot was then.
  const PoseEstimate estimate = service.estimator()->filter().Estimate();
  const double expected_x = 0.25 * SecondsBetween(t0, estimate.stamp);
  EXPECT_NEAR(estimate.map_from_robot.x, expected_x, 0.15);
  EXPECT_NEAR(estimate.map_from_robot.y, 0.0, 0.15);
}

// A replay started over (or a sensor clock reset): after a run of samples from the far
// past, the estimator starts again at their time instead of refusing them for good.
TEST(EstimatorServiceTest, SensorsWhoseTimeJumpsBackAreFollowedAfterARun) {
  ServiceUnderTest under_test(testing::kJumpBackDomain);
  EstimatorService& service = under_test.service;
  SensorPeer& peer = under_test.peer;
  ASSERT_TRUE(peer.Matched());
  uint64_t seq = 0;
  auto sample = [&](double t) {
    ASSERT_TRUE(peer.Tick(Time::FromSeconds(t), seq));
    ASSERT_TRUE(peer.Drive(Time::FromSeconds(t), seq++, 0.3, 0.0));
  };
  for (int k = 0; k < 10; ++k) sample(500.0 + 0.1 * k);
  peer.Spin();
  const int run = under_test.options.rebase_after_samples();
  for (int k = 0; k < run + 10; ++k) {
    sample(1.0 + 0.1 * k);
    if (k % 5 == 4) peer.Spin();
  }
  peer.Spin();
  EXPECT_EQ(service.clock_guard().rebases(), 1u);
  const InputHealth& taken = service.inputs().input("mrslam/odometry");
  EXPECT_EQ(taken.dropped_samples, static_cast<uint32_t>(run)) << "only the run was refused";
  EXPECT_EQ(taken.received, 10u + 10u);
}

}  // namespace
}  // namespace mrslam
