#include "common/sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

namespace mrslam::sim {
namespace {

// The start and end poses of the runs must be reached within these (the follower stops
// within its goal tolerance, then brakes).
constexpr double kEndPositionTolerance = 0.15;  // m
constexpr double kEndHeadingTolerance = 0.02;   // rad
// The wheelchair (about 0.7 m wide) keeps at least this far from every obstacle.
constexpr double kMinClearance = 0.4;  // m

std::string ScenarioPath(const std::string& name) {
  return std::string(MRSLAM_SOURCE_DIR) + "/deploy/scenarios/" + name + ".pbtxt";
}

double DistanceToSegment(const Eigen::Vector2d& p, const WorldSegment& s) {
  const Eigen::Vector2d e = s.b - s.a;
  const double u = std::clamp((p - s.a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (s.a + u * e - p).norm();
}

class SimulatorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (const char* name : {"loop", "lshape"}) {
      Scenario scenario;
      Status status = LoadScenarioFile(ScenarioPath(name), &scenario);
      ASSERT_TRUE(status.ok()) << status.message();
      std::mt19937_64 rng(1);
      SimulationResult result;
      ASSERT_TRUE(Simulate(scenario, rng, &result).ok());
      (std::string(name) == "loop" ? loop_ : lshape_) = {scenario, result};
    }
  }
  struct Run {
    Scenario scenario;
    SimulationResult result;
  };
  static Run loop_, lshape_;

  static void ExpectMeanInterval(const std::vector<Time>& stamps, double period, double jitter) {
    ASSERT_GT(stamps.size(), 10u);
    double min_dt = 1e9, max_dt = 0;
    for (size_t i = 1; i < stamps.size(); ++i) {
      const double dt = SecondsBetween(stamps[i - 1], stamps[i]);
      min_dt = std::min(min_dt, dt);
      max_dt = std::max(max_dt, dt);
    }
    const double mean = SecondsBetween(stamps.front(), stamps.back()) / (stamps.size() - 1);
    EXPECT_NEAR(mean, period, jitter / 4);
    EXPECT_GE(min_dt, period - jitter - 1e-9);
    EXPECT_LE(max_dt, period + jitter + 1e-9);
  }
  template <typename T>
  static std::vector<Time> Stamps(const std::vector<T>& samples) {
    std::vector<Time> out;
    for (const T& s : samples) out.push_back(s.stamp);
    return out;
  }
};
SimulatorTest::Run SimulatorTest::loop_;
SimulatorTest::Run SimulatorTest::lshape_;

TEST_F(SimulatorTest, LoopStartsAndEndsAtThePaperPose) {
  const SimulationResult& r = loop_.result;
  ASSERT_TRUE(r.path_completed);
  const Pose2D first = r.truth.front().world_from_robot;
  const Pose2D last = r.truth.back().world_from_robot;
  EXPECT_NEAR(first.x, 38.4, 1e-9);
  EXPECT_NEAR(first.y, 21.8, 1e-9);
  EXPECT_NEAR(std::abs(first.theta), kPi, 1e-9);
  EXPECT_NEAR(last.x, 38.4, kEndPositionTolerance);
  EXPECT_NEAR(last.y, 21.8, kEndPositionTolerance);
  EXPECT_NEAR(std::abs(AngleDifference(last.theta, kPi)), 0.0, kEndHeadingTolerance);
  // It went round: it reached the far (west and north) corridors.
  double min_x = 1e9, max_y = -1e9;
  for (const TruthSample& t : r.truth) {
    min_x = std::min(min_x, t.world_from_robot.x);
    max_y = std::max(max_y, t.world_from_robot.y);
  }
  EXPECT_LT(min_x, 9.0);
  EXPECT_GT(max_y, 44.0);
}

TEST_F(SimulatorTest, LShapeMakesItsUTurnInTheHallAndComesBack) {
  const SimulationResult& r = lshape_.result;
  ASSERT_TRUE(r.path_completed);
  const Pose2D last = r.truth.back().world_from_robot;
  EXPECT_NEAR(last.x, 23.5, kEndPositionTolerance);
  EXPECT_NEAR(last.y, 45.0, kEndPositionTolerance);
  EXPECT_NEAR(AngleDifference(last.theta, 0.0), 0.0, kEndHeadingTolerance);
  double min_y = 1e9;
  for (const TruthSample& t : r.truth) min_y = std::min(min_y, t.world_from_robot.y);
  EXPECT_LT(min_y, 8.0) << "the U-turn is in the hall (y < 12)";
  EXPECT_GT(min_y, 4.0);
}

TEST_F(SimulatorTest, RunsKeepClearOfEveryObstacle) {
  for (const Run* run : {&loop_, &lshape_}) {
    double clearance = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < run->result.truth.size(); i += 10) {
      const Eigen::Vector2d p = run->result.truth[i].world_from_robot.translation();
      for (const WorldSegment& s : run->scenario.world.segments()) {
        clearance = std::min(clearance, DistanceToSegment(p, s));
      }
    }
    EXPECT_GT(clearance, kMinClearance) << run->scenario.proto.name();
  }
}

TEST_F(SimulatorTest, SensorsRunAtTheirNativeRatesWithinTheJitterBounds) {
  const SimulationResult& r = loop_.result;
  ExpectMeanInterval(Stamps(r.odometry), 0.100, 0.010);
  ExpectMeanInterval(Stamps(r.gyro), 0.020, 0.001);
  ExpectMeanInterval(Stamps(r.scans), 0.400, 0.020);
  EXPECT_EQ(r.truth_at_scans.size(), r.scans.size());
  for (size_t i = 0; i < r.scans.size(); ++i) {
    EXPECT_EQ(r.truth_at_scans[i].stamp, r.scans[i].stamp);
    ASSERT_EQ(r.scans[i].ranges.size(), 361u);
  }
}

TEST_F(SimulatorTest, OdometryDriftsButFollowsTheTruth) {
  const SimulationResult& r = loop_.result;
  // The odometry frame is the world frame at the start.
  const Pose2D odom_start = *r.odometry.front().odom_from_robot;
  EXPECT_LT((odom_start.translation() - r.truth.front().world_from_robot.translation()).norm(),
            0.1);
  const Pose2D odom_end = *r.odometry.back().odom_from_robot;
  const Pose2D truth_end = r.truth.back().world_from_robot;
  const double error = (odom_end.translation() - truth_end.translation()).norm();
  EXPECT_GT(error, 0.01) << "radius, wheelbase and slip errors make odometry drift";
  EXPECT_LT(error, 10.0) << "but it still roughly follows a 115 m loop";
}

TEST_F(SimulatorTest, GyroMeasuresTheTrueYawRatePlusBiasAndNoise) {
  const SimulationResult& r = loop_.result;
  // Match every gyro sample with the truth sample of the same stamp.
  std::vector<double> errors;
  size_t j = 0;
  for (const YawRateSample& g : r.gyro) {
    while (j < r.truth.size() && r.truth[j].stamp < g.stamp) ++j;
    ASSERT_LT(j, r.truth.size());
    ASSERT_EQ(r.truth[j].stamp, g.stamp);
    errors.push_back(g.yaw_rate - r.truth[j].w);
  }
  double mean = 0;
  for (double e : errors) mean += e;
  mean /= errors.size();
  EXPECT_NEAR(mean, 0.0002, 0.0005);  // the default bias, plus its walk
}

TEST_F(SimulatorTest, SameSeedGivesTheSameRunAndAnotherSeedDoesNot) {
  std::mt19937_64 a(1), b(2);
  SimulationResult same, other;
  ASSERT_TRUE(Simulate(loop_.scenario, a, &same).ok());
  ASSERT_TRUE(Simulate(loop_.scenario, b, &other).ok());
  const SimulationResult& first = loop_.result;
  ASSERT_EQ(same.scans.size(), first.scans.size());
  for (size_t i = 0; i < first.scans.size(); ++i) {
    EXPECT_EQ(same.scans[i].stamp, first.scans[i].stamp);
    EXPECT_EQ(same.scans[i].ranges, first.scans[i].ranges);
  }
  ASSERT_EQ(same.odometry.size(), first.odometry.size());
  for (size_t i = 0; i < first.odometry.size(); ++i) {
    EXPECT_EQ(same.odometry[i].odom_from_robot->x, first.odometry[i].odom_from_robot->x);
  }
  EXPECT_NE(other.scans.front().stamp, first.scans.front().stamp);
}

TEST_F(SimulatorTest, ALaserOutageSilencesTheScansForItsDuration) {
  Scenario scenario = loop_.scenario;
  TimingOptions* timing = scenario.proto.mutable_sensors()->mutable_laser()->mutable_timing();
  Outage* outage = timing->add_outage();
  outage->set_start_s(30);
  outage->set_duration_s(8);
  timing->set_drop_probability(0.1);
  std::mt19937_64 rng(1);
  SimulationResult r;
  ASSERT_TRUE(Simulate(scenario, rng, &r).ok());
  const Time begin = r.start + Duration::Milliseconds(30000);
  const Time end = r.start + Duration::Milliseconds(38000);
  for (const LaserScan& s : r.scans) EXPECT_FALSE(s.stamp >= begin && s.stamp < end);
  EXPECT_GE(r.laser_counts.silenced, 19u);  // 8 s at 0.4 s +- 20 ms
  EXPECT_LE(r.laser_counts.silenced, 21u);
  EXPECT_GT(r.laser_counts.dropped, 0u);
  EXPECT_EQ(r.scans.size(),
            r.laser_counts.sampled - r.laser_counts.silenced - r.laser_counts.dropped);
  // The other sensors do not notice.
  EXPECT_EQ(r.encoder_counts.silenced, 0u);
}

TEST_F(SimulatorTest, KnownMapOfTheFloorHoldsItsStructure) {
  const LineMap map = loop_.scenario.world.KnownMap(0.01, 0.005);
  size_t structure = 0;
  for (const WorldSegment& s : loop_.scenario.world.segments()) structure += IsStructure(s.kind);
  EXPECT_EQ(map.landmarks.size(), structure);
  EXPECT_GT(map.landmarks.size(), 100u);
  const Eigen::Vector4d bounds = loop_.scenario.world.Bounds();
  EXPECT_EQ(bounds, Eigen::Vector4d(0, 0, 50, 60)) << "the floor is 50 m x 60 m";
}

TEST(ScenarioTest, EveryBundledScenarioLoads) {
  int scenarios = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(MRSLAM_SOURCE_DIR) + "/deploy/scenarios")) {
    const std::string path = entry.path().string();
    if (entry.path().extension() != ".pbtxt" || entry.path().stem() == "floor") continue;
    Scenario scenario;
    Status status = LoadScenarioFile(path, &scenario);
    EXPECT_TRUE(status.ok()) << status.message();
    ++scenarios;
  }
  EXPECT_GE(scenarios, 3);
}

TEST(ScenarioTest, LoadReportsTheFileAndTheBadField) {
  Scenario scenario;
  Status status = LoadScenarioFile("/nonexistent/x.pbtxt", &scenario);
  EXPECT_FALSE(status.ok());
  ScenarioProto proto;
  proto.mutable_path()->add_waypoints_xy(1.0);
  proto.mutable_path()->add_waypoints_xy(2.0);
  proto.mutable_world()->add_polyline()->add_xy(0);
  proto.mutable_robot()->set_max_speed(-1);
  status = ScenarioFromProto(proto, &scenario);
  EXPECT_NE(status.message().find("max_speed"), std::string::npos) << status.message();
}

}  // namespace
}  // namespace mrslam::sim
