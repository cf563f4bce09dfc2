#ifndef MRSLAM_COMMON_IO_CARMEN_READER_H_
#define MRSLAM_COMMON_IO_CARMEN_READER_H_

// Reader for CARMEN text logs (.clf, .log): FLASER, ROBOTLASER1 and ODOM lines, formats as
// in ../shared/datasets/README.md. The log is read line by line (a 16 MB log is never
// held whole in memory as text), sample stamps are the exact `ipc_timestamp` text parsed
// by ParseTimeSeconds, and every bad line is reported as "line N: problem", never fatal
// and never silent. Records come out in time order: the reader sorts within a bounded
// window of data time and reports what it reordered and what came too late to place.
// Ordering and lateness are per stream (laser, odometry): each is sorted within the whole
// window against its own newest record, so a stream stamped by a clock up to
// kMaxStreamClockShift apart from the other's comes out whole and in its own order,
// interleaved with the other by stamp only within the window (LoadSensorLog then aligns
// the clocks).

#include <array>
#include <cstdint>
#include <deque>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/geometry/pose2d.h"
#include "common/sensor/sensor_data.h"
#include "common/status/status.h"
#include "common/time/time.h"

namespace mrslam {

// What can be wrong with a line of a log. The line is dropped unless said otherwise.
enum class LogProblemKind : uint8_t {
  kWrongFieldCount = 0,  // fewer or more fields than the message type needs
  kNotANumber,           // a numeric field (or the stamp) does not parse
  kBadValue,             // parses, but is impossible (negative beam count, NaN pose)
  kNonFiniteRange,       // NaN/inf range readings: line kept, those beams are no-returns
  kTruncatedLastLine,    // the last line has no end of line and does not parse
  kUnknownMessageType,   // not FLASER, ROBOTLASER1 or ODOM: skipped
  kStampBackwards,       // earlier stamp than the previous line of its stream: reordered
  kLateSampleDropped,    // too late to be put in order within the window: dropped
  kImpossibleRange,      // negative, beyond 100 km or beyond a double: kept as no-returns
};
constexpr int kNumLogProblemKinds = 9;

// Short stable name of a kind ("wrong field count").
std::string_view LogProblemKindName(LogProblemKind kind);

struct LogProblem {
  uint64_t line = 0;  // 1-based line number in the log
  LogProblemKind kind = LogProblemKind::kWrongFieldCount;
  std::string detail;  // what exactly, for the user
};

// How far the two streams' clocks may be apart and still be sorted each within the whole
// reorder window (LoadSensorLog searches as far for the shift between them).
constexpr Duration kMaxStreamClockShift = Duration::Milliseconds(30000);

struct CarmenReadOptions {
  // Records are sorted within this much data time: a record older than the newest one
  // read by more than the window, and older than a record of its own stream already
  // given out, is dropped (and reported). intel.clf needs 0.9 s (its laser stamps step back by up
  // to 0.9 s).
  Duration reorder_window = Duration::Milliseconds(2000);
  // FLASER lines carry no beam geometry. As the source bags of the datasets store it
  // (../shared/datasets/README.md), beam i of n is at -pi/2 + i * pi / (n - 1).
  double flaser_angle_min = -kPi / 2.0;
  double flaser_field_of_view = kPi;
  // FLASER no-returns are coded as the maximum value (81.83, 81.91): readings at or
  // above this are no-returns (LaserScan::range_max is exclusive).
  double flaser_range_max = 81.0;
  // Readings below this are no-returns (0 is an invalid reading), for every laser type.
  double range_min = 0.01;
  // Mounting of the laser for FLASER lines, which do not give it. When unset, the reader
  // takes it from a "# static laser tf ... 'laser', (x, y, z), (qx, qy, qz, qw)" header
  // comment (as the reconstructed logs have), else identity. ROBOTLASER1 lines give it.
  std::optional<Pose2D> flaser_robot_from_laser;
  // At most this many problems are stored (all are counted).
  size_t max_stored_problems = 100000;
};

// One log record, as given out by CarmenReader.
struct CarmenRecord {
  enum class Type : uint8_t { kOdometry, kLaser };
  Type type = Type::kOdometry;
  uint64_t line = 0;        // 1-based line number in the log
  OdometrySample odometry;  // kOdometry: stamp and odom_from_robot
  LaserScan scan;           // kLaser
  Pose2D scan_odometry;     // kLaser: the odometry pose written on the laser line
};

struct CarmenStats {
  uint64_t lines = 0;          // all lines read
  uint64_t comment_lines = 0;  // starting with '#'
  uint64_t blank_lines = 0;
  uint64_t odometry_lines = 0;           // good ODOM lines
  uint64_t laser_lines = 0;              // good FLASER and ROBOTLASER1 lines
  uint64_t odometry_backward_steps = 0;  // ODOM stamp earlier than the previous ODOM's
  uint64_t laser_backward_steps = 0;     // laser stamp earlier than the previous laser's
  uint64_t reordered = 0;                // records given out before one that was read earlier
  uint64_t dropped_late = 0;
  // Where the FLASER mounting came from: "option", "header line N", or "default".
  std::string flaser_mounting_source = "default";
  Pose2D flaser_robot_from_laser;
};

// Problems of a log: every one counted by kind, the first max_stored kept with details.
class LogProblems {
 public:
  explicit LogProblems(size_t max_stored = 100000) : max_stored_(max_stored) {}
  void Add(uint64_t line, LogProblemKind kind, std::string detail);
  const std::vector<LogProblem>& stored() const { return stored_; }
  uint64_t count(LogProblemKind kind) const { return counts_[static_cast<int>(kind)]; }
  uint64_t total() const;

