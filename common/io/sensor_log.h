#ifndef MRSLAM_COMMON_IO_SENSOR_LOG_H_
#define MRSLAM_COMMON_IO_SENSOR_LOG_H_

// A whole log's sensor inputs in memory, from a CARMEN text log (.clf, .log) or a
// recording (.rec), and their merge into one stamp-ordered sequence. The acquisition
// service replays this sequence over DDS and `mrslam slam` feeds it to the filter, so
// both see the same samples in the same order.

#include <ostream>
#include <string>
#include <vector>

#include "common/sensor/sensor_data.h"
#include "common/status/status.h"

namespace mrslam {

struct SensorLog {
  std::vector<OdometrySample> odometry;  // time ordered
  std::vector<YawRateSample> gyro;       // time ordered (none in CARMEN logs)
  std::vector<LaserScan> scans;          // time ordered
};

// Reads `path` by its extension. Problems of the input (bad lines, reordered stamps,
// damaged records) are written to `summary` when given; they are not errors. An error is
// a file that cannot be read at all, or holds no sample.
Status LoadSensorLog(const std::string& path, SensorLog* log, std::ostream* summary = nullptr);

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
