#ifndef MRSLAM_COMMON_LINES_ADAPTIVE_BREAKPOINTS_H_
#define MRSLAM_COMMON_LINES_ADAPTIVE_BREAKPOINTS_H_

// Adaptive breakpoint detector (Borges & Aldon 2004; PAPER.md 1, step 2): splits a scan's
// valid points into groups of points that can belong to one surface.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace mrslam {

// Points [begin, end) of an array.
struct IndexRange {
  int begin = 0;
  int end = 0;
  int size() const { return end - begin; }
};

struct BreakpointParams {
  double lambda = 0.1745;  // rad: shallowest incidence that is still one surface
  double sigma_r = 0.01;   // m: range noise
};

// `points[i]` is the Cartesian point of beam `beams[i]` with range `ranges[i]`, in
// increasing beam order (invalid beams already removed). Consecutive points are split
// when |p_i - p_{i-1}| > D_max = r_{i-1} sin(dphi) / sin(lambda - dphi) + 3 sigma_r, with
// dphi the angle between the two beams (larger across removed beams; when dphi >=
// lambda they are always split). Fills `groups` (cleared first) in scan order.
void FindBreakpointGroups(const Eigen::Vector2d* points, const float* ranges, const int* beams,
                          size_t n, double angle_increment, const BreakpointParams& params,
                          std::vector<IndexRange>* groups);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_LINES_ADAPTIVE_BREAKPOINTS_H_
