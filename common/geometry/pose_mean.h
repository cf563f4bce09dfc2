#ifndef MRSLAM_COMMON_GEOMETRY_POSE_MEAN_H_
#define MRSLAM_COMMON_GEOMETRY_POSE_MEAN_H_

#include <cmath>

#include "common/geometry/pose2d.h"

namespace mrslam {

// The weighted mean of poses: positions averaged, headings by the mean of their unit
// vectors (so that pi - 0.1 and -pi + 0.1 average to pi, not 0). The weights added must
// sum to 1.
class WeightedPoseMean {
 public:
  void Add(const Pose2D& pose, double weight) {
    x_ += weight * pose.x;
    y_ += weight * pose.y;
    cos_ += weight * std::cos(pose.theta);
    sin_ += weight * std::sin(pose.theta);
  }
  Pose2D Mean() const { return Pose2D(x_, y_, std::atan2(sin_, cos_)); }

 private:
  double x_ = 0.0, y_ = 0.0, cos_ = 0.0, sin_ = 0.0;
};

}  // namespace mrslam

#endif  // MRSLAM_COMMON_GEOMETRY_POSE_MEAN_H_