 private:
  size_t max_stored_;
  std::vector<LogProblem> stored_;
  std::array<uint64_t, kNumLogProblemKinds> counts_{};
};

// Reads records one at a time from a stream, in time order within the reorder window.
// Thread-compatible. The stream must outlive the reader.
class CarmenReader {
 public:
  CarmenReader(std::istream* in, CarmenReadOptions options);

  // Fills the next record in time order (ties in file order; across the two streams only
  // within the window, see the top of the file); false at the end of the
  // stream once every buffered record was given out. Scans and odometry samples get
  // consecutive `seq` numbers per stream, in the order given out.
  bool Next(CarmenRecord* record);

  const LogProblems& problems() const { return problems_; }
  const CarmenStats& stats() const { return stats_; }

 private:
  // Reads lines until one record was parsed into the buffer; false at end of stream.
  bool ReadOne();
  // Parses one line; returns whether it gave a record (placed in pending_.back()).
  bool ParseLine(std::string_view text, bool last_unterminated);
  bool ParseFlaser(CarmenRecord* record);
  bool ParseRobotLaser(CarmenRecord* record);
  // The six pose fields of a laser line from fields_[first]: false (reported as `type`
  // pose problems) for a non-number or a non-finite value.
  bool ParsePoseFields(size_t first, const char* type, double pose[6]);
  bool ParseOdometry(CarmenRecord* record);
  void ParseHeaderComment(std::string_view text);
  void Report(LogProblemKind kind, std::string detail);
  // The readings of a laser line kept as no-returns: NaN/inf, and impossible ones.
  void ReportReadings(size_t non_finite, size_t impossible, int64_t n);
  // Inserts the last parsed record into time order, or drops it when too late.
  void Schedule(CarmenRecord&& record);

  std::istream* in_;
  CarmenReadOptions options_;
  LogProblems problems_;
  CarmenStats stats_;
  std::string line_;                      // reused line buffer
  std::vector<std::string_view> fields_;  // reused field views into line_
  uint64_t line_number_ = 0;
  bool last_line_unterminated_ = false;
  bool eof_ = false;
  // Records read but not given out, sorted by (stamp, line).
  std::deque<CarmenRecord> pending_;
  CarmenRecord parsed_;  // scratch record for parsing
  std::optional<Time> newest_read_;
  std::optional<Time> newest_laser_read_;
  std::optional<Time> newest_odometry_read_;
  std::optional<Time> last_given_laser_;
  std::optional<Time> last_given_odometry_;
  std::optional<Time> previous_odometry_stamp_;
  std::optional<Time> previous_laser_stamp_;
  uint64_t next_scan_seq_ = 0;
  uint64_t next_odometry_seq_ = 0;
};

// A whole log in memory, as the offline tools use it.
struct CarmenLog {
  // ODOM lines, time ordered; for a log without ODOM lines (mit-csail.clf), one sample
  // per laser line from its odom_x odom_y odom_theta (odometry_from_laser_lines is set).
  std::vector<OdometrySample> odometry;
  bool odometry_from_laser_lines = false;
  std::vector<LaserScan> scans;       // FLASER and ROBOTLASER1, time ordered
  std::vector<Pose2D> scan_odometry;  // parallel to scans: odometry pose on the line
  std::vector<uint64_t> scan_lines;   // parallel to scans: line numbers in the log
  std::vector<LogProblem> problems;   // the stored problems (see problem_counts)
  std::array<uint64_t, kNumLogProblemKinds> problem_counts{};
  CarmenStats stats;
};

// Reads the log at `path`. Problems in lines are in log->problems, not in the status;
// the status is an error when the file cannot be read or holds no laser or odometry
// line at all (the log is filled as far as it was read).
Status ReadCarmenLog(const std::string& path, const CarmenReadOptions& options, CarmenLog* log);

// Prints what was read and the problems: one line per kind with its count and the first
// few line numbers, e.g. "  stamp goes backwards: 1233 (lines 812, 990, ...)".
void PrintCarmenSummary(const std::string& path, const CarmenLog& log, std::ostream& os,
                        int max_lines_per_kind = 5);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_IO_CARMEN_READER_H_
