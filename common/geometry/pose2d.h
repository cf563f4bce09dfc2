#ifndef MRSLAM_COMMON_GEOMETRY_POSE2D_H_
#define MRSLAM_COMMON_GEOMETRY_POSE2D_H_

#include <Eigen/Core>
#include <cmath>

#include "common/geometry/angle.h"

namespace mrslam {

// A rigid 2D transform `parent_from_child`: x, y in m and theta in rad (wrapped to
// (-pi, pi]). As a pose, it is the child frame (robot, laser) expressed in the parent
// frame (map, odom). Names in the code carry the frames: `map_from_robot`.
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Pose2D() = default;
  Pose2D(double x_in, double y_in, double theta_in)
      : x(x_in), y(y_in), theta(WrapAngle(theta_in)) {}

  Eigen::Vector2d translation() const { return {x, y}; }
  Eigen::Vector3d vector() const { return {x, y, theta}; }

  // this * other: `a_from_c = a_from_b * b_from_c`.
  Pose2D operator*(const Pose2D& b_from_c) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return Pose2D(x + c * b_from_c.x - s * b_from_c.y, y + s * b_from_c.x + c * b_from_c.y,
                  theta + b_from_c.theta);
  }

  // Applies the transform to a point given in the child frame.
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
  }

  Pose2D inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return Pose2D(-c * x - s * y, s * x - c * y, -theta);
  }
};

// The motion from `a` to `b` expressed in the frame of `a`: a^-1 * b. This is the
// relation of the Kümmerle et al. benchmark.
inline Pose2D RelativePose(const Pose2D& a, const Pose2D& b) { return a.inverse() * b; }

}  // namespace mrslam

#endif  // MRSLAM_COMMON_GEOMETRY_POSE2D_H_
