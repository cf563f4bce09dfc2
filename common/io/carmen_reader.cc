#include "common/io/carmen_reader.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <iterator>
#include <limits>
#include <ostream>
#include <utility>

namespace mrslam {
namespace {

constexpr size_t kMaxReadings = 100000;  // more beams than any laser has: a corrupt count

// Fields needed by each message type besides the readings (see the formats in the header).
constexpr size_t kOdomFields = 10;         // ODOM x y theta tv rv accel ipc host logger
constexpr size_t kFlaserExtraFields = 11;  // FLASER n [n] x y theta ox oy ot ipc host logger
// ROBOTLASER1 type start fov res max acc mode n [n] m [m] lx ly lt rx ry rt tv rv fsd ssd
// turn ipc host logger
constexpr size_t kRobotLaserExtraFields = 24;

bool ParseDouble(std::string_view text, double* value) {
  if (text.empty()) return false;
  const char* begin = text.data();
  if (*begin == '+') ++begin;  // from_chars does not take a leading '+'
  const auto [end, ec] = std::from_chars(begin, text.data() + text.size(), *value);
  return ec == std::errc() && end == text.data() + text.size();
}

bool ParseCount(std::string_view text, int64_t* value) {
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return ec == std::errc() && end == text.data() + text.size();
}

void SplitFields(std::string_view text, std::vector<std::string_view>* fields) {
  fields->clear();
  size_t i = 0;
  const size_t n = text.size();
  while (i < n) {
    while (i < n && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
    const size_t start = i;
    while (i < n && text[i] != ' ' && text[i] != '\t' && text[i] != '\r') ++i;
    if (i > start) fields->push_back(text.substr(start, i - start));
  }
}

// A field as it can be shown to a user: bytes that are not printable ASCII (terminal
// escape sequences, binary garbage) as \xNN.
std::string Quoted(std::string_view text) {
  constexpr size_t kMaxShown = 24;
  std::string out = "'";
  for (unsigned char c : text.substr(0, kMaxShown)) {
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out.push_back(static_cast<char>(c));
    } else {
      char escaped[5];
      std::snprintf(escaped, sizeof(escaped), "\\x%02x", c);
      out += escaped;
    }
  }
  if (text.size() > kMaxShown) out += "...";
  return out + "'";
}

// A laser reading: a number, or one beyond a double (1e999, 1e-400), which is a reading all
// the same: +-inf or 0 then, a no-return the caller reports with the impossible ones.
bool ParseReading(std::string_view text, double* value, bool* beyond_double) {
  *beyond_double = false;
  if (ParseDouble(text, value)) return true;
  if (text.empty()) return false;
  const std::string copy(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(copy.c_str(), &end);
  if (end != copy.c_str() + copy.size() || errno != ERANGE) return false;
  *value = v;
  *beyond_double = true;
  return true;
}

// A range no laser measures: negative, beyond 100 km, or beyond what a float holds.
bool ImpossibleReading(double r, bool beyond_double) {
  return beyond_double || (std::isfinite(r) && (r < 0.0 || r > 1e5));
}

std::string FormatSeconds(Duration d) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6f", d.seconds());
  return buffer;
}

}  // namespace

std::string_view LogProblemKindName(LogProblemKind kind) {
  switch (kind) {
    case LogProblemKind::kWrongFieldCount:
      return "wrong field count";
    case LogProblemKind::kNotANumber:
      return "not a number";
    case LogProblemKind::kBadValue:
      return "bad value";
    case LogProblemKind::kNonFiniteRange:
      return "NaN/inf ranges (kept as no-returns)";
    case LogProblemKind::kTruncatedLastLine:
      return "truncated last line";
    case LogProblemKind::kUnknownMessageType:
      return "unknown message type (skipped)";
    case LogProblemKind::kStampBackwards:
      return "stamp goes backwards (reordered)";
    case LogProblemKind::kLateSampleDropped:
      return "too late to reorder (dropped)";
    case LogProblemKind::kImpossibleRange:
      return "negative or impossible ranges (kept as no-returns)";
  }
  return "unknown problem";
}

void LogProblems::Add(uint64_t line, LogProblemKind kind, std::string detail) {
  ++counts_[static_cast<int>(kind)];
  if (stored_.size() < max_stored_) stored_.push_back({line, kind, std::move(detail)});
}

uint64_t LogProblems::total() const {
  uint64_t sum = 0;
  for (uint64_t c : counts_) sum += c;
  return sum;
}

CarmenReader::CarmenReader(std::istream* in, CarmenReadOptions options)
    : in_(in), options_(std::move(options)), problems_(options_.max_stored_problems) {
  if (options_.flaser_robot_from_laser) {
    stats_.flaser_robot_from_laser = *options_.flaser_robot_from_laser;
    stats_.flaser_mounting_source = "option";
  }
  fields_.reserve(1024);
}

void CarmenReader::Report(LogProblemKind kind, std::string detail) {
  // A last line without an end of line that does not parse was cut off while writing.
  if (last_line_unterminated_ && kind != LogProblemKind::kNonFiniteRange &&
      kind != LogProblemKind::kImpossibleRange && kind != LogProblemKind::kStampBackwards &&
      kind != LogProblemKind::kLateSampleDropped) {
    detail = "no end of line and " + detail;
    kind = LogProblemKind::kTruncatedLastLine;
  }
  problems_.Add(line_number_, kind, std::move(detail));
}

void CarmenReader::ReportReadings(size_t non_finite, size_t impossible, int64_t n) {
  if (non_finite > 0) {
    Report(LogProblemKind::kNonFiniteRange,
           std::to_string(non_finite) + " of " + std::to_string(n) + " readings NaN/inf");
  }
  if (impossible > 0) {
    Report(LogProblemKind::kImpossibleRange,
           std::to_string(impossible) + " of " + std::to_string(n) +
               " readings negative, beyond 100 km or beyond a double");
  }
}

void CarmenReader::ParseHeaderComment(std::string_view text) {
  if (options_.flaser_robot_from_laser) return;
  if (text.find("static laser tf") == std::string_view::npos) return;
  const size_t at = text.find("'laser', (");
  if (at == std::string_view::npos) return;
  // line_ is a std::string, so the view's data is NUL terminated at the line's end.
  double x, y, z, qx, qy, qz, qw;
  if (std::sscanf(text.data() + at, "'laser', (%lf, %lf, %lf), (%lf, %lf, %lf, %lf)", &x, &y, &z,
                  &qx, &qy, &qz, &qw) != 7) {
    Report(LogProblemKind::kBadValue, "laser mounting comment does not parse; using identity");
    return;
  }
  // Yaw of a quaternion, for a mounting rotated about z only (planar laser).
  const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
  stats_.flaser_robot_from_laser = Pose2D(x, y, yaw);
  stats_.flaser_mounting_source = "header line " + std::to_string(line_number_);
}

bool CarmenReader::ParseOdometry(CarmenRecord* record) {
  if (fields_.size() != kOdomFields) {
    Report(LogProblemKind::kWrongFieldCount, "ODOM needs " + std::to_string(kOdomFields) +
                                                 " fields, has " + std::to_string(fields_.size()));
    return false;
  }
  double pose[3];
  for (int k = 0; k < 3; ++k) {
    if (!ParseDouble(fields_[1 + k], &pose[k])) {
      Report(LogProblemKind::kNotANumber,
             "ODOM field " + std::to_string(2 + k) + " " + Quoted(fields_[1 + k]));
      return false;
    }
    if (!std::isfinite(pose[k])) {
      Report(LogProblemKind::kBadValue, "ODOM pose is not finite");
      return false;
    }
  }
  record->type = CarmenRecord::Type::kOdometry;
  record->odometry = OdometrySample();
  record->odometry.odom_from_robot = Pose2D(pose[0], pose[1], pose[2]);
  return true;
}

bool CarmenReader::ParsePoseFields(size_t first, const char* type, double pose[6]) {
  for (int k = 0; k < 6; ++k) {
    const std::string_view f = fields_[first + k];
    if (!ParseDouble(f, &pose[k])) {
      Report(LogProblemKind::kNotANumber, std::string(type) + " pose field " + Quoted(f));
      return false;
    }
    if (!std::isfinite(pose[k])) {
      Report(LogProblemKind::kBadValue, std::string(type) + " pose is not finite");
      return false;
    }
  }
  return true;
}

bool CarmenReader::ParseFlaser(CarmenRecord* record) {
  int64_t n = 0;
  if (fields_.size() < 2 || !ParseCount(fields_[1], &n)) {
    Report(fields_.size() < 2 ? LogProblemKind::kWrongFieldCount : LogProblemKind::kNotANumber,
           fields_.size() < 2 ? "FLASER without a beam count"
                              : "FLASER beam count " + Quoted(fields_[1]));
    return false;
  }
  if (n < 2 || n > static_cast<int64_t>(kMaxReadings)) {
    Report(LogProblemKind::kBadValue, "FLASER beam count " + std::to_string(n));
    return false;
  }
  const size_t count = static_cast<size_t>(n);
  if (fields_.size() != count + kFlaserExtraFields) {
    Report(LogProblemKind::kWrongFieldCount, "FLASER with " + std::to_string(n) +
                                                 " readings needs " +
                                                 std::to_string(count + kFlaserExtraFields) +
                                                 " fields, has " + std::to_string(fields_.size()));
    return false;
  }
  LaserScan& scan = record->scan;
  scan.ranges.resize(count);
  size_t non_finite = 0, impossible = 0;
  for (size_t i = 0; i < count; ++i) {
    double r;
    bool beyond_double = false;
    if (!ParseReading(fields_[2 + i], &r, &beyond_double)) {
      Report(LogProblemKind::kNotANumber,
             "FLASER reading " + std::to_string(i + 1) + " " + Quoted(fields_[2 + i]));
      return false;
    }
    if (ImpossibleReading(r, beyond_double)) {
      ++impossible;
      r = std::numeric_limits<double>::quiet_NaN();  // a no-return, whatever it said
    } else if (!std::isfinite(r)) {
      ++non_finite;
    }
    scan.ranges[i] = static_cast<float>(r);
  }
  double pose[6];
  if (!ParsePoseFields(2 + count, "FLASER", pose)) return false;
  ReportReadings(non_finite, impossible, n);
  record->type = CarmenRecord::Type::kLaser;
  scan.angle_min = options_.flaser_angle_min;
  scan.angle_increment = options_.flaser_field_of_view / static_cast<double>(n - 1);
  scan.range_min = options_.range_min;
  scan.range_max = options_.flaser_range_max;
  scan.robot_from_laser = stats_.flaser_robot_from_laser;
  PutBeamsInBearingOrder(&scan);  // a negative flaser_field_of_view
  record->scan_odometry = Pose2D(pose[3], pose[4], pose[5]);
  return true;
}

bool CarmenReader::ParseRobotLaser(CarmenRecord* record) {
  constexpr size_t kCountField = 8;
  int64_t n = 0;
  if (fields_.size() < kCountField + 2 || !ParseCount(fields_[kCountField], &n)) {
    Report(fields_.size() < kCountField + 2 ? LogProblemKind::kWrongFieldCount
                                            : LogProblemKind::kNotANumber,
           "ROBOTLASER1 beam count missing or not a number");
    return false;
  }
  if (n < 2 || n > static_cast<int64_t>(kMaxReadings)) {
    Report(LogProblemKind::kBadValue, "ROBOTLASER1 beam count " + std::to_string(n));
    return false;
  }
  const size_t count = static_cast<size_t>(n);
  const size_t remission_field = kCountField + 1 + count;
  int64_t m = 0;
  if (fields_.size() <= remission_field || !ParseCount(fields_[remission_field], &m) || m < 0 ||
      m > static_cast<int64_t>(kMaxReadings)) {
    Report(fields_.size() <= remission_field ? LogProblemKind::kWrongFieldCount
                                             : LogProblemKind::kNotANumber,
           "ROBOTLASER1 remission count missing or bad");
    return false;
  }
  const size_t needed = count + static_cast<size_t>(m) + kRobotLaserExtraFields;
  if (fields_.size() != needed) {
    Report(LogProblemKind::kWrongFieldCount, "ROBOTLASER1 with " + std::to_string(n) +
                                                 " readings and " + std::to_string(m) +
                                                 " remissions needs " + std::to_string(needed) +
                                                 " fields, has " + std::to_string(fields_.size()));
    return false;
  }
  double header[6];  // laser_type start_angle fov resolution max_range accuracy
  for (int k = 0; k < 6; ++k) {
    if (!ParseDouble(fields_[1 + k], &header[k]) || !std::isfinite(header[k])) {
      Report(LogProblemKind::kNotANumber, "ROBOTLASER1 field " + Quoted(fields_[1 + k]));
      return false;
    }
  }
  if (header[3] == 0.0 || header[4] <= 0.0) {
    Report(LogProblemKind::kBadValue, "ROBOTLASER1 zero angular resolution or max range");
    return false;
  }
  LaserScan& scan = record->scan;
  scan.ranges.resize(count);
  size_t non_finite = 0, impossible = 0;
  for (size_t i = 0; i < count; ++i) {
    double r;
    bool beyond_double = false;
    if (!ParseReading(fields_[kCountField + 1 + i], &r, &beyond_double)) {
      Report(LogProblemKind::kNotANumber, "ROBOTLASER1 reading " + std::to_string(i + 1) + " " +
                                              Quoted(fields_[kCountField + 1 + i]));
      return false;
    }
    if (ImpossibleReading(r, beyond_double)) {
      ++impossible;
      r = std::numeric_limits<double>::quiet_NaN();
    } else if (!std::isfinite(r)) {
      ++non_finite;
    }
    scan.ranges[i] = static_cast<float>(r);
  }
  const size_t pose_field = remission_field + 1 + static_cast<size_t>(m);
  double pose[6];  // laser pose, robot pose (both in the odometry frame)
  if (!ParsePoseFields(pose_field, "ROBOTLASER1", pose)) return false;
  ReportReadings(non_finite, impossible, n);
  record->type = CarmenRecord::Type::kLaser;
  scan.angle_min = header[1];
  scan.angle_increment = header[3];
  scan.range_min = options_.range_min;
  scan.range_max = header[4];
  const Pose2D odom_from_laser(pose[0], pose[1], pose[2]);
  const Pose2D odom_from_robot(pose[3], pose[4], pose[5]);
  scan.robot_from_laser = odom_from_robot.inverse() * odom_from_laser;
  PutBeamsInBearingOrder(&scan);
  record->scan_odometry = odom_from_robot;
  return true;
}

bool CarmenReader::ParseLine(std::string_view text, bool last_unterminated) {
  last_line_unterminated_ = last_unterminated;
  SplitFields(text, &fields_);
  if (fields_.empty()) {
    ++stats_.blank_lines;
    return false;
  }
  if (fields_[0][0] == '#') {
    ++stats_.comment_lines;
    ParseHeaderComment(text);
    return false;
  }
  const std::string_view type = fields_[0];
  bool ok = false;
  if (type == "FLASER") {
    ok = ParseFlaser(&parsed_);
  } else if (type == "ROBOTLASER1") {
    ok = ParseRobotLaser(&parsed_);
  } else if (type == "ODOM") {
    ok = ParseOdometry(&parsed_);
  } else {
    Report(LogProblemKind::kUnknownMessageType, "type " + Quoted(type));
    return false;
  }
  if (!ok) return false;
  // Every type ends with ipc_timestamp hostname logger_timestamp; the sample stamp is
  // the ipc_timestamp, parsed exactly from its text.
  const std::string_view stamp_text = fields_[fields_.size() - 3];
  const std::optional<Time> stamp = ParseTimeSeconds(stamp_text);
  if (!stamp) {
    Report(LogProblemKind::kNotANumber, "ipc_timestamp " + Quoted(stamp_text));
    return false;
  }
  parsed_.line = line_number_;
  const bool laser = parsed_.type == CarmenRecord::Type::kLaser;
  if (laser) {
    parsed_.scan.stamp = *stamp;
  } else {
    parsed_.odometry.stamp = *stamp;
  }
  std::optional<Time>& previous = laser ? previous_laser_stamp_ : previous_odometry_stamp_;
  const bool backwards = previous && *stamp < *previous;
  if (backwards) ++(laser ? stats_.laser_backward_steps : stats_.odometry_backward_steps);
  const Duration step = previous ? *stamp - *previous : Duration::Zero();
  previous = *stamp;
  ++(laser ? stats_.laser_lines : stats_.odometry_lines);

  // Late only against its own stream: a stream stamped by a clock that runs behind the
  // other's by more than the window still comes out whole, in its own order.
  const std::optional<Time>& last_given = laser ? last_given_laser_ : last_given_odometry_;
  if (last_given && *stamp < *last_given) {
    ++stats_.dropped_late;
    const std::string stream = laser ? "laser" : "odometry";
    Report(LogProblemKind::kLateSampleDropped,
           stream + " stamp " + FormatSeconds(*stamp - *last_given) + " s before the last " +
               stream + " record given out (window " + FormatSeconds(options_.reorder_window) +
               " s)");
    return false;
  }
  if (backwards) {
    Report(LogProblemKind::kStampBackwards, std::string(laser ? "laser" : "odometry") + " stamp " +
                                                FormatSeconds(-step) +
                                                " s before the previous one");
  }
  Schedule(std::move(parsed_));
  return true;
}

void CarmenReader::Schedule(CarmenRecord&& record) {
  const bool record_is_laser = record.type == CarmenRecord::Type::kLaser;
  const Time stamp = record_is_laser ? record.scan.stamp : record.odometry.stamp;
  auto stamp_of = [](const CarmenRecord& r) {
    return r.type == CarmenRecord::Type::kLaser ? r.scan.stamp : r.odometry.stamp;
  };
  // Insert after every pending record with a stamp <= this one (ties keep file order).
  auto it = pending_.end();
  while (it != pending_.begin() && stamp < stamp_of(*std::prev(it))) --it;
  if (it != pending_.end()) ++stats_.reordered;
  pending_.insert(it, std::move(record));
  if (!newest_read_ || stamp > *newest_read_) newest_read_ = stamp;
  std::optional<Time>& newest_of_stream =
      record_is_laser ? newest_laser_read_ : newest_odometry_read_;
  if (!newest_of_stream || stamp > *newest_of_stream) newest_of_stream = stamp;
}

bool CarmenReader::ReadOne() {
  while (!eof_) {
    if (!std::getline(*in_, line_)) {
      eof_ = true;
      break;
    }
    ++line_number_;
    ++stats_.lines;
    // getline sets eof when the last line ended without '\n'.
    if (ParseLine(line_, in_->eof())) return true;
  }
  return false;
}

bool CarmenReader::Next(CarmenRecord* record) {
  auto stamp_of = [](const CarmenRecord& r) {
    return r.type == CarmenRecord::Type::kLaser ? r.scan.stamp : r.odometry.stamp;
  };
  // Read until the oldest pending record is older than the newest of its own stream by
  // more than the window (nothing later read may go before it any more), or the stream
  // ends. Its own stream's: a stream stamped by a clock running ahead of the other's
  // would otherwise leave the other none of the window (intel's laser lines step back by
  // 0.9 s). Past the clock shifts that LoadSensorLog looks for, the newest of either
  // stream settles it, so that a stream that stopped does not hold the rest in memory.
  auto settled = [&](const CarmenRecord& r) {
    const Time t = stamp_of(r);
    const std::optional<Time>& own =
        r.type == CarmenRecord::Type::kLaser ? newest_laser_read_ : newest_odometry_read_;
    return *own - t > options_.reorder_window ||
           *newest_read_ - t > options_.reorder_window + kMaxStreamClockShift;
  };
  while (!eof_ && (pending_.empty() || !settled(pending_.front()))) ReadOne();
  if (pending_.empty()) return false;
  *record = std::move(pending_.front());
  pending_.pop_front();
  if (record->type == CarmenRecord::Type::kLaser) {
    last_given_laser_ = stamp_of(*record);
    record->scan.seq = next_scan_seq_++;
  } else {
    last_given_odometry_ = stamp_of(*record);
    record->odometry.seq = next_odometry_seq_++;
  }
  return true;
}

Status ReadCarmenLog(const std::string& path, const CarmenReadOptions& options, CarmenLog* log) {
  *log = CarmenLog();
  std::ifstream in(path);
  if (!in) return Status::Error("cannot open CARMEN log " + path);
  CarmenReader reader(&in, options);
  CarmenRecord record;
  while (reader.Next(&record)) {
    if (record.type == CarmenRecord::Type::kLaser) {
      log->scans.push_back(std::move(record.scan));
      log->scan_odometry.push_back(record.scan_odometry);
      log->scan_lines.push_back(record.line);
      record.scan = LaserScan();
    } else {
      log->odometry.push_back(record.odometry);
    }
  }
  if (in.bad()) return Status::Error("read error in " + path);
  log->problems = reader.problems().stored();
  for (int k = 0; k < kNumLogProblemKinds; ++k) {
    log->problem_counts[k] = reader.problems().count(static_cast<LogProblemKind>(k));
  }
  log->stats = reader.stats();
  if (log->odometry.empty() && !log->scans.empty()) {
    // No ODOM lines (mit-csail.clf): the odometry is the pose written on each laser line.
    log->odometry_from_laser_lines = true;
    log->odometry.reserve(log->scans.size());
    for (size_t i = 0; i < log->scans.size(); ++i) {
      OdometrySample sample;
      sample.stamp = log->scans[i].stamp;
      sample.seq = i;
      sample.odom_from_robot = log->scan_odometry[i];
      log->odometry.push_back(sample);
    }
  }
  if (log->scans.empty() && log->odometry.empty()) {
    return Status::Error("no FLASER, ROBOTLASER1 or ODOM line in " + path + " (" +
                         std::to_string(log->stats.lines) + " lines)");
  }
  return Status::Ok();
}

void PrintCarmenSummary(const std::string& path, const CarmenLog& log, std::ostream& os,
                        int max_lines_per_kind) {
  const CarmenStats& s = log.stats;
  os << path << ": " << s.lines << " lines: " << log.scans.size() << " scans, " << s.odometry_lines
     << " ODOM, " << s.comment_lines << " comments, " << s.blank_lines << " blank\n";
  if (log.odometry_from_laser_lines) {
    os << "  no ODOM lines: odometry taken from the " << log.odometry.size() << " laser lines\n";
  }
  os << "  FLASER mounting (" << s.flaser_mounting_source << "): x " << s.flaser_robot_from_laser.x
     << " y " << s.flaser_robot_from_laser.y << " theta " << s.flaser_robot_from_laser.theta
     << "\n";
  os << "  time order: " << s.laser_backward_steps << " laser and " << s.odometry_backward_steps
     << " odometry backward steps; " << s.reordered << " records reordered, " << s.dropped_late
     << " dropped as too late\n";
  uint64_t total = 0;
  for (uint64_t c : log.problem_counts) total += c;
  if (total == 0) {
    os << "  no problems\n";
    return;
  }
  os << "  problems: " << total << "\n";
  for (int k = 0; k < kNumLogProblemKinds; ++k) {
    const uint64_t count = log.problem_counts[k];
    if (count == 0) continue;
    const auto kind = static_cast<LogProblemKind>(k);
    os << "    " << LogProblemKindName(kind) << ": " << count;
    int shown = 0;
    for (const LogProblem& p : log.problems) {
      if (p.kind != kind) continue;
      os << (shown == 0 ? " (line " : ", line ") << p.line << ": " << p.detail;
      if (++shown == max_lines_per_kind) break;
    }
    if (shown > 0) os << (static_cast<uint64_t>(shown) < count ? ", ...)" : ")");
    os << "\n";
  }
}

}  // namespace mrslam
