#include "common/pose/scan_submap.h"

#include <cmath>

namespace mrslam {

ScanSubmap::ScanSubmap(double cell_m) : cell_m_(cell_m) {}

void ScanSubmap::Clear() {
  points_.clear();
  normals_.clear();
  views_.clear();
  cells_.clear();
}

int64_t ScanSubmap::CellKey(int64_t cx, int64_t cy) const {
  // 32 bits a side: cells of a few decimetres cover hundreds of kilometres. Shifted as
  // unsigned: a negative cell index is a valid one.
  return static_cast<int64_t>((static_cast<uint64_t>(cx) << 32) ^
                              (static_cast<uint64_t>(cy) & 0xffffffffULL));
}

void ScanSubmap::Add(const ScanPoints& scan, const Pose2D& frame_from_robot) {
  const double c = std::cos(frame_from_robot.theta), s = std::sin(frame_from_robot.theta);
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const Eigen::Vector2d& n = scan.normals[i];
    if (n.isZero()) continue;
    const Eigen::Vector2d p = frame_from_robot * scan.points[i];
    const int index = static_cast<int>(points_.size());
    points_.push_back(p);
    normals_.emplace_back(c * n.x() - s * n.y(), s * n.x() + c * n.y());
    cells_[CellKey(static_cast<int64_t>(std::floor(p.x() / cell_m_)),
                   static_cast<int64_t>(std::floor(p.y() / cell_m_)))]
        .push_back(index);
  }
  views_.push_back(
      {(frame_from_robot * scan.robot_from_laser).inverse(), scan.view_center, scan.view_half_width});
}

int ScanSubmap::Nearest(const Eigen::Vector2d& q, double radius, double* distance2,
                        bool* in_view) const {
  if (in_view != nullptr) {
    *in_view = false;
    for (const View& view : views_) {
      const Eigen::Vector2d in_laser = view.laser_from_frame * q;
      const double bearing = std::atan2(in_laser.y(), in_laser.x());
      if (BearingInSpan(bearing, view.center, view.half_width)) {
        *in_view = true;
        break;
      }
    }
  }
  const double r = std::min(radius, cell_m_);
  const int64_t x0 = static_cast<int64_t>(std::floor((q.x() - r) / cell_m_));
  const int64_t x1 = static_cast<int64_t>(std::floor((q.x() + r) / cell_m_));
  const int64_t y0 = static_cast<int64_t>(std::floor((q.y() - r) / cell_m_));
  const int64_t y1 = static_cast<int64_t>(std::floor((q.y() + r) / cell_m_));
  int best = -1;
  double best_d2 = 0.0;
  for (int64_t cx = x0; cx <= x1; ++cx) {
    for (int64_t cy = y0; cy <= y1; ++cy) {
      const auto cell = cells_.find(CellKey(cx, cy));
      if (cell == cells_.end()) continue;
      for (const int j : cell->second) {
        const double d2 = (points_[j] - q).squaredNorm();
        if (best < 0 || d2 < best_d2) {
          best = j;
          best_d2 = d2;
        }
      }
    }
  }
  *distance2 = best_d2;
  return best;
}

}  // namespace mrslam
