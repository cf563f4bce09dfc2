// The multirate scheduler's overhead per sample, excluding the filter (goal: <= 200 ns):
// queueing, ordering, release, the Ts ticks, the holds (evaluation at every step's
// midpoint and the update with each new input). The filter does nothing. Streams:
// odometry (v, w) every 100 ms, gyro every 20 ms, lines every 400 ms, with jitter and a
// shuffled arrival within the lag. Run: build-*/bench/scheduler_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "common/fusion/multirate_scheduler.h"

namespace mrslam {
namespace {

class NullFilter : public MultirateFilter {
 public:
  void Predict(Time from, Time to, const std::vector<HeldInput>& inputs) override {
    benchmark::DoNotOptimize(from);
    benchmark::DoNotOptimize(to);
    benchmark::DoNotOptimize(inputs.data());
    ++predictions;
  }
  void Update(int stream, const LineScan& scan) override {
    benchmark::DoNotOptimize(stream);
    benchmark::DoNotOptimize(scan.stamp);
    ++updates;
  }
  int64_t predictions = 0;
  int64_t updates = 0;
};

struct Sample {
  int stream;
  Time stamp;
  uint64_t seq;
  double value;
  Time arrival;
};

std::vector<Sample> MakeSamples(int64_t span_ms) {
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<int64_t> jitter_us(-5000, 5000), delay_us(0, 150000);
  std::vector<Sample> samples;
  const int64_t periods_ms[3] = {100, 20, 400};
  for (int stream = 0; stream < 3; ++stream) {
    uint64_t seq = 0;
    for (int64_t t = 10; t < span_ms; t += periods_ms[stream]) {
      Sample s;
      s.stream = stream;
      s.stamp = Time::FromNanoseconds((t * 1000 + jitter_us(rng)) * 1000);
      s.seq = seq++;
      s.value = 1e-3 * static_cast<double>(t % 1000);
      s.arrival = s.stamp + Duration::Microseconds(delay_us(rng));
      samples.push_back(s);
    }
  }
  std::sort(samples.begin(), samples.end(),
            [](const Sample& a, const Sample& b) { return a.arrival < b.arrival; });
  return samples;
}

void BM_SchedulerPerSample(benchmark::State& state) {
  const std::vector<Sample> samples = MakeSamples(600000);  // 10 minutes of data
  SchedulerOptions options;
  options.set_prediction_period_s(0.05);
  options.set_max_lag_s(0.2);
  options.set_streams_in_order(state.range(0) != 0);
  options.mutable_input_hold()->set_primitive(HoldOptions::LAGRANGE);
  options.mutable_input_hold()->set_order(2);
  int64_t processed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    NullFilter filter;
    Status status;
    std::optional<MultirateScheduler> scheduler =
        MultirateScheduler::Create(options, &filter, &status);
    const int odometry = *scheduler->AddInputStream("odometry", 2, &status);
    const int gyro = *scheduler->AddInputStream("gyro", 1, &status);
    const int lines = *scheduler->AddMeasurementStream("lines", &status);
    Eigen::Vector2d v_w;
    Eigen::VectorXd rate(1);
    state.ResumeTiming();
    for (const Sample& s : samples) {
      if (s.stream == 0) {
        v_w << s.value, -s.value;
        benchmark::DoNotOptimize(scheduler->AddInput(odometry, s.stamp, s.seq, v_w).ok());
      } else if (s.stream == 1) {
        rate(0) = s.value;
        benchmark::DoNotOptimize(scheduler->AddInput(gyro, s.stamp, s.seq, rate).ok());
      } else {
        LineScan scan;
        scan.stamp = s.stamp;
        scan.seq = s.seq;
        benchmark::DoNotOptimize(scheduler->AddMeasurement(lines, std::move(scan)).ok());
      }
    }
    scheduler->Flush();
    processed += static_cast<int64_t>(samples.size());
    state.counters["predictions_per_sample"] =
        static_cast<double>(filter.predictions) / static_cast<double>(samples.size());
  }
  state.SetItemsProcessed(processed);
}

// items_per_second (CPU time) is the figure: 1e9 / items_per_second ns per sample.
BENCHMARK(BM_SchedulerPerSample)
    ->ArgName("streams_in_order")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mrslam

BENCHMARK_MAIN();
