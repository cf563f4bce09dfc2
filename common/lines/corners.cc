#include "common/lines/corners.h"

#include <cmath>

namespace mrslam {

std::optional<Eigen::Vector2d> IntersectLines(const Line2D& a, const Line2D& b,
                                              double min_sin_angle) {
  // [cos a, sin a; cos b, sin b] p = [rho_a; rho_b]; the determinant is sin(b - a).
  const double det = std::sin(b.theta - a.theta);
  if (std::abs(det) < min_sin_angle) return std::nullopt;
  const double ca = std::cos(a.theta), sa = std::sin(a.theta);
  const double cb = std::cos(b.theta), sb = std::sin(b.theta);
  return Eigen::Vector2d((a.rho * sb - b.rho * sa) / det, (b.rho * ca - a.rho * cb) / det);
}

void FindCorners(const std::vector<LineFeature>& lines, double max_gap, double min_angle,
                 std::vector<Corner>* corners) {
  corners->clear();
  const double min_sin = std::sin(min_angle);
  for (size_t k = 1; k < lines.size(); ++k) {
    const LineFeature& a = lines[k - 1];
    const LineFeature& b = lines[k];
    if ((b.first_point - a.last_point).norm() > max_gap) continue;
    const std::optional<Eigen::Vector2d> p =
        IntersectLines({a.rho, a.theta}, {b.rho, b.theta}, min_sin);
    if (!p) continue;
    corners->push_back({*p, static_cast<int>(k - 1), static_cast<int>(k)});
  }
}

}  // namespace mrslam
