#include "common/io/carmen_writer.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

namespace mrslam {
namespace {

// Geometry tolerance for FitsFlaser: the reader computes pi / (n - 1) itself.
constexpr double kFlaserAngleTolerance = 1e-9;
constexpr double kMountTolerance = 1e-12;
// ROBOTLASER1 header values we have no source for.
constexpr int kSickLaserType = 0;
constexpr double kLaserAccuracy = 0.01;  // m

std::string Fixed(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, v);
  return buffer;
}

}  // namespace

std::string FormatCarmenStamp(Time stamp) {
  const int64_t ns = stamp.ns();
  const bool negative = ns < 0;
  // |ns| rounded to microseconds, in unsigned arithmetic (safe at int64 min).
  const uint64_t magnitude = negative ? 0 - static_cast<uint64_t>(ns) : static_cast<uint64_t>(ns);
  const uint64_t us = (magnitude + 500) / 1000;
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%s%llu.%06llu", negative && us > 0 ? "-" : "",
                static_cast<unsigned long long>(us / 1000000),
                static_cast<unsigned long long>(us % 1000000));
  return buffer;
}

bool FitsFlaser(const LaserScan& scan) {
  const size_t n = scan.ranges.size();
  if (n < 2) return false;
  const Pose2D& mount = scan.robot_from_laser;
  return std::abs(scan.angle_min + kPi / 2) < kFlaserAngleTolerance &&
         std::abs(scan.angle_increment * static_cast<double>(n - 1) - kPi) <
             kFlaserAngleTolerance * static_cast<double>(n) &&
         std::abs(mount.x) < kMountTolerance && std::abs(mount.y) < kMountTolerance &&
         std::abs(mount.theta) < kMountTolerance;
}

CarmenWriter::CarmenWriter(std::ostream* out, CarmenWriterOptions options)
    : out_(out), options_(std::move(options)) {}

void CarmenWriter::WriteComment(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) *out_ << "# " << line << "\n";
}

Status CarmenWriter::WriteOdometry(const OdometrySample& sample) {
  if (!sample.odom_from_robot) {
    return Status::Error("odometry sample " + std::to_string(sample.seq) +
                         " has no integrated pose: ODOM needs one");
  }
  const Pose2D& p = *sample.odom_from_robot;
  const Eigen::Vector2d velocity = sample.velocity.value_or(Eigen::Vector2d::Zero());
  const std::string stamp = FormatCarmenStamp(sample.stamp);
  *out_ << "ODOM " << Fixed(p.x, 6) << " " << Fixed(p.y, 6) << " " << Fixed(p.theta, 6) << " "
        << Fixed(velocity.x(), 6) << " " << Fixed(velocity.y(), 6) << " 0.000000 " << stamp << " "
        << options_.hostname << " " << stamp << "\n";
  ++odometry_lines_;
  return out_->good() ? Status::Ok() : Status::Error("write error");
}

Status CarmenWriter::WriteScan(const LaserScan& scan, const Pose2D& odom_from_robot) {
  if (scan.ranges.size() < 2) return Status::Error("a CARMEN laser line needs two beams");
  bool flaser = options_.laser_message == CarmenWriterOptions::LaserMessage::kFlaser;
  if (options_.laser_message == CarmenWriterOptions::LaserMessage::kAuto) flaser = FitsFlaser(scan);
  if (flaser && !FitsFlaser(scan)) {
    return Status::Error("scan " + std::to_string(scan.seq) +
                         " does not have FLASER's geometry (-90..+90 deg, laser at the robot "
                         "origin): write ROBOTLASER1");
  }
  const std::string stamp = FormatCarmenStamp(scan.stamp);
  const int decimals = options_.range_decimals;
  auto pose_fields = [](const Pose2D& p) {
    return Fixed(p.x, 6) + " " + Fixed(p.y, 6) + " " + Fixed(p.theta, 6);
  };
  std::string line;
  line.reserve(scan.ranges.size() * 8 + 256);
  if (flaser) {
    line += "FLASER " + std::to_string(scan.ranges.size());
    for (float r : scan.ranges) line += " " + Fixed(r, decimals);
    // The rebuilt logs repeat the odometry pose as the laser pose: so do we.
    line += " " + pose_fields(odom_from_robot) + " " + pose_fields(odom_from_robot);
  } else {
    const double fov = scan.angle_increment * static_cast<double>(scan.ranges.size() - 1);
    line += "ROBOTLASER1 " + std::to_string(kSickLaserType) + " " + Fixed(scan.angle_min, 9) + " " +
            Fixed(fov, 9) + " " + Fixed(scan.angle_increment, 9) + " " + Fixed(scan.range_max, 4) +
            " " + Fixed(kLaserAccuracy, 4) + " 0 " + std::to_string(scan.ranges.size());
    for (float r : scan.ranges) line += " " + Fixed(r, decimals);
    line += " 0 " + pose_fields(odom_from_robot * scan.robot_from_laser) + " " +
            pose_fields(odom_from_robot) + " 0.000000 0.000000 0.000000 0.000000 0.000000";
  }
  *out_ << line << " " << stamp << " " << options_.hostname << " " << stamp << "\n";
  ++laser_lines_;
  return out_->good() ? Status::Ok() : Status::Error("write error");
}

