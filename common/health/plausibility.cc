#include "common/health/plausibility.h"

#include <cmath>
#include <cstdio>
#include <string>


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

Status CheckOdometry(const OdometrySample& sample, const PlausibilityLimits& limits) {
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
