#ifndef MRSLAM_COMMON_IO_SENSOR_LOG_H_
#define MRSLAM_COMMON_IO_SENSOR_LOG_H_

// The one way in for logs: a whole log's sensor inputs in memory, from a CARMEN text log
// (.clf, .log) or a recording (.rec: what mrslam-recorder and `mrslam sim` write, the gyro
// included), and their merge into one stamp-ordered sequence. The acquisition service
// replays this sequence over DDS and `mrslam slam` feeds it to the estimator, so both see
// the same samples in the same order; `mrslam lines` and `mrslam holds` read it too.

#include <ostream>
#include <string>
#include <vector>

#include "common/geometry/pose2d.h"
#include "common/io/carmen_reader.h"
#include "common/sensor/sensor_data.h"
#include "common/status/status.h"

namespace mrslam {

// Which samples of a CARMEN log are its odometry.
enum class CarmenOdometry : uint8_t {
  // The ODOM lines, unless the log has none (mit-csail.clf) or their stamps are bunched
  // so that they cannot be differenced (intel.clf: logging times in bursts, a third of
  // the steps under 20 ms): then the odometry pose written on each laser line, which is
  // the odometry at the scan's own stamp.
  kAuto,
  kOdomLines,   // the ODOM lines (the laser lines' poses when there are none)
  kLaserLines,  // the odometry pose on each laser line, one sample per scan
};

struct SensorLogOptions {
  CarmenReadOptions carmen;
  CarmenOdometry carmen_odometry = CarmenOdometry::kAuto;
  // When the ODOM lines are the odometry, find by how much their stamps are shifted
  // against the laser lines' (EstimateOdometryClockOffset) and undo a shift of 20 ms or
  // more, reporting it in the summary.
  bool align_odometry_clock = true;
  // When the mounts that the laser lines imply (ROBOTLASER1: robot_pose^-1 * laser_pose)
  // wander, give every scan one fixed mount (CheckLaserMount), reporting it.
  bool steady_laser_mount = true;
};

struct SensorLog {
  std::vector<OdometrySample> odometry;  // time ordered
  std::vector<YawRateSample> gyro;       // time ordered (none in CARMEN logs)
  std::vector<LaserScan> scans;          // time ordered
  // The odometry pose written with each scan (CARMEN laser lines), parallel to `scans`;
  // empty when the source has none (recordings, the simulator).
  std::vector<Pose2D> scan_odometry;
  // Where `odometry` came from, in words (for the summary and the tools' reports).
  std::string odometry_source;
  // What the loader changed in the inputs as read (ODOM stamps moved onto the laser's
  // clock, one fixed laser mount), a phrase each, for services to say in their health.
  std::vector<std::string> corrections;
};

// "" when the loader changed nothing, else "; as read: " and the corrections, "; "
// between them.
std::string CorrectionsText(const SensorLog& log);

// Reads `path` by its extension. Problems of the input (bad lines, reordered stamps,
// damaged records) are written to `summary` when given; they are not errors. An error is
// a file that cannot be read at all, or holds no sample.
Status LoadSensorLog(const std::string& path, const SensorLogOptions& options, SensorLog* log,
                     std::ostream* summary = nullptr);
inline Status LoadSensorLog(const std::string& path, SensorLog* log,
                            std::ostream* summary = nullptr) {
  return LoadSensorLog(path, SensorLogOptions(), log, summary);
}

// Whether odometry stamps are too bunched to difference into velocities: more than a tenth
// of the steps under 20 ms (v = d / dt then spikes to tens of m/s).
bool BunchedStamps(const std::vector<OdometrySample>& odometry);

struct SensorEvent {
  // At equal stamps inputs come first, so a prediction to a scan's stamp has them.
  enum class Kind : uint8_t { kOdometry = 0, kGyro = 1, kScan = 2 };
  Time stamp;
  Kind kind;
  size_t index;  // into the SensorLog vector of that kind
};

// Every sample of `log`, ordered by (stamp, kind, index).
std::vector<SensorEvent> MergeByStamp(const SensorLog& log);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_IO_SENSOR_LOG_H_
