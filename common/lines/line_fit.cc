#include "common/lines/line_fit.h"

#include <algorithm>
#include <cmath>

namespace mrslam {

SegmentMoments ComputeMoments(const Eigen::Vector2d* points, size_t n) {
  SegmentMoments m;
  m.n = n;
  double sx = 0.0, sy = 0.0;
  for (size_t i = 0; i < n; ++i) {
    sx += points[i].x();
    sy += points[i].y();
  }
  m.xm = sx / static_cast<double>(n);
  m.ym = sy / static_cast<double>(n);
  for (size_t i = 0; i < n; ++i) {
    const double dx = points[i].x() - m.xm, dy = points[i].y() - m.ym;
    m.sxx += dx * dx;
    m.syy += dy * dy;
    m.sxy += dx * dy;
  }
  return m;
}

Line2D FitLineFromMoments(const SegmentMoments& m) {
  // PAPER.md 1, step 5.
  const double theta = 0.5 * std::atan2(-2.0 * m.sxy, m.syy - m.sxx);
  return CanonicalLine(m.xm * std::cos(theta) + m.ym * std::sin(theta), theta);
}

void FitNormalFromMoments(const SegmentMoments& m, Eigen::Vector2d* normal, double* offset) {
  // theta = 1/2 atan2(-2 Sxy, Syy - Sxx) lies in (-pi/2, pi/2]: cos(theta) >= 0 and
  // sin(theta) has the sign of sin(2 theta). Half-angle formulas from cos(2 theta).
  const double a = m.syy - m.sxx, b = -2.0 * m.sxy;
  const double r = std::sqrt(a * a + b * b);
  if (r == 0.0) {
    *normal = {1.0, 0.0};  // atan2(0, 0) = 0, as FitLineFromMoments
  } else {
    const double c2 = a / r;
    *normal = {std::sqrt(std::max(0.0, 0.5 * (1.0 + c2))),
               std::copysign(std::sqrt(std::max(0.0, 0.5 * (1.0 - c2))), b)};
  }
  *offset = normal->x() * m.xm + normal->y() * m.ym;
}

namespace {
double HalfEigenGap(const SegmentMoments& m) { return std::hypot(0.5 * (m.sxx - m.syy), m.sxy); }
}  // namespace

double ResidualSumOfSquares(const SegmentMoments& m) {
  return std::max(0.0, 0.5 * (m.sxx + m.syy) - HalfEigenGap(m));
}

double SpreadAlongLine(const SegmentMoments& m) { return 0.5 * (m.sxx + m.syy) + HalfEigenGap(m); }

Eigen::Matrix2d LineCovarianceWithThetaVariance(const SegmentMoments& m, double theta, double sigma,
                                                double var_theta) {
  const double t_m = -m.xm * std::sin(theta) + m.ym * std::cos(theta);
  Eigen::Matrix2d cov;
  cov(0, 0) = sigma * sigma / static_cast<double>(m.n) + t_m * t_m * var_theta;
  cov(0, 1) = cov(1, 0) = t_m * var_theta;
  cov(1, 1) = var_theta;
  return cov;
}

Eigen::Matrix2d LineCovarianceFromMoments(const SegmentMoments& m, double theta, double sigma) {
  // A segment of coincident points has no direction: give theta a huge variance rather
  // than dividing by zero.
  constexpr double kMinSpread = 1e-12;  // m^2
  const double var_theta = sigma * sigma / std::max(SpreadAlongLine(m), kMinSpread);
  return LineCovarianceWithThetaVariance(m, theta, sigma, var_theta);
}

void SetSegmentLine(const Line2D& line, const Eigen::Matrix2d& cov, SegmentFit* fit) {
  fit->line.rho = line.rho;
  fit->line.theta = line.theta;
  fit->line.covariance = cov;
  const Eigen::Vector2d normal = line.normal();
  fit->line.first_point = fit->first_raw - (normal.dot(fit->first_raw) - line.rho) * normal;
  fit->line.last_point = fit->last_raw - (normal.dot(fit->last_raw) - line.rho) * normal;
  fit->line.n_points = static_cast<uint32_t>(fit->moments.n);
}

void FitSegment(const Eigen::Vector2d* points, size_t n, double sigma_r, bool residual_noise,
                SegmentFit* fit) {
  fit->moments = ComputeMoments(points, n);
  fit->first_raw = points[0];
  fit->last_raw = points[n - 1];
  double sigma = sigma_r;
  if (residual_noise && n > 2) {
    // Two parameters are fitted: n - 2 degrees of freedom.
    sigma =
        std::max(sigma, std::sqrt(ResidualSumOfSquares(fit->moments) / static_cast<double>(n - 2)));
  }
  fit->sigma = sigma;
  const Line2D line = FitLineFromMoments(fit->moments);
  SetSegmentLine(line, LineCovarianceFromMoments(fit->moments, line.theta, sigma), fit);
}

}  // namespace mrslam
