// A hold query (goal: <= 50 ns for order 2) and a hold update (shift + coefficients), for
// every primitive, (v, w) inputs. Run: build-*/bench/holds_bench
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "common/holds/hold.h"

namespace mrslam {
namespace {

Hold MakeFilledHold(HoldPrimitive primitive, int order) {
  HoldConfig config;
  config.primitive = primitive;
  config.order = order;
  config.max_horizon = Duration::Seconds(1.0);
  Hold hold(config, 2);
  for (int k = 0; k <= order; ++k) {
    hold.AddSample(Time::FromNanoseconds(100000000LL * k + 1000000LL * (k % 3)),
                   Eigen::Vector2d(0.5 + 0.01 * k, 0.1 - 0.02 * k));
  }
  return hold;
}

void BM_HoldQuery(benchmark::State& state) {
  const Hold hold =
      MakeFilledHold(static_cast<HoldPrimitive>(state.range(0)), static_cast<int>(state.range(1)));
  Eigen::VectorXd value(2);
  const Time newest = hold.newest_stamp();
  int64_t offset = 0;
  for (auto _ : state) {
    // Times inside the horizon, varying so the query cannot be hoisted.
    offset = (offset + 7919) % 500000000;
    benchmark::DoNotOptimize(hold.Evaluate(newest + Duration::Nanoseconds(offset), &value));
    benchmark::DoNotOptimize(value.data());
  }
}

void BM_HoldAddSample(benchmark::State& state) {
  HoldConfig config;
  config.primitive = static_cast<HoldPrimitive>(state.range(0));
  config.order = static_cast<int>(state.range(1));
  Hold hold(config, 2);
  int64_t t = 0;
  Eigen::Vector2d u(0.5, 0.1);
  for (auto _ : state) {
    t += 100000000;
    u.x() += 1e-3;
    benchmark::DoNotOptimize(hold.AddSample(Time::FromNanoseconds(t), u).ok());
  }
}

void Register() {
  struct Primitive {
    const char* name;
    HoldPrimitive primitive;
  };
  const Primitive primitives[] = {{"lagrange", HoldPrimitive::kLagrange},
                                  {"spline", HoldPrimitive::kSpline},
                                  {"bezier", HoldPrimitive::kBezier},
                                  {"taylor", HoldPrimitive::kTaylor}};
  benchmark::RegisterBenchmark("BM_HoldQuery/zoh", BM_HoldQuery)
      ->Args({static_cast<int>(HoldPrimitive::kZoh), 0});
  for (const Primitive& p : primitives) {
    for (int order : {1, 2, 3}) {
      const std::string name = std::string("BM_HoldQuery/") + p.name + std::to_string(order);
      benchmark::RegisterBenchmark(name.c_str(), BM_HoldQuery)
          ->Args({static_cast<int>(p.primitive), order});
    }
  }
  benchmark::RegisterBenchmark("BM_HoldAddSample/zoh", BM_HoldAddSample)
      ->Args({static_cast<int>(HoldPrimitive::kZoh), 0});
  for (const Primitive& p : primitives) {
    for (int order : {1, 2, 3}) {
      const std::string name = std::string("BM_HoldAddSample/") + p.name + std::to_string(order);
      benchmark::RegisterBenchmark(name.c_str(), BM_HoldAddSample)
          ->Args({static_cast<int>(p.primitive), order});
    }
  }
}

}  // namespace
}  // namespace mrslam

int main(int argc, char** argv) {
  mrslam::Register();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
