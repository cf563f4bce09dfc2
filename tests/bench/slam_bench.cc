// Scaling of the FastSLAM update: time per fused scan against the number of particles
// (FastSLAM 2.0 mapping a room world), and against the map size (MCL on a known map of
// N walls: with the spatial index the cost stays flat as the map grows), and of one
// particle's beams-to-map match against the number of walls near it; and the whole path
// reported at the end, the best particle's against the mean of all (path_tree.h).

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "common/geometry/angle.h"
#include "common/slam/beam_map_matcher.h"
#include "common/slam/fastslam.h"
#include "common/slam/mcl.h"
#include "common/slam/path_tree.h"
#include "tests/support/wall_scan.h"
#include "tests/support/wall_segments.h"
#include "tests/support/wall_world.h"

namespace mrslam::slam {
namespace {

using testing::MapOf;
using testing::Wall;

// Rooms of 6 x 5 m on a grid, each with a door gap: `n` walls in all (about).
std::vector<Wall> RoomGrid(int n) {
  std::vector<Wall> walls;
  const int side = std::max(1, static_cast<int>(std::ceil(std::sqrt(n / 4.0))));
  for (int i = 0; i < side && static_cast<int>(walls.size()) < n; ++i) {
    for (int j = 0; j < side && static_cast<int>(walls.size()) < n; ++j) {
      const double x = 7.0 * i, y = 6.0 * j;
      walls.push_back({{x, y}, {x + 6, y}});
      walls.push_back({{x + 6, y}, {x + 6, y + 5}});
      walls.push_back({{x + 6, y + 5}, {x + 3.5, y + 5}});  // door between 2.5 and 3.5
      walls.push_back({{x, y + 5}, {x, y}});
    }
  }
  return walls;
}

// The walls within `range`, as the benchmark has always seen them (n_points 0).
LineScan See(const std::vector<Wall>& walls, const Pose2D& pose, Time stamp, double range) {
  return testing::SeeWalls(walls, pose, stamp, range, /*n_points=*/0);
}

// Drives a circle of radius 1.2 m inside the first room (v = 0.48 m/s, w = 0.4 rad/s),
// fusing a scan every 0.4 s; only the Update is timed.
void Drive(FastSlam* slam, const std::vector<Wall>& walls, benchmark::State& state) {
  constexpr double kRadius = 1.2, kSpeed = 0.48, kRate = 0.4, kPeriod = 0.4;
  auto truth_at = [&](int step) {
    const double a = kRate * kPeriod * step;
    return Pose2D(3.0 + kRadius * std::cos(a), 2.5 + kRadius * std::sin(a), a + kPi / 2);
  };
  slam->Initialize(Time::FromSeconds(0), truth_at(0));
  benchmark::DoNotOptimize(slam->Update(See(walls, truth_at(0), Time::FromSeconds(0), 8.0)));
  int step = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ++step;
    const Time stamp = Time::FromSeconds(kPeriod * step);
    for (int k = 1; k <= 4; ++k) {  // Ts = 0.1 s
      slam->Predict(Time::FromSeconds(kPeriod * (step - 1) + 0.1 * k),
                    Eigen::Vector2d(kSpeed, kRate));
    }
    const LineScan scan = See(walls, truth_at(step), stamp, 8.0);
    state.ResumeTiming();
    benchmark::DoNotOptimize(slam->Update(scan));
  }
  state.counters["best_map_landmarks"] = slam->BestLandmarkCount();
}

void BM_FastSlam2UpdateVsParticles(benchmark::State& state) {
  FastSlamOptions options;
  options.set_particles(static_cast<int>(state.range(0)));
  options.set_min_update_translation_m(0.0);
  options.set_min_update_rotation_deg(0.0);
  Status status;
  auto slam = FastSlam::Create(options, nullptr, &status);
  const std::vector<Wall> walls = RoomGrid(16);
  Drive(slam.get(), walls, state);
  state.counters["particles"] = static_cast<double>(state.range(0));
  state.counters["us_per_particle"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * state.range(0),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FastSlam2UpdateVsParticles)
    ->Arg(10)
    ->Arg(30)
    ->Arg(100)
    ->Arg(300)
    ->Arg(1000)
    ->Arg(3000)
    ->Unit(benchmark::kMicrosecond);

void BM_MclUpdateVsMapSize(benchmark::State& state) {
  FastSlamOptions options;
  options.set_particles(100);
  options.set_min_update_translation_m(0.0);
  options.set_min_update_rotation_deg(0.0);
  const std::vector<Wall> walls = RoomGrid(static_cast<int>(state.range(0)));
  const LineMap map = MapOf(walls);
  Status status;
  auto slam = CreateMcl(options, map, &status);
  Drive(slam.get(), walls, state);
  state.counters["landmarks"] = static_cast<double>(walls.size());
}
BENCHMARK(BM_MclUpdateVsMapSize)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(40000)
    ->Unit(benchmark::kMicrosecond);

// One particle's match of a 181-beam scan in the middle room of a grid of `n` walls (all
// of them candidates, as the spatial query would give them within the laser's range).
void BM_MatchBeamsToMap(benchmark::State& state) {
  const std::vector<Wall> walls = RoomGrid(static_cast<int>(state.range(0)));
  const std::vector<MapSegment> segments = testing::MapSegmentsOf(walls);
  const Pose2D truth(2.0, 2.0, 0.3);
  const ScanPoints points = testing::ScanPointsAt(walls, truth);
  const Pose2D prior(truth.x + 0.05, truth.y - 0.03, truth.theta + DegToRad(1.0));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 0.02 * 0.02;
  cov(2, 2) = DegToRad(0.5) * DegToRad(0.5);
  const MapMatchOptions options;
  for (auto _ : state) {
    benchmark::DoNotOptimize(MatchBeamsToMap(points, segments, prior, cov, options));
  }
}

BENCHMARK(BM_MatchBeamsToMap)->Arg(8)->Arg(32)->Arg(64);

// 100 particles' paths of 10000 nodes (intel's 11500 fused scans, about) with one offset
// row before each node (a scan between fused ones), sharing a trunk and apart for the
// last state.range(0) nodes: what the estimator writes every trajectory_period_s.
std::vector<PathNodePtr> ParticlePaths(int apart) {
  constexpr int kNodes = 10000, kParticles = 100;
  const auto offsets = std::make_shared<const std::vector<StampedOffset>>(
      std::vector<StampedOffset>{{Time::FromSeconds(0.0), Pose2D(0.02, 0.0, 0.001)}});
  PathNodePtr trunk = std::make_shared<PathNode>(Time(), Pose2D(), nullptr);
  for (int i = 1; i <= kNodes - apart; ++i) {
    trunk = std::make_shared<PathNode>(Time::FromSeconds(0.1 * i), Pose2D(0.05 * i, 0.0, 0.0),
                                       trunk, offsets);
  }
  std::vector<PathNodePtr> leaves(kParticles, trunk);
  for (int k = 0; k < kParticles; ++k) {
    for (int i = kNodes - apart + 1; i <= kNodes; ++i) {
      leaves[k] = std::make_shared<PathNode>(Time::FromSeconds(0.1 * i),
                                             Pose2D(0.05 * i, 0.001 * k, 0.0), leaves[k], offsets);
    }
  }
  return leaves;
}

void BM_BestPath(benchmark::State& state) {
  const std::vector<PathNodePtr> leaves = ParticlePaths(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(ExtractPath(leaves.front()));
}
BENCHMARK(BM_BestPath)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_MeanPath(benchmark::State& state) {
  const std::vector<PathNodePtr> leaves = ParticlePaths(static_cast<int>(state.range(0)));
  const std::vector<double> weights(leaves.size(), 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(MeanPath(leaves, weights));
}
BENCHMARK(BM_MeanPath)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mrslam::slam

BENCHMARK_MAIN();