std::optional<Pose2D> OdometryPoseAt(const std::vector<OdometrySample>& sorted, Time stamp) {
  // First sample later than `stamp`; the samples before it are at or before `stamp`.
  const auto first_later =
      std::upper_bound(sorted.begin(), sorted.end(), stamp,
                       [](Time t, const OdometrySample& s) { return t < s.stamp; });
  auto before = std::make_reverse_iterator(first_later);
  while (before != sorted.rend() && !before->odom_from_robot) ++before;
  if (before == sorted.rend()) return std::nullopt;
  const Pose2D& a = *before->odom_from_robot;
  if (before->stamp == stamp) return a;
  auto after = first_later;
  while (after != sorted.end() && !after->odom_from_robot) ++after;
  if (after == sorted.end()) return a;
  const Pose2D& b = *after->odom_from_robot;
  const double u =
      SecondsBetween(before->stamp, stamp) / SecondsBetween(before->stamp, after->stamp);
  return Pose2D(a.x + u * (b.x - a.x), a.y + u * (b.y - a.y),
                a.theta + u * AngleDifference(b.theta, a.theta));
}

Status WriteCarmenLog(const std::string& path, const std::vector<OdometrySample>& odometry,
                      const std::vector<LaserScan>& scans, const std::vector<std::string>& comments,
                      const CarmenWriterOptions& options, CarmenWriteSummary* summary) {
  std::ofstream out(path);
  if (!out) return Status::Error("cannot create " + path + ": " + std::strerror(errno));
  std::vector<OdometrySample> sorted_odometry = odometry;
  std::stable_sort(
      sorted_odometry.begin(), sorted_odometry.end(),
      [](const OdometrySample& a, const OdometrySample& b) { return a.stamp < b.stamp; });
  std::vector<const LaserScan*> sorted_scans;
  for (const LaserScan& s : scans) sorted_scans.push_back(&s);
  std::stable_sort(sorted_scans.begin(), sorted_scans.end(),
                   [](const LaserScan* a, const LaserScan* b) { return a->stamp < b->stamp; });
  CarmenWriter writer(&out, options);
  for (const std::string& comment : comments) writer.WriteComment(comment);
  CarmenWriteSummary result;
  size_t i = 0, j = 0;
  while (i < sorted_odometry.size() || j < sorted_scans.size()) {
    const bool odometry_next =
        j == sorted_scans.size() ||
        (i < sorted_odometry.size() && sorted_odometry[i].stamp <= sorted_scans[j]->stamp);
    if (odometry_next) {
      const OdometrySample& s = sorted_odometry[i++];
      if (!s.odom_from_robot) {
        ++result.skipped_odometry;
        continue;
      }
      Status status = writer.WriteOdometry(s);
      if (!status.ok()) return Status::Error(path + ": " + status.message());
    } else {
      const LaserScan& scan = *sorted_scans[j++];
      const std::optional<Pose2D> pose = OdometryPoseAt(sorted_odometry, scan.stamp);
      if (!pose) {
        ++result.skipped_scans;
        continue;
      }
      Status status = writer.WriteScan(scan, *pose);
      if (!status.ok()) return Status::Error(path + ": " + status.message());
    }
  }
  out.close();
  if (!out) return Status::Error("cannot write " + path);
  result.odometry_lines = writer.odometry_lines();
  result.laser_lines = writer.laser_lines();
  if (summary != nullptr) *summary = result;
  return Status::Ok();
}

}  // namespace mrslam
