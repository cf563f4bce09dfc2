#ifndef MRSLAM_COMMON_SLAM_LINE_LANDMARK_H_
#define MRSLAM_COMMON_SLAM_LINE_LANDMARK_H_

// One wall of a particle's map: an EKF over the line (rho, theta) in the map frame, the
// extent of the segment seen so far, and an existence score (PAPER.md 4). The measurement
// model and its Jacobians (PAPER.md 2 and 4), the inverse model for new landmarks, and the
// segment geometry used by data association live here, as free functions.
//
// Measurement model for a robot at (x, y, h) and a map line (rho_m, theta_m):
//   rho_d = rho_m - x cos(theta_m) - y sin(theta_m),   theta_d = theta_m - h.
// It is linear in the pose, and its Jacobian with respect to the landmark is
//   H_m = [[1, x sin(theta_m) - y cos(theta_m)], [0, 1]]   (PAPER.md 4),
// with respect to the pose H_x = [[-cos(theta_m), -sin(theta_m), 0], [0, 0, -1]].

#include <Eigen/Core>
#include <cstdint>

#include "common/geometry/line2d.h"
#include "common/geometry/pose2d.h"
#include "common/map/line_map.h"

namespace mrslam::slam {

struct LineLandmark {
  uint64_t id = 0;
  Line2D line;                                               // canonical (rho >= 0), map frame
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();  // of (rho, theta)
  // Segment extent as two points on the line, map frame; first_point lies before
  // last_point along the line direction (-sin(theta), cos(theta)).
  Eigen::Vector2d first_point = Eigen::Vector2d::Zero();
  Eigen::Vector2d last_point = Eigen::Vector2d::Zero();
  uint32_t hits = 0;    // associated measurements
  uint32_t misses = 0;  // times it should have been seen and was not
  double existence_log_odds = 0.0;
  bool alive = true;
  // The filter's odometer (m travelled) at the landmark's last update.
  double updated_at_m = 0.0;
};

// A measured line in the robot frame with its covariance and segment end points.
struct LineMeasurement {
  Line2D line;                                               // canonical, robot frame
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();  // of (rho, theta)
  Eigen::Vector2d first_point = Eigen::Vector2d::Zero();     // robot frame
  Eigen::Vector2d last_point = Eigen::Vector2d::Zero();
  double length() const { return (last_point - first_point).norm(); }
};

// The line a landmark should produce seen from `map_from_robot`, NOT canonicalised (rho may
// be negative): the raw model, so that H_m and H_x apply to it unchanged. Residuals against
// it go through LineResidual, which picks the representation of the measurement that
// matches (the (rho, theta) == (-rho, theta + pi) equivalence).
Line2D PredictMeasurement(const Line2D& map_line, const Pose2D& map_from_robot);

// H_m (PAPER.md 4).
Eigen::Matrix2d LandmarkJacobian(const Line2D& map_line, const Pose2D& map_from_robot);

// H_x, with respect to (x, y, h).
Eigen::Matrix<double, 2, 3> PoseJacobian(const Line2D& map_line);

// Measurement residual `measured - predicted` under the flip equivalence.
// Inline: the association takes it for every pair of measurement and candidate.
inline Eigen::Vector2d MeasurementResidual(const LineMeasurement& z, const Line2D& predicted) {
  return LineResidual(z.line, predicted);
}

// A measurement given in a child frame (laser) expressed in a parent frame (robot): the
// line by TransformLine, its covariance by G R G^T with
// G = d(rho_p, theta_p)/d(rho_c, theta_c) = [[1, -x sin(theta_p) + y cos(theta_p)], [0, 1]]
// (flipped with the line when the transformed rho is negative), the end points moved.
LineMeasurement TransformMeasurement(const Pose2D& parent_from_child,
                                     const LineMeasurement& in_child);

// Inverse measurement model (PAPER.md 4): theta_m = theta_d + h,
// rho_m = rho_d + x cos(theta_m) + y sin(theta_m); covariance G R G^T with G = H_m^-1,
// flipped with the line when rho_m < 0. The segment is the measured one in the map frame.
LineLandmark InitializeLandmark(const LineMeasurement& z, const Pose2D& map_from_robot,
                                uint64_t id);

// The EKF update of a landmark with one associated measurement from a known pose:
// S = H_m P H_m^T + R, K = P H_m^T S^-1, mean += K nu, P = (I - K H_m) P (Joseph form for
// symmetry), result canonicalised. Then re-projects the extent onto the new line and
// extends it by the measured segment.
void UpdateLandmark(const LineMeasurement& z, const Pose2D& map_from_robot, LineLandmark* landmark);

// Position of a point along the line's direction (-sin(theta), cos(theta)).
double AlongLine(const Line2D& line, const Eigen::Vector2d& p);
// The same with the line angle's cosine and sine given (computed once for many points).
inline double AlongLine(double cos_theta, double sin_theta, const Eigen::Vector2d& p) {
  return -sin_theta * p.x() + cos_theta * p.y();
}
// The point of the line at position `t` along it.
Eigen::Vector2d PointOnLine(const Line2D& line, double t);

// Whether the measured segment (map frame end points), projected onto the landmark's line,
// overlaps the landmark's extent, allowing a gap of `margin` (m).
bool SegmentsOverlap(const LineLandmark& landmark, const Eigen::Vector2d& a,
                     const Eigen::Vector2d& b, double margin);
// The same test on positions along the line: [a1, a2] against [b1, b2], either order.
bool IntervalsOverlap(double a1, double a2, double b1, double b2, double margin);

// PredictMeasurement, LandmarkJacobian and PoseJacobian at once, from one sine and cosine
// of the landmark's angle (the association evaluates them for every candidate and
// particle), with the same arithmetic.
struct PredictedLine {
  Line2D line;
  Eigen::Matrix2d landmark_jacobian;
  Eigen::Matrix<double, 2, 3> pose_jacobian;
  double cos_theta = 1.0, sin_theta = 0.0;  // of the map line
};
PredictedLine PredictWithJacobians(const Line2D& map_line, const Pose2D& map_from_robot);

// A landmark of a map file or of mrslam/map (a known map, or the map a resumed run starts
// from) as the filter keeps it: the line canonical, the extent and counts as they were.
LineLandmark LandmarkFromMap(const MapLandmark& m);

}  // namespace mrslam::slam

#endif  // MRSLAM_COMMON_SLAM_LINE_LANDMARK_H_
