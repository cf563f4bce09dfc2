// Costs of the simulator and of the file formats: one simulated LMS200 scan of the floor
// (361 rays against every segment), a whole loop run, and writing and reading recording
// frames and map files.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "common/io/map_file.h"
#include "common/io/recording.h"
#include "common/sim/scenario.h"
#include "common/sim/sensor_models.h"
#include "common/sim/simulator.h"

namespace mrslam {
namespace {

const sim::Scenario& Loop() {
  static const sim::Scenario* scenario = [] {
    auto* s = new sim::Scenario;
    const Status status =
        sim::LoadScenarioFile(std::string(MRSLAM_SOURCE_DIR) + "/deploy/scenarios/loop.pbtxt", s);
    if (!status.ok()) std::fprintf(stderr, "%s\n", status.message().c_str());
    return s;
  }();
  return *scenario;
}

std::string TempPath(const char* name) {
  return (std::filesystem::temp_directory_path() /
          (std::string("mrslam_sim_bench_") + std::to_string(::getpid()) + name))
      .string();
}

void BM_LaserScanOfTheFloor(benchmark::State& state) {
  std::mt19937_64 rng(1);
  sim::LaserScanner laser(sim::LaserOptions(), rng);
  const Pose2D pose(38.4, 21.8, kPi);
  for (auto _ : state) benchmark::DoNotOptimize(laser.Scan(Time(), Loop().world, pose));
  state.counters["segments"] = static_cast<double>(Loop().world.segments().size());
}
BENCHMARK(BM_LaserScanOfTheFloor)->Unit(benchmark::kMicrosecond);

void BM_SimulateTheLoop(benchmark::State& state) {
  for (auto _ : state) {
    std::mt19937_64 rng(1);
    sim::SimulationResult result;
    sim::Simulate(Loop(), rng, &result);
    benchmark::DoNotOptimize(result.scans.data());
  }
}
BENCHMARK(BM_SimulateTheLoop)->Unit(benchmark::kMillisecond);

void BM_RecordingWriteScan(benchmark::State& state) {
  std::mt19937_64 rng(1);
  sim::LaserScanner laser(sim::LaserOptions(), rng);
  const RecordedSample sample =
      MakeRecordedSample(laser.Scan(Time(), Loop().world, Pose2D(38.4, 21.8, kPi)));
  const std::string path = TempPath(".rec");
  std::unique_ptr<RecordingWriter> writer;
  RecordingWriter::Open(path, io::RecordingHeader(), &writer);
  for (auto _ : state) writer->Write(sample);
  state.SetBytesProcessed(static_cast<int64_t>(writer->bytes_written()));
  writer->Close();
  std::filesystem::remove(path);
}
BENCHMARK(BM_RecordingWriteScan)->Unit(benchmark::kMicrosecond);

void BM_RecordingReadScans(benchmark::State& state) {
  std::mt19937_64 rng(1);
  sim::LaserScanner laser(sim::LaserOptions(), rng);
  const RecordedSample sample =
      MakeRecordedSample(laser.Scan(Time(), Loop().world, Pose2D(38.4, 21.8, kPi)));
  const std::string path = TempPath("_read.rec");
  constexpr int kRecords = 1000;
  {
    std::unique_ptr<RecordingWriter> writer;
    RecordingWriter::Open(path, io::RecordingHeader(), &writer);
    for (int i = 0; i < kRecords; ++i) writer->Write(sample);
    writer->Close();
  }
  for (auto _ : state) {
    std::unique_ptr<RecordingReader> reader;
    RecordingReader::Open(path, &reader);
    RecordedSample s;
    int n = 0;
    while (reader->Next(&s)) ++n;
    benchmark::DoNotOptimize(n);
  }
  state.SetItemsProcessed(state.iterations() * kRecords);
  std::filesystem::remove(path);
}
BENCHMARK(BM_RecordingReadScans)->Unit(benchmark::kMillisecond);

// Atomic save includes two fsyncs: this measures the storage as much as the code.
void BM_SaveAndLoadFloorMap(benchmark::State& state) {
  const LineMap map = Loop().world.KnownMap(0.01, 0.005);
  const std::string path = TempPath(".map");
  for (auto _ : state) {
    SaveLineMapFile(map, path);
    LineMap loaded;
    LoadLineMapFile(path, &loaded);
    benchmark::DoNotOptimize(loaded.landmarks.data());
  }
  state.counters["landmarks"] = static_cast<double>(map.landmarks.size());
  std::filesystem::remove(path);
}
BENCHMARK(BM_SaveAndLoadFloorMap)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mrslam

BENCHMARK_MAIN();
