#ifndef MRSLAM_COMMON_HEALTH_PLAUSIBILITY_H_
#define MRSLAM_COMMON_HEALTH_PLAUSIBILITY_H_

// What an input of an indoor wheelchair can be: a sample outside these limits is a buggy
// or misconfigured peer (or a forger), not motion or a wall, and is dropped, counted and
// named before it reaches the filter (119 odometry samples at 50 m/s took a run's error
// from 0.06 to 177 m; line scans with rho at 10 km, to 12.5 m). Pure functions.

#include "common/sensor/sensor_data.h"
#include "common/status/status.h"

namespace mrslam {

struct PlausibilityLimits {
  double max_speed_mps = 5.0;        // |v|, each wheel
  double max_yaw_rate_rps = 10.0;    // |w|, a gyro
  double max_line_range_m = 100.0;   // a line's rho and its end points from the laser
};

// The sample alone: the integrated pose is not checked against the previous one here, as
// real odometry has steps that look impossible and are motion under a wrong stamp
// (intel.clf: 0.87 m in 18 ms). Only a step far beyond those, a reset of the odometry's
// frame, is left out, where the increments are made (OdometryVelocityOptions.jump_m).
Status CheckOdometry(const OdometrySample& sample, const PlausibilityLimits& limits);
Status CheckYawRate(const YawRateSample& sample, const PlausibilityLimits& limits);
Status CheckLines(const LineScan& scan, const PlausibilityLimits& limits);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_HEALTH_PLAUSIBILITY_H_
