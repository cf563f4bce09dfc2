#ifndef MRSLAM_COMMON_MOTION_ARC_MOTION_H_
#define MRSLAM_COMMON_MOTION_ARC_MOTION_H_

// Exact integration of a differential-drive step: with constant forward speed v and yaw
// rate w over dt the robot follows a circular arc of length d = v dt turning phi = w dt.
// In the frame of the start pose the step is
//
//   (d A(phi), d B(phi), phi),  A(phi) = sin(phi) / phi,  B(phi) = (1 - cos(phi)) / phi,
//
// which is the closed form x' = x + v/w (sin(theta') - sin(theta)), y' = y - v/w (cos(theta')
// - cos(theta)) divided through by w so that it has no singularity: A and B (and their
// derivatives, for the Jacobians) use their Taylor series for |phi| < kArcSeriesAngle, so
// the straight line (phi = 0) is exact and there is no cancellation near it.

#include <cmath>

#include "common/geometry/pose2d.h"

namespace mrslam {

// Below this |phi| (rad) the series are used; their first omitted terms are below 1e-21.
constexpr double kArcSeriesAngle = 1e-2;

// A(phi) = sin(phi) / phi.
inline double ArcA(double phi) {
  if (std::abs(phi) < kArcSeriesAngle) {
    const double p2 = phi * phi;
    return 1.0 - p2 / 6.0 * (1.0 - p2 / 20.0 * (1.0 - p2 / 42.0));
  }
  return std::sin(phi) / phi;
}

// B(phi) = (1 - cos(phi)) / phi = 2 sin^2(phi / 2) / phi.
inline double ArcB(double phi) {
  if (std::abs(phi) < kArcSeriesAngle) {
    const double p2 = phi * phi;
    return phi / 2.0 * (1.0 - p2 / 12.0 * (1.0 - p2 / 30.0 * (1.0 - p2 / 56.0)));
  }
  const double s = std::sin(0.5 * phi);
  return 2.0 * s * s / phi;
}

// dA/dphi = (phi cos(phi) - sin(phi)) / phi^2.
inline double ArcADerivative(double phi) {
  if (std::abs(phi) < kArcSeriesAngle) {
    const double p2 = phi * phi;
    return -phi / 3.0 + phi * p2 / 30.0 - phi * p2 * p2 / 840.0;
  }
  return (phi * std::cos(phi) - std::sin(phi)) / (phi * phi);
}

// dB/dphi = (phi sin(phi) - (1 - cos(phi))) / phi^2.
inline double ArcBDerivative(double phi) {
  if (std::abs(phi) < kArcSeriesAngle) {
    const double p2 = phi * phi;
    return 0.5 - p2 / 8.0 + p2 * p2 / 144.0 - p2 * p2 * p2 / 5760.0;
  }
  const double s = std::sin(0.5 * phi);
  return (phi * std::sin(phi) - 2.0 * s * s) / (phi * phi);
}

// The step along an arc of length `d` (m) turning `phi` (rad), in the start frame:
// start_from_end.
inline Pose2D ArcIncrement(double d, double phi) {
  return Pose2D(d * ArcA(phi), d * ArcB(phi), phi);
}

// world_from_end = world_from_start * ArcIncrement(v dt, w dt).
inline Pose2D IntegrateArc(const Pose2D& world_from_start, double v, double w, double dt) {
  return world_from_start * ArcIncrement(v * dt, w * dt);
}

// The arc length whose arc, turning `phi`, best explains the planar displacement
// (dx, dy) of an increment (least squares along the arc's chord direction; exact for an
// increment that is an arc). The sideways part, which a differential drive cannot make
// (slip, encoder noise), is what is left out.
inline double ArcLengthFromIncrement(double dx, double dy, double phi) {
  const double a = ArcA(phi), b = ArcB(phi);
  return (dx * a + dy * b) / (a * a + b * b);
}

}  // namespace mrslam

#endif  // MRSLAM_COMMON_MOTION_ARC_MOTION_H_
