#ifndef MRSLAM_COMMON_LINES_CORNERS_H_
#define MRSLAM_COMMON_LINES_CORNERS_H_

// Corners as intersections of contiguous lines (PAPER.md 1, end of step 6).

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

#include "common/geometry/line2d.h"
#include "common/sensor/sensor_data.h"

namespace mrslam {

struct Corner {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // m, frame of the lines
  int first_line = 0;                               // index of the line before it
  int second_line = 0;                              // ... and after it, in scan order
};

// Intersection of two infinite lines; nullopt when they are (nearly) parallel.
std::optional<Eigen::Vector2d> IntersectLines(const Line2D& a, const Line2D& b,
                                              double min_sin_angle = 1e-9);

// Lines given in scan order. Neighbours whose facing end points (last of one, first of
// the next) are within `max_gap` and that meet at an angle of at least `min_angle`
// (rad) give a corner at their intersection. Fills `corners` (cleared first).
void FindCorners(const std::vector<LineFeature>& lines, double max_gap, double min_angle,
                 std::vector<Corner>* corners);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_LINES_CORNERS_H_
