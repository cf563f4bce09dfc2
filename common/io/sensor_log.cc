#include "common/io/sensor_log.h"

#include <algorithm>
#include <iomanip>
#include <optional>
#include <sstream>
#include <variant>

#include "common/io/laser_mount.h"
#include "common/io/odometry_clock.h"
#include "common/io/recording.h"

namespace mrslam {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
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
  log->odometry_source = "the recording's odometry samples";
  if (summary != nullptr) {
    *summary << path << ": " << log->odometry.size() << " odometry, " << log->gyro.size()
             << " gyro, " << log->scans.size() << " scans";
    if (!recording.damage.empty())
      *summary << "; " << recording.damage.size() << " damaged region(s)";
    if (recording.duplicates > 0) {
      *summary << "; " << recording.duplicates << " frame(s) written twice, kept once";
    }
    if (recording.reordered > 0) {
      *summary << "; " << recording.reordered << " sample(s) out of stamp order on their topic";
    }
    *summary << "\n";
    for (const RecordingDamage& damage : recording.damage) {
      *summary << "  " << DescribeDamage(damage) << "\n";
    }
  }
  return Status::Ok();
}

std::vector<OdometrySample> LaserLineOdometry(const CarmenLog& carmen) {
  std::vector<OdometrySample> odometry(carmen.scans.size());
  for (size_t i = 0; i < carmen.scans.size(); ++i) {
    odometry[i].stamp = carmen.scans[i].stamp;
    odometry[i].seq = i;
    odometry[i].odom_from_robot = carmen.scan_odometry[i];
  }
  return odometry;
}

std::string Seconds(Duration d) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(3) << d.seconds();
  return os.str();
}

// Moves the ODOM stamps onto the laser clock when the two streams disagree on when the
// robot moved (odometry_clock.h says why it matters).
// Returns by how much the stamps were moved (zero: not at all).
Duration AlignOdometryClock(const CarmenLog& carmen, std::vector<OdometrySample>* odometry,
                            std::ostream* summary) {
  std::vector<Time> scan_stamps;
  scan_stamps.reserve(carmen.scans.size());
  for (const LaserScan& scan : carmen.scans) scan_stamps.push_back(scan.stamp);
  const std::optional<OdometryClockOffset> estimate =
      EstimateOdometryClockOffset(*odometry, scan_stamps, carmen.scan_odometry);
  if (!estimate || !IsClockShift(*estimate)) return Duration::Zero();
  for (OdometrySample& sample : *odometry) sample.stamp = sample.stamp - estimate->offset;
  if (summary == nullptr) return -estimate->offset;

  const bool ahead = estimate->offset > Duration::Zero();
  std::ostringstream line;  // not the caller's stream: its number format stays as it was
  line << std::setprecision(3) << "  odometry clock: the ODOM stamps run "
       << Seconds(ahead ? estimate->offset : -estimate->offset) << " s "
       << (ahead ? "ahead of" : "behind") << " the laser's (another host's clock?): "
       << "their motion matches the laser lines' poses there (mean mismatch "
       << estimate->mismatch_at_offset_m << " m over " << estimate->windows << " windows, ";
  if (estimate->windows_at_zero > 0) {
    line << estimate->mismatch_at_zero_m << " m as stamped); ";
  } else {
    line << "the two do not overlap as stamped); ";
  }
  line << "moved onto the laser clock\n";
  *summary << line.str();
  return -estimate->offset;
}

// Gives every scan one fixed mount when the laser lines' mounts wander (laser_mount.h
// says why it matters), and returns it.
std::optional<Pose2D> SteadyLaserMount(std::vector<LaserScan>* scans,
                                       const std::vector<Pose2D>& scan_odometry,
                                       std::ostream* summary) {
  std::vector<Pose2D> mounts;
  mounts.reserve(scans->size());
  for (const LaserScan& scan : *scans) mounts.push_back(scan.robot_from_laser);
  const LaserMountCheck check = CheckLaserMount(mounts, scan_odometry);
  if (!check.fixed) return std::nullopt;
  for (LaserScan& scan : *scans) scan.robot_from_laser = *check.fixed;
  if (summary == nullptr) return check.fixed;
  std::ostringstream line;  // not the caller's stream: its number format stays as it was
  line << std::setprecision(3) << "  laser mount: robot_pose^-1 * laser_pose wanders over the "
       << scans->size() << " laser lines (95 % within " << check.spread_m << " m and "
       << RadToDeg(check.spread_rad) << " deg of the median x " << check.median.x << " y "
       << check.median.y << " theta " << check.median.theta
       << "): not a mount (laser_pose written from another estimate?); every scan takes x "
       << check.fixed->x << " y " << check.fixed->y << " theta " << check.fixed->theta << ", "
       << check.how << "\n";
  *summary << line.str();
  return check.fixed;
}

