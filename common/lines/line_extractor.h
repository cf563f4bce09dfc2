#ifndef MRSLAM_COMMON_LINES_LINE_EXTRACTOR_H_
#define MRSLAM_COMMON_LINES_LINE_EXTRACTOR_H_

// The whole of PAPER.md 1 (the article's Algorithm 1): range filter, adaptive
// breakpoints, split & merge, least-squares fits from moments with (rho, theta)
// covariance, minimum points and length, multiple line fitting, corners.

#include <Eigen/Core>
#include <vector>

#include "common/lines/adaptive_breakpoints.h"
#include "common/lines/corners.h"
#include "common/lines/line_extraction_options.pb.h"
#include "common/lines/line_fit.h"
#include "common/lines/multiple_line_fit.h"
#include "common/lines/split_and_merge.h"
#include "common/sensor/sensor_data.h"

namespace mrslam {

// Extracts lines from laser scans. Keeps its work buffers between calls: once they have
// grown to the largest scan, Extract allocates nothing (reuse the same `out` too).
// Thread-compatible: one extractor per thread.
class LineExtractor {
 public:
  // Precondition: `options` is valid (CheckOptions(options).ok(); options files are
  // validated when loaded).
  explicit LineExtractor(const lines::LineExtractionOptions& options);

  // Lines of `scan` in the laser frame, in scan order; `out` takes the scan's stamp,
  // seq (as scan_seq) and mounting. The geometry is the scan's own (angle_min,
  // angle_increment); readings outside [range_min, range_max) of both the scan and the
  // options, or not finite, are dropped (a scan whose range_max <= range_min is taken
  // to give no maximum).
  void Extract(const LaserScan& scan, LineScan* out);

  // Of the last Extract: the corners (indices into out->lines), the multiple fit's
  // result, and the Cartesian points that passed the range filter.
  const std::vector<Corner>& corners() const { return corners_; }
  const MultipleFitResult& multiple_fit() const { return multiple_fit_; }
  const std::vector<Eigen::Vector2d>& points() const { return points_; }

 private:
  void UpdateBeamTable(const LaserScan& scan);

  double min_range_, max_range_;
  BreakpointParams breakpoints_;
  SplitMergeParams split_merge_;
  int min_points_;
  double min_length_;
  bool residual_noise_;
  bool multiple_enabled_;
  MultipleFitParams multiple_;
  double corner_max_gap_, corner_min_angle_;

  // cos/sin of each beam, for the geometry they were computed for.
  std::vector<double> beam_cos_, beam_sin_;
  double table_angle_min_ = 0.0, table_increment_ = 0.0;
  uint64_t seq_ = 0;

  std::vector<Eigen::Vector2d> points_;
  std::vector<float> ranges_;
  std::vector<int> beams_;
  std::vector<IndexRange> groups_, segments_;
  SplitAndMerge split_and_merge_;
  std::vector<SegmentFit> fits_;
  std::vector<Corner> corners_;
  MultipleFitResult multiple_fit_;
};

}  // namespace mrslam

#endif  // MRSLAM_COMMON_LINES_LINE_EXTRACTOR_H_
