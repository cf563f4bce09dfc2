#ifndef MRSLAM_COMMON_IO_CARMEN_WRITER_H_
#define MRSLAM_COMMON_IO_CARMEN_WRITER_H_

// Writes CARMEN text logs (.clf, .log) that common/io/carmen_reader.h, and other SLAM
// packages, read back: ODOM lines for odometry and FLASER (or ROBOTLASER1) lines for laser
// scans, formats as in ../shared/datasets/README.md. CARMEN has no gyro message: yaw-rate
// samples cannot be written (callers say so).
//
// Stamps are written as decimal seconds with six decimals (CARMEN's microseconds), from
// the integer nanoseconds, rounded to the nearest microsecond; the ipc_timestamp and the
// logger_timestamp are both the sample stamp. Ranges are written with `range_decimals`
// decimals (3: millimetres), poses with 6.

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "common/geometry/pose2d.h"
#include "common/sensor/sensor_data.h"
#include "common/status/status.h"
#include "common/time/time.h"

namespace mrslam {

struct CarmenWriterOptions {
  enum class LaserMessage {
    // FLASER when the scan has FLASER's implied geometry (n beams from -90 deg to +90 deg,
    // the reader's assumption) and the laser sits at the robot's origin; ROBOTLASER1,
    // which carries geometry and mounting, otherwise.
    kAuto,
    kFlaser,
    kRobotLaser1,
  };
  LaserMessage laser_message = LaserMessage::kAuto;
  std::string hostname = "mrslam";
  int range_decimals = 3;
};

// Decimal seconds with six decimals, exact from the integer stamp ("1082399386.623221").
std::string FormatCarmenStamp(Time stamp);

// Streams CARMEN lines to `out`, in the order given (callers merge by stamp). Thread-
// compatible; `out` must outlive the writer.
class CarmenWriter {
 public:
  explicit CarmenWriter(std::ostream* out, CarmenWriterOptions options = {});

  // "# text" (one comment line per line of `text`).
  void WriteComment(const std::string& text);
  // ODOM x y theta tv rv accel: needs odom_from_robot; tv, rv from `velocity` (else 0).
  Status WriteOdometry(const OdometrySample& sample);
  // FLASER or ROBOTLASER1 (see LaserMessage), with `odom_from_robot` the odometry pose at
  // the scan's stamp. kFlaser on a scan FLASER cannot describe is an error.
  Status WriteScan(const LaserScan& scan, const Pose2D& odom_from_robot);

  uint64_t odometry_lines() const { return odometry_lines_; }
  uint64_t laser_lines() const { return laser_lines_; }

 private:
  std::ostream* out_;
  CarmenWriterOptions options_;
  uint64_t odometry_lines_ = 0;
  uint64_t laser_lines_ = 0;
};

// Whether FLASER's implied geometry (-pi/2 .. +pi/2 in n - 1 equal steps, laser at the
// robot's origin) describes `scan`.
bool FitsFlaser(const LaserScan& scan);

// The odometry pose at `stamp` from samples sorted by stamp that carry odom_from_robot:
// the exact sample, else linear interpolation between the two around it (heading along the
// shorter arc); after the last sample, the last pose (the wheelchair is taken to stand
// still); nullopt before the first.
std::optional<Pose2D> OdometryPoseAt(const std::vector<OdometrySample>& sorted, Time stamp);

// Writes a whole log: odometry and scans merged by stamp (odometry first at equal stamps),
// each scan with the odometry pose at its stamp (OdometryPoseAt). Scans before the first
// odometry pose, and odometry samples without a pose, are skipped and counted in `summary`.
// `comments` go first, as "#" lines.
struct CarmenWriteSummary {
  uint64_t odometry_lines = 0;
  uint64_t laser_lines = 0;
  uint64_t skipped_odometry = 0;  // no odom_from_robot
  uint64_t skipped_scans = 0;     // before the first odometry pose
};
Status WriteCarmenLog(const std::string& path, const std::vector<OdometrySample>& odometry,
                      const std::vector<LaserScan>& scans, const std::vector<std::string>& comments,
                      const CarmenWriterOptions& options, CarmenWriteSummary* summary);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_IO_CARMEN_WRITER_H_
