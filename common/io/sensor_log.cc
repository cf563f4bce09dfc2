#include "common/io/sensor_log.h"

#include <algorithm>
#include <variant>

#include "common/io/carmen_reader.h"
#include "common/io/recording.h"

namespace mrslam {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

Status LoadRecording(const std::string& path, SensorLog* log, std::ostream* summary) {
  Recording recording;
  Status status = ReadRecordingFile(path, &recording);
  if (!status.ok()) return status;
  for (RecordedSample& sample : recording.samples) {
    if (auto* o = std::get_if<OdometrySample>(&sample.payload)) {
      log->odometry.push_back(std::move(*o));
    } else if (auto* g = std::get_if<YawRateSample>(&sample.payload)) {
      log->gyro.push_back(*g);
    } else if (auto* s = std::get_if<LaserScan>(&sample.payload)) {
      log->scans.push_back(std::move(*s));
    }
  }
  // A recording keeps arrival order; fusion needs stamp order.
  auto by_stamp = [](const auto& a, const auto& b) { return a.stamp < b.stamp; };
  std::stable_sort(log->odometry.begin(), log->odometry.end(), by_stamp);
  std::stable_sort(log->gyro.begin(), log->gyro.end(), by_stamp);
  std::stable_sort(log->scans.begin(), log->scans.end(), by_stamp);
  if (summary != nullptr) {
    *summary << path << ": " << log->odometry.size() << " odometry, " << log->gyro.size()
             << " gyro, " << log->scans.size() << " scans";
    if (!recording.damage.empty()) *summary << "; " << recording.damage.size() << " damaged region(s)";
    *summary << "\n";
  }
  return Status::Ok();
}

}  // namespace

Status LoadSensorLog(const std::string& path, SensorLog* log, std::ostream* summary) {
  *log = SensorLog{};
  if (EndsWith(path, ".rec")) {
    Status status = LoadRecording(path, log, summary);
    if (!status.ok()) return status;
  } else {
    CarmenLog carmen;
    Status status = ReadCarmenLog(path, CarmenReadOptions{}, &carmen);
    if (!status.ok()) return status;
    if (summary != nullptr) PrintCarmenSummary(path, carmen, *summary);
    log->odometry = std::move(carmen.odometry);
    log->scans = std::move(carmen.scans);
  }
  if (log->odometry.empty() && log->scans.empty()) {
    return Status::Error(path + ": no odometry and no laser samples");
  }
  return Status::Ok();
}

std::vector<SensorEvent> MergeByStamp(const SensorLog& log) {
  std::vector<SensorEvent> events;
  events.reserve(log.odometry.size() + log.gyro.size() + log.scans.size());
  for (size_t i = 0; i < log.odometry.size(); ++i) {
    events.push_back({log.odometry[i].stamp, SensorEvent::Kind::kOdometry, i});
  }
  for (size_t i = 0; i < log.gyro.size(); ++i) {
    events.push_back({log.gyro[i].stamp, SensorEvent::Kind::kGyro, i});
  }
  for (size_t i = 0; i < log.scans.size(); ++i) {
    events.push_back({log.scans[i].stamp, SensorEvent::Kind::kScan, i});
  }
  std::sort(events.begin(), events.end(), [](const SensorEvent& a, const SensorEvent& b) {
    if (a.stamp != b.stamp) return a.stamp < b.stamp;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.index < b.index;
  });
  return events;
}

}  // namespace mrslam
