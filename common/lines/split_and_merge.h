#ifndef MRSLAM_COMMON_LINES_SPLIT_AND_MERGE_H_
#define MRSLAM_COMMON_LINES_SPLIT_AND_MERGE_H_

// Split & merge (iterative end-point fit with a merge step; PAPER.md 1, step 4).

#include <Eigen/Core>
#include <vector>

#include "common/lines/adaptive_breakpoints.h"

namespace mrslam {

struct SplitMergeParams {
  double split_distance = 0.05;  // m
  double merge_distance = 0.05;  // m
};

// Segments each group: a segment is split at its point farthest from the chord (first
// to last point) while that distance exceeds split_distance; the split point ends the
// first piece and starts the second. Then neighbouring pieces of a group are merged,
// left to right, while every point of the union is within merge_distance of the union's
// least-squares line (the chord test can over-split a noisy wall; the joint fit cannot).
// Finally each split point is kept by one segment only, the one whose line it is closer
// to. Segments come out in scan order, disjoint. Groups of fewer than 2 points give no
// segment. Reuses its buffers: no allocation once they have grown.
// Thread-compatible.
class SplitAndMerge {
 public:
  void Run(const Eigen::Vector2d* points, const std::vector<IndexRange>& groups,
           const SplitMergeParams& params, std::vector<IndexRange>* segments);

 private:
  void Split(const Eigen::Vector2d* points, IndexRange group, double split_distance);
  std::vector<IndexRange> stack_;
  std::vector<IndexRange> pieces_;
};

// Largest distance of points [range) from their least-squares line, m.
double MaxDistanceFromFit(const Eigen::Vector2d* points, IndexRange range);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_LINES_SPLIT_AND_MERGE_H_
