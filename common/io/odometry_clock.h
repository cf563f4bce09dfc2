#ifndef MRSLAM_COMMON_IO_ODOMETRY_CLOCK_H_
#define MRSLAM_COMMON_IO_ODOMETRY_CLOCK_H_

// Whether a log's odometry stream and its laser stream were stamped by the same clock.
// A CARMEN laser line carries the odometry pose at the scan's own stamp, so the ODOM
// lines, if stamped by the same clock, pass through those poses at the laser stamps.
// When the two streams were stamped on different hosts, the ODOM stream matches the
// laser lines' poses only at a shifted time; the filter would then predict with motion
// that happened a shift earlier or later than the scan (a 1 s shift on fr079 turns a
// 0.04 m relations error into 5.7 m). GMapping-style consumers that read the laser
// lines' own poses never see the shift; a consumer of the faster ODOM stream must.

#include <optional>
#include <vector>

#include "common/geometry/pose2d.h"
#include "common/sensor/sensor_data.h"
#include "common/time/time.h"

namespace mrslam {

struct OdometryClockOffset {
  // odometry stamp minus laser stamp for the same instant: the ODOM sample stamped
  // t + offset was taken when the laser clock read t.
  Duration offset;
  // Mean mismatch, m, between the motion of the laser lines' poses over a window of
  // scans and the ODOM stream's motion over the same stamps, read at no shift and at
  // `offset` (translation plus heading times 1 m).
  // At no shift: +infinity when the two streams do not overlap as stamped.
  double mismatch_at_zero_m = 0.0;
  double mismatch_at_offset_m = 0.0;
  size_t windows = 0;          // scan windows that the mismatch at `offset` averaged
  size_t windows_at_zero = 0;  // and at no shift
};

struct OdometryClockOptions {
  // Offsets tried: -search .. +search, first at steps of a power of ten times `step` of
  // at most a tenth of the search and half the window (the mismatch's valley is about a
  // window wide either side of the true shift), then ten times finer around the best
  // until `step`. Hosts without time sync disagree by seconds; a stream further off
  // than this is not found.
  Duration search = Duration::Seconds(30.0);
  Duration step = Duration::Milliseconds(5);
  // The motion compared is over windows of scans this long (in scans: this over the
  // median scan period), so that speeds change within one (the motion over a window does
  // not depend on the shift while the speed is constant).
  Duration window = Duration::Seconds(2.0);
};

// The best-matching shift of `odometry` (samples without a pose are ignored) against the
// poses written with the scans (`scan_odometry`, parallel to `scan_stamps`). Nothing when
// either side is too short to compare, or the robot never moves.
std::optional<OdometryClockOffset> EstimateOdometryClockOffset(
    const std::vector<OdometrySample>& odometry, const std::vector<Time>& scan_stamps,
    const std::vector<Pose2D>& scan_odometry,
    const OdometryClockOptions& options = OdometryClockOptions());

// Whether `estimate` is a shift worth undoing: at least 20 ms (under that the laser
// lines' poses are interpolated as finely as the ODOM stream resolves) and a match at
// least twice as good as at no shift.
bool IsClockShift(const OdometryClockOffset& estimate);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_IO_ODOMETRY_CLOCK_H_
