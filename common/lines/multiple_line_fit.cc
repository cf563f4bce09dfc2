#include "common/lines/multiple_line_fit.h"

#include <cmath>

#include "common/geometry/angle.h"

namespace mrslam {

MultipleFitResult FitMultipleLines(const MultipleFitParams& params, SegmentFit* fits, size_t n) {
  MultipleFitResult result;
  if (n == 0) return result;
  // Reference: the most reliable line.
  size_t ref = 0;
  double best = -1.0;
  for (size_t k = 0; k < n; ++k) {
    const double score = params.reference == MultipleFitParams::Reference::kLongest
                             ? (fits[k].line.last_point - fits[k].line.first_point).squaredNorm()
                             : static_cast<double>(fits[k].moments.n);
    if (score > best) {
      best = score;
      ref = k;
    }
  }
  result.reference = static_cast<int>(ref);
  const double theta0 = fits[ref].line.theta;
  constexpr double kQuarter = kPi / 2.0;

  // PAPER.md 1, step 6: A = sum [2 Sxy cos(2c) + (Syy - Sxx) sin(2c)],
  // B = sum [(Syy - Sxx) cos(2c) - 2 Sxy sin(2c)], delta = 1/2 atan2(-A, B).
  // A line is constrained when its angle to the reference is within the tolerance of a
  // multiple of pi/2 (and, with consistency_chi2, within its noise of it); c_k is then the
  // reference angle plus that multiple.
  // The reference's variance as fitted alone: the second pass below runs after the
  // reference has been refitted, and must make the same decisions as the first. Each other
  // line is tested before its own refit.
  const double ref_var_theta = fits[ref].line.covariance(1, 1);
  auto constraint_of = [&](size_t k, double* c) {
    const double offset = AngleDifference(fits[k].line.theta, theta0);
    const double quarters = std::round(offset / kQuarter);
    const double off = offset - quarters * kQuarter;
    if (std::abs(off) > params.tolerance) return false;
    if (params.consistency_chi2 > 0.0 && k != ref &&
        off * off > params.consistency_chi2 * (fits[k].line.covariance(1, 1) + ref_var_theta)) {
      return false;
    }
    *c = theta0 + quarters * kQuarter;
    return true;
  };
  double a = 0.0, b = 0.0, information = 0.0;
  for (size_t k = 0; k < n; ++k) {
    double c;
    if (!constraint_of(k, &c)) continue;
    const SegmentMoments& m = fits[k].moments;
    const double c2 = std::cos(2.0 * c), s2 = std::sin(2.0 * c);
    a += 2.0 * m.sxy * c2 + (m.syy - m.sxx) * s2;
    b += (m.syy - m.sxx) * c2 - 2.0 * m.sxy * s2;
    information += 1.0 / fits[k].line.covariance(1, 1);
    ++result.constrained;
  }
  result.delta = 0.5 * std::atan2(-a, b);
  const double var_theta = 1.0 / information;
  for (size_t k = 0; k < n; ++k) {
    double c;
    if (!constraint_of(k, &c)) continue;
    const SegmentMoments& m = fits[k].moments;
    const double theta = c + result.delta;
    const Line2D line = CanonicalLine(m.xm * std::cos(theta) + m.ym * std::sin(theta), theta);
    SetSegmentLine(line, LineCovarianceWithThetaVariance(m, line.theta, fits[k].sigma, var_theta),
                   &fits[k]);
  }
  return result;
}

}  // namespace mrslam
