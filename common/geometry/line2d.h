#ifndef MRSLAM_COMMON_GEOMETRY_LINE2D_H_
#define MRSLAM_COMMON_GEOMETRY_LINE2D_H_

#include <Eigen/Core>
#include <cmath>

#include "common/geometry/angle.h"
#include "common/geometry/pose2d.h"

namespace mrslam {

// An infinite line in Hessian normal form: x cos(theta) + y sin(theta) = rho.
// Canonical form: rho >= 0, theta in (-pi, pi]. (rho, theta) and (-rho, theta + pi) are
// the same line; lines through the origin (rho ~ 0) flip between the two, so residuals
// must go through LineResidual, never through a plain subtraction.
struct Line2D {
  double rho = 0.0;
  double theta = 0.0;

  Eigen::Vector2d normal() const { return {std::cos(theta), std::sin(theta)}; }
  // Signed distance of a point from the line (positive on the side the normal points to).
  double SignedDistance(const Eigen::Vector2d& p) const { return normal().dot(p) - rho; }
};

// Returns the canonical form (rho >= 0, theta wrapped).
inline Line2D CanonicalLine(double rho, double theta) {
  if (rho < 0.0) {
    rho = -rho;
    theta += kPi;
  }
  return Line2D{rho, WrapAngle(theta)};
}

// Residual `measured - reference` as (d_rho, d_theta), taking whichever of the two
// representations of `measured` is closer in angle to `reference`.
inline Eigen::Vector2d LineResidual(const Line2D& measured, const Line2D& reference) {
  double d_theta = AngleDifference(measured.theta, reference.theta);
  double rho = measured.rho;
  if (std::abs(d_theta) > kPi / 2.0) {  // the flipped representation is closer
    rho = -rho;
    d_theta = AngleDifference(measured.theta + kPi, reference.theta);
  }
  return {rho - reference.rho, d_theta};
}

// A line given in the child frame expressed in the parent frame (inverse measurement
// model, PAPER.md 4): theta_m = theta_d + h, rho_m = rho_d + x cos(theta_m) + y sin(theta_m).
inline Line2D TransformLine(const Pose2D& parent_from_child, const Line2D& line_in_child) {
  const double theta = line_in_child.theta + parent_from_child.theta;
  const double rho = line_in_child.rho + parent_from_child.x * std::cos(theta) +
                     parent_from_child.y * std::sin(theta);
  return CanonicalLine(rho, theta);
}

}  // namespace mrslam

#endif  // MRSLAM_COMMON_GEOMETRY_LINE2D_H_
