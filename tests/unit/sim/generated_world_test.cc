#include "common/sim/generated_world.h"

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>

#include "common/geometry/angle.h"
#include "common/sim/scenario.h"
#include "common/sim/simulator.h"

namespace mrslam::sim {
namespace {

// The suite's worlds (deploy/eval-suite.sh): 1001-1020.
constexpr uint64_t kFirstSuiteWorld = 1001;
constexpr int kSuiteWorlds = 20;
// The wheelchair (about 0.7 m wide) keeps at least this far from every obstacle.
constexpr double kMinClearance = 0.4;  // m
constexpr double kEndPositionTolerance = 0.15;  // m

double DistanceToSegment(const Eigen::Vector2d& p, const WorldSegment& s) {
  const Eigen::Vector2d e = s.b - s.a;
  const double u = std::clamp((p - s.a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (p - (s.a + u * e)).norm();
}

bool Has(const ScenarioProto& scenario, const std::string& words) {
  return scenario.description().find(words) != std::string::npos;
}

TEST(GeneratedWorldTest, TheSameSeedGivesTheSameWorldAndAnotherSeedAnother) {
  const ScenarioProto a = GenerateScenario(1001);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(a, GenerateScenario(1001)));
  EXPECT_FALSE(google::protobuf::util::MessageDifferencer::Equals(a, GenerateScenario(1002)));
}

TEST(GeneratedWorldTest, EveryWorldOfTheSuiteIsAValidScenario) {
  for (uint64_t seed = kFirstSuiteWorld; seed < kFirstSuiteWorld + kSuiteWorlds; ++seed) {
    Scenario scenario;
    const Status status = ScenarioFromProto(GenerateScenario(seed), &scenario);
    EXPECT_TRUE(status.ok()) << seed << ": " << status.message();
    EXPECT_GT(scenario.world.segments().size(), 20u) << seed;
  }
}

TEST(GeneratedWorldTest, TheSuiteCoversCurvesLinePoorStretchesClutterLasersAndNoise) {
  std::map<std::string, int> count;
  const std::string traits[] = {"atrium",           "arc",
                                "featureless",      "glass wall",
                                "missing walls",    "doors",
                                "361 beams",        "180 beams",
                                "noise low",        "noise medium",
                                "noise high"};
  int worlds_with_people = 0;
  for (uint64_t seed = kFirstSuiteWorld; seed < kFirstSuiteWorld + kSuiteWorlds; ++seed) {
    const ScenarioProto scenario = GenerateScenario(seed);
    for (const std::string& trait : traits) count[trait] += Has(scenario, trait) ? 1 : 0;
    int people = 0;
    for (const Polyline& line : scenario.world().polyline()) {
      people += line.kind() == CLUTTER ? 1 : 0;
    }
    worlds_with_people += people > 0 ? 1 : 0;
  }
  for (const std::string& trait : traits) EXPECT_GE(count[trait], 3) << trait;
  EXPECT_GE(worlds_with_people, kSuiteWorlds / 2);
  EXPECT_EQ(count["doors"], kSuiteWorlds);  // one side of doors in every world
}

TEST(GeneratedWorldTest, TheLaserMatchesWhatTheDescriptionSays) {
  for (uint64_t seed : {1001, 1004}) {
    const ScenarioProto scenario = GenerateScenario(seed);
    const LaserOptions& laser = scenario.sensors().laser();
    if (Has(scenario, "180 beams")) {
      EXPECT_EQ(laser.num_beams(), 180);
      EXPECT_DOUBLE_EQ(laser.angle_increment_deg(), 1.0);
    } else {
      EXPECT_EQ(laser.num_beams(), 361);
      EXPECT_DOUBLE_EQ(laser.angle_increment_deg(), 0.5);
    }
  }
}

// A few whole runs: the wheelchair goes round and comes back, clear of every obstacle (no
// clutter on the path, no wall cut at a corner or in the atrium).
TEST(GeneratedWorldTest, TheWheelchairDrivesRoundClearOfEveryObstacleAndComesBack) {
  int curved = 0;
  for (uint64_t seed = kFirstSuiteWorld; seed < kFirstSuiteWorld + 6; ++seed) {
    Scenario scenario;
    ASSERT_TRUE(ScenarioFromProto(GenerateScenario(seed), &scenario).ok());
    curved += Has(scenario.proto, "atrium") || Has(scenario.proto, "arc") ? 1 : 0;
    std::mt19937_64 rng(1);
    SimulationResult run;
    ASSERT_TRUE(Simulate(scenario, rng, &run).ok()) << seed;
    ASSERT_TRUE(run.path_completed) << seed;
    const Pose2D first = run.truth.front().world_from_robot;
    const Pose2D last = run.truth.back().world_from_robot;
    EXPECT_LT((last.translation() - first.translation()).norm(), kEndPositionTolerance) << seed;
    double clearance = std::numeric_limits<double>::infinity();
    double travelled = 0.0;
    for (size_t i = 0; i < run.truth.size(); i += 10) {
      const Eigen::Vector2d p = run.truth[i].world_from_robot.translation();
      if (i >= 10) travelled += (p - run.truth[i - 10].world_from_robot.translation()).norm();
      for (const WorldSegment& s : scenario.world.segments()) {
        clearance = std::min(clearance, DistanceToSegment(p, s));
      }
    }
    EXPECT_GT(clearance, kMinClearance) << seed << ": " << scenario.proto.description();
    EXPECT_GT(travelled, 2 * (24 + 14) - 10) << seed << ": once round the ring";
    EXPECT_GT(run.scans.size(), 100u) << seed;
  }
  EXPECT_GT(curved, 0);
}

}  // namespace
}  // namespace mrslam::sim
