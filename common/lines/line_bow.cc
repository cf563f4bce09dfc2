#include "common/lines/line_bow.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

namespace mrslam {

double LineBow(const LaserScan& scan, const LineFeature& line, double max_distance_m) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector2d chord = line.last_point - line.first_point;
  const double length = chord.norm();
  if (!(length > 0.0)) return kNaN;
  const Eigen::Vector2d along = chord / length;
  const Eigen::Vector2d normal(-along.y(), along.x());
  Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  int used = 0;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r < scan.range_min || r <= 0.0) continue;
    if (scan.range_max > scan.range_min && r >= scan.range_max) continue;
    const double bearing = scan.angle_min + scan.angle_increment * static_cast<double>(i);
    const Eigen::Vector2d p = r * Eigen::Vector2d(std::cos(bearing), std::sin(bearing)) -
                              line.first_point;
    const double t = along.dot(p) / length;
    const double d = normal.dot(p);
    if (t < 0.0 || t > 1.0 || std::abs(d) > max_distance_m) continue;
    const double s = t - 0.5;
    const Eigen::Vector3d basis(1.0, s, s * s);
    normal_matrix += basis * basis.transpose();
    rhs += d * basis;
    ++used;
  }
  if (used < 5) return kNaN;
  const Eigen::Vector3d coefficients = normal_matrix.ldlt().solve(rhs);
  if (!coefficients.allFinite()) return kNaN;
  return std::abs(coefficients.z()) / 4.0;
}

}  // namespace mrslam