Status LoadCarmen(const std::string& path, const SensorLogOptions& options, SensorLog* log,
                  std::ostream* summary) {
  CarmenLog carmen;
  Status status = ReadCarmenLog(path, options.carmen, &carmen);
  if (!status.ok()) return status;
  if (summary != nullptr) PrintCarmenSummary(path, carmen, *summary);
  const size_t odom_lines = carmen.odometry_from_laser_lines ? 0 : carmen.odometry.size();
  bool laser_lines =
      carmen.odometry_from_laser_lines || options.carmen_odometry == CarmenOdometry::kLaserLines;
  std::string why;
  if (carmen.odometry_from_laser_lines) {
    why = "the log has no ODOM lines";
  } else if (options.carmen_odometry == CarmenOdometry::kLaserLines) {
    why = "as asked";
  } else if (options.carmen_odometry == CarmenOdometry::kAuto && BunchedStamps(carmen.odometry)) {
    laser_lines = true;
    why = "the " + std::to_string(odom_lines) +
          " ODOM lines' stamps are bunched (over a tenth of the steps under 20 ms) and "
          "cannot be differenced";
  }
  if (laser_lines) {
    log->odometry = LaserLineOdometry(carmen);
    log->odometry_source = "the odometry pose on each of the " +
                           std::to_string(carmen.scans.size()) + " laser lines (" + why + ")";
  } else {
    log->odometry = std::move(carmen.odometry);
    log->odometry_source = "the " + std::to_string(log->odometry.size()) + " ODOM lines";
  }
  if (summary != nullptr) *summary << "  odometry: " << log->odometry_source << "\n";
  if (!laser_lines && options.align_odometry_clock) {
    const Duration moved = AlignOdometryClock(carmen, &log->odometry, summary);
    if (moved != Duration::Zero()) {
      log->odometry_source += ", stamps moved " + Seconds(moved) + " s onto the laser clock";
      log->corrections.push_back("ODOM stamps moved " + Seconds(moved) + " s onto the laser clock");
    }
  }
  if (options.steady_laser_mount) {
    const std::optional<Pose2D> mount =
        SteadyLaserMount(&carmen.scans, carmen.scan_odometry, summary);
    if (mount) {
      std::ostringstream phrase;
      phrase << std::setprecision(3) << "one laser mount for every scan (x " << mount->x << " y "
             << mount->y << " theta " << mount->theta << "; robot_pose^-1 * laser_pose wandered)";
      log->corrections.push_back(phrase.str());
    }
  }
  log->scans = std::move(carmen.scans);
  log->scan_odometry = std::move(carmen.scan_odometry);
  return Status::Ok();
}

}  // namespace

Status LoadSensorLog(const std::string& path, const SensorLogOptions& options, SensorLog* log,
                     std::ostream* summary) {
  *log = SensorLog{};
  Status status = EndsWith(path, ".rec") ? LoadRecording(path, log, summary)
                                         : LoadCarmen(path, options, log, summary);
  if (!status.ok()) return status;
  if (log->odometry.empty() && log->scans.empty()) {
    return Status::Error(path + ": no odometry and no laser samples");
  }
  return Status::Ok();
}

std::string CorrectionsText(const SensorLog& log) {
  std::string text;
  for (const std::string& correction : log.corrections) {
    text += (text.empty() ? "; as read: " : "; ") + correction;
  }
  return text;
}

bool BunchedStamps(const std::vector<OdometrySample>& odometry) {
  if (odometry.size() < 10) return false;
  size_t short_steps = 0;
  for (size_t i = 1; i < odometry.size(); ++i) {
    if (odometry[i].stamp - odometry[i - 1].stamp < Duration::Milliseconds(20)) ++short_steps;
  }
  return short_steps * 10 > odometry.size();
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
