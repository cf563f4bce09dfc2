#include "common/health/plausibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/geometry/angle.h"

namespace mrslam {
namespace {

std::string Format(const char* what, double value, const char* unit, double limit) {
  char text[160];
  std::snprintf(text, sizeof text, "implausible %s %.3g %s (limit %.3g)", what, value, unit, limit);
  return text;
}

// Beyond the limit, or not a number at all.
bool Beyond(double value, double limit) { return !(std::abs(value) <= limit); }

}  // namespace

Status CheckOdometry(const OdometrySample& sample, const OdometrySample* previous,
                     const PlausibilityLimits& limits) {
  if (sample.velocity) {
    if (Beyond(sample.velocity->x(), limits.max_speed_mps)) {
      return Status::Error(Format("speed", sample.velocity->x(), "m/s", limits.max_speed_mps));
    }
    if (Beyond(sample.velocity->y(), limits.max_yaw_rate_rps)) {
      return Status::Error(
          Format("yaw rate", sample.velocity->y(), "rad/s", limits.max_yaw_rate_rps));
    }
  }
  if (sample.wheel_speeds) {
    for (int i = 0; i < 2; ++i) {
      if (Beyond((*sample.wheel_speeds)[i], limits.max_speed_mps)) {
        return Status::Error(
            Format("wheel speed", (*sample.wheel_speeds)[i], "m/s", limits.max_speed_mps));
      }
    }
  }
  if (sample.odom_from_robot && previous != nullptr && previous->odom_from_robot &&
      sample.stamp > previous->stamp) {
    // Over at least 50 ms, so that two samples close in time with the pose's rounding
    // between them are not a spike of speed.
    const double dt = std::max(SecondsBetween(previous->stamp, sample.stamp), 0.05);
    const Pose2D& a = *previous->odom_from_robot;
    const Pose2D& b = *sample.odom_from_robot;
    const double speed = std::hypot(b.x - a.x, b.y - a.y) / dt;
    const double turn = std::abs(AngleDifference(b.theta, a.theta)) / dt;
    if (Beyond(speed, limits.max_speed_mps)) {
      return Status::Error(Format("speed between poses", speed, "m/s", limits.max_speed_mps));
    }
    if (Beyond(turn, limits.max_yaw_rate_rps)) {
      return Status::Error(
          Format("turn between poses", turn, "rad/s", limits.max_yaw_rate_rps));
    }
  }
  return Status::Ok();
}

Status CheckYawRate(const YawRateSample& sample, const PlausibilityLimits& limits) {
  if (Beyond(sample.yaw_rate, limits.max_yaw_rate_rps)) {
    return Status::Error(Format("yaw rate", sample.yaw_rate, "rad/s", limits.max_yaw_rate_rps));
  }
  return Status::Ok();
}

Status CheckLines(const LineScan& scan, const PlausibilityLimits& limits) {
  for (const LineFeature& line : scan.lines) {
    if (Beyond(line.rho, limits.max_line_range_m)) {
      return Status::Error(Format("line rho", line.rho, "m", limits.max_line_range_m));
    }
    for (const Eigen::Vector2d& p : {line.first_point, line.last_point}) {
      if (Beyond(p.norm(), limits.max_line_range_m)) {
        return Status::Error(
            Format("line end point at", p.norm(), "m", limits.max_line_range_m));
      }
    }
  }
  return Status::Ok();
}

}  // namespace mrslam
