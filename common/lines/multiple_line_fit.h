#ifndef MRSLAM_COMMON_LINES_MULTIPLE_LINE_FIT_H_
#define MRSLAM_COMMON_LINES_MULTIPLE_LINE_FIT_H_

// Multiple line fitting (PAPER.md 1, step 6; the article's Algorithm 1): lines that are
// roughly parallel or orthogonal to the most reliable one share one orientation, fitted
// jointly from the moments of the single fits. O(number of lines).

#include <cstddef>

#include "common/lines/line_fit.h"

namespace mrslam {

struct MultipleFitParams {
  double tolerance = 0.0873;  // rad: within this of 0, pi/2, pi, 3pi/2 is constrained
  enum class Reference { kLongest, kMostPoints };
  Reference reference = Reference::kLongest;
  // Also required, when above 0: the squared angle offset within this many of its
  // variance (the line's and the reference's theta variances summed). A chord of a curve
  // is a few degrees off a wall that is measured to a tenth of one; snapped to it with
  // the pooled variance, it turns the pose (docs/results/eval-suite.md). 0: tolerance only,
  // the article's test (LineExtractionOptions' default is 9).
  double consistency_chi2 = 0.0;
};

struct MultipleFitResult {
  int reference = -1;   // index of the reference line; -1 when there was no line
  int constrained = 0;  // lines that took part (the reference included)
  double delta = 0.0;   // shared correction of the reference angle, rad
};

// Refits the lines of `fits` (each holding its single fit) in place: constrained lines
// get theta_k = c_k + delta and rho_k = xm_k cos(theta_k) + ym_k sin(theta_k); the others
// keep their single fit. A constrained line's theta variance is the pooled one,
// 1 / sum_k (1 / Var_k(theta)), as all share the one estimated delta.
MultipleFitResult FitMultipleLines(const MultipleFitParams& params, SegmentFit* fits, size_t n);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_LINES_MULTIPLE_LINE_FIT_H_
