#ifndef MRSLAM_COMMON_LINES_LINE_FIT_H_
#define MRSLAM_COMMON_LINES_LINE_FIT_H_

// Least-squares line fit of a point segment from its moments (PAPER.md 1, step 5).

#include <Eigen/Core>
#include <cstddef>

#include "common/geometry/line2d.h"
#include "common/sensor/sensor_data.h"

namespace mrslam {

// Means and centred second moments of a point set: the whole of what the single fit and
// the multiple fit (PAPER.md 1, step 6) need. Sums, not averages: each line's weight in
// the multiple fit is the spread of its scatter matrix.
struct SegmentMoments {
  size_t n = 0;
  double xm = 0.0, ym = 0.0;               // means, m
  double sxx = 0.0, syy = 0.0, sxy = 0.0;  // centred sums, m^2
};

// Two passes (means, then centred sums) so that a short wall far away keeps its digits.
// Precondition: n >= 1.
SegmentMoments ComputeMoments(const Eigen::Vector2d* points, size_t n);

// The total-least-squares line: theta = 1/2 atan2(-2 Sxy, Syy - Sxx) minimises
// sum (x_i cos(theta) + y_i sin(theta) - rho)^2 with rho = xm cos + ym sin (PAPER.md 1,
// step 5). Returned in canonical form (rho >= 0).
Line2D FitLineFromMoments(const SegmentMoments& m);

// The same line as FitLineFromMoments, as a unit normal and signed offset
// (normal . p = offset), from square roots only: no atan2, sin or cos. For distance tests
// (split & merge) where the (rho, theta) form is not needed.
void FitNormalFromMoments(const SegmentMoments& m, Eigen::Vector2d* normal, double* offset);

// Sum of squared point distances to the best line (the smaller scatter eigenvalue), m^2.
double ResidualSumOfSquares(const SegmentMoments& m);
// The larger scatter eigenvalue: the spread along the line, m^2.
double SpreadAlongLine(const SegmentMoments& m);

// Covariance of (rho, theta) of a line with normal angle `theta` fitted to the segment,
// for independent point noise of standard deviation `sigma` across the line (ours; the
// article uses constants). Var(theta) = sigma^2 / S_tt (S_tt the spread along the line),
// the offset at the centroid has variance sigma^2 / n, and rho = n(theta) . centroid
// couples them through the centroid's position t_m = -xm sin + ym cos along the line:
// Var(rho) = sigma^2 / n + t_m^2 Var(theta), Cov(rho, theta) = t_m Var(theta).
Eigen::Matrix2d LineCovarianceFromMoments(const SegmentMoments& m, double theta, double sigma);

// Same, with Var(theta) given (the multiple fit pools it over the constrained lines).
Eigen::Matrix2d LineCovarianceWithThetaVariance(const SegmentMoments& m, double theta, double sigma,
                                                double var_theta);

// Orthogonal projection of a point onto the line.
inline Eigen::Vector2d ProjectOntoLine(const Line2D& line, const Eigen::Vector2d& p) {
  return p - line.SignedDistance(p) * line.normal();
}

// One segment's single fit with what the multiple fit needs to redo it.
struct SegmentFit {
  SegmentMoments moments;
  Eigen::Vector2d first_raw = Eigen::Vector2d::Zero();  // first and last point, m
  Eigen::Vector2d last_raw = Eigen::Vector2d::Zero();
  double sigma = 0.0;  // point noise across the line used for the covariance, m
  LineFeature line;    // rho, theta, covariance, projected end points, n_points
};

// Fits the segment's points (in scan order). The point noise is sigma_r, or, with
// `residual_noise`, the larger of sigma_r and the residual standard deviation.
// Precondition: n >= 2.
void FitSegment(const Eigen::Vector2d* points, size_t n, double sigma_r, bool residual_noise,
                SegmentFit* fit);

// Sets the line of `fit` to (rho, theta) (canonicalised), with covariance `cov` computed
// for that theta, and end points projected onto it.
void SetSegmentLine(const Line2D& line, const Eigen::Matrix2d& cov, SegmentFit* fit);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_LINES_LINE_FIT_H_
