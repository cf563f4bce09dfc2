#include "tests/fuzz/fuzz_targets.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "common/config/options_loader.h"
#include "common/estimator/estimator_options.pb.h"
#include "common/io/carmen_reader.h"
#include "common/io/map_file.h"
#include "common/io/recording.h"

namespace mrslam::fuzz {
namespace {

// A failed invariant is a finding: abort, so that libFuzzer and the test both stop on it.
void Require(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "fuzz invariant broken: %s\n", what);
    std::abort();
  }
}

}  // namespace

int CarmenLines(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  CarmenReadOptions options;
  options.max_stored_problems = 64;
  CarmenReader reader(&in, options);
  CarmenRecord record;
  std::optional<Time> previous_laser, previous_odometry;
  while (reader.Next(&record)) {
    const bool laser = record.type == CarmenRecord::Type::kLaser;
    const Time stamp = laser ? record.scan.stamp : record.odometry.stamp;
    std::optional<Time>& previous = laser ? previous_laser : previous_odometry;
    Require(!previous || stamp >= *previous, "each stream's records come out in time order");
    previous = stamp;
    if (record.type == CarmenRecord::Type::kLaser) {
      Require(!record.scan.ranges.empty(), "a laser record has readings");
      Require(std::isfinite(record.scan.angle_increment), "finite beam geometry");
    }
  }
  for (const LogProblem& p : reader.problems().stored()) {
    for (unsigned char c : p.detail) Require(c >= 0x20 && c < 0x7f, "problems are printable");
  }
  return 0;
}

int RecordingFrames(const uint8_t* data, size_t size) {
  // The reader works on files: one per process, rewritten per input.
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir ? dir : "/tmp") + "/mrslam_fuzz_" + std::to_string(::getpid()) + ".rec";
  }();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  if (size > 0) std::fwrite(data, 1, size, f);
  std::fclose(f);
  Recording recording;
  if (ReadRecordingFile(path, &recording).ok()) {
    uint64_t skipped = 0;
    for (const RecordingDamage& d : recording.damage) {
      Require(d.offset + d.length <= size, "damage lies inside the file");
      skipped += d.length;
    }
    Require(skipped <= size, "no more bytes skipped than the file has");
  }
  return 0;
}

int MapFile(const uint8_t* data, size_t size) {
  LineMap map;
  if (DecodeLineMapFile(std::string_view(reinterpret_cast<const char*>(data), size), &map).ok()) {
    Require(ValidateLineMap(map).ok(), "a decoded map is a valid map");
    LineMap again;
    Require(DecodeLineMapFile(EncodeLineMapFile(map), &again).ok(), "a decoded map re-encodes");
    Require(again.landmarks.size() == map.landmarks.size(), "and decodes to the same map");
  }
  return 0;
}

int OptionsText(const uint8_t* data, size_t size) {
  EstimatorOptions options;
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (ParseOptionsText(text, "fuzz", &options).ok()) (void)CheckOptions(options);
  (void)ApplyOptionOverride(text, &options);
  return 0;
}

}  // namespace mrslam::fuzz
