// LS pose from lines (PAPER.md 2, Algorithm 2) against the Araujo & Aldon 2002 baseline,
// side by side (issue 3 goal: LS with 4 lines <= 100 ns; the article: LS 3.7x faster).
//
//   build-*/bench/pose_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "common/geometry/angle.h"
#include "common/pose/araujo_pose.h"
#include "common/pose/pose_from_lines.h"
#include "common/pose/scan_matcher.h"
#include "tests/support/wall_scan.h"

namespace mrslam {
namespace {

constexpr int kSets = 256;

// Sets of `n` associated lines of a room-like map (walls at multiples of 90 deg and one
// free wall), seen from random poses with noise.
std::vector<std::vector<LinePair>> PairSets(int n) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> rho(0.5, 8.0), xy(-2.0, 2.0), angle(-0.3, 0.3);
  std::normal_distribution<double> n_rho(0.0, 0.02), n_theta(0.0, 0.01);
  std::vector<std::vector<LinePair>> sets;
  for (int s = 0; s < kSets; ++s) {
    const Pose2D truth(xy(rng), xy(rng), angle(rng));
    std::vector<LinePair> pairs;
    for (int k = 0; k < n; ++k) {
      const Line2D map = CanonicalLine(rho(rng), k * kPi / 2.0 + (k >= 4 ? 0.4 : 0.0));
      const Line2D d = TransformLine(truth.inverse(), map);
      pairs.push_back({Line2D{d.rho + n_rho(rng), WrapAngle(d.theta + n_theta(rng))}, map});
    }
    sets.push_back(pairs);
  }
  return sets;
}

// Runs `estimate` on each of the sets of state.range(0) lines in turn, so that the timing is
// of the solver on varied geometry and not of one cached case.
template <typename Estimate>
void CycleSets(benchmark::State& state, Estimate estimate) {
  const auto sets = PairSets(static_cast<int>(state.range(0)));
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimate(sets[i]));
    if (++i == sets.size()) i = 0;
  }
}

const PosePrior kUnitPrior{Pose2D(), Eigen::Matrix3d::Identity()};

// The article's LS: a prior is given only to pick each line's representation.
void BM_LsPoseArticle(benchmark::State& state) {
  PoseFromLinesOptions options;
  options.fuse_prior = false;
  CycleSets(state, [&](const std::vector<LinePair>& pairs) {
    return EstimatePoseFromLines(pairs.data(), pairs.size(), &kUnitPrior, options);
  });
}

// Without a prior both headings the axes allow are solved.
void BM_LsPoseNoPrior(benchmark::State& state) {
  const PoseFromLinesOptions options;
  CycleSets(state, [&](const std::vector<LinePair>& pairs) {
    return EstimatePoseFromLines(pairs.data(), pairs.size(), nullptr, options);
  });
}

void BM_LsPoseFusedWithPrior(benchmark::State& state) {
  PoseFromLinesOptions options;
  options.fuse_prior = true;
  CycleSets(state, [&](const std::vector<LinePair>& pairs) {
    return EstimatePoseFromLines(pairs.data(), pairs.size(), &kUnitPrior, options);
  });
}

void BM_Araujo(benchmark::State& state) {
  CycleSets(state, [](const std::vector<LinePair>& pairs) {
    return EstimatePoseAraujo(pairs.data(), pairs.size(), &kUnitPrior);
  });
}

// Scan matching as FastSLAM runs it at a fused scan: two scans of a room 0.25 m apart, the
// odometry prior off by 5 cm and 2 deg; `beams` beams over 180 deg (intel 180, fr079 361).
void BM_MatchScans(benchmark::State& state) {
  const std::vector<testing::Wall> room = {
      {{-4, -3}, {6, -3}}, {{6, -3}, {6, 4}}, {{6, 4}, {-4, 4}}, {{-4, 4}, {-4, -3}},
      {{1, 1}, {2, 1}},    {{2, 1}, {2, 2}},  {{2, 2}, {1, 2}},  {{1, 2}, {1, 1}}};
  const int beams = static_cast<int>(state.range(0));
  const ScanMatchOptions options;
  const Pose2D a(-2.0, -1.0, 0.2), motion(0.25, 0.02, DegToRad(5.0));
  const ScanPoints reference = MakeScanPoints(testing::ScanWalls(room, a, Time(), beams), options);
  const ScanPoints current =
      MakeScanPoints(testing::ScanWalls(room, a * motion, Time(), beams), options);
  const Pose2D prior(motion.x + 0.05, motion.y, motion.theta + DegToRad(2.0));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 0.01;
  cov(2, 2) = DegToRad(3.0) * DegToRad(3.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(MatchScans(reference, Pose2D(), current, prior, cov, options));
  }
}

BENCHMARK(BM_LsPoseArticle)->Arg(2)->Arg(4)->Arg(8);
BENCHMARK(BM_LsPoseNoPrior)->Arg(4);
BENCHMARK(BM_LsPoseFusedWithPrior)->Arg(4);
BENCHMARK(BM_Araujo)->Arg(2)->Arg(4)->Arg(8);
BENCHMARK(BM_MatchScans)->Arg(181)->Arg(361);

}  // namespace
}  // namespace mrslam

BENCHMARK_MAIN();
