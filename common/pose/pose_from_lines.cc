#include "common/pose/pose_from_lines.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "common/geometry/angle.h"

namespace mrslam {
namespace {

// PAPER.md 2 sums over the associated pairs, for one choice of representations.
struct LineSums {
  double a = 0.0, b = 0.0, c = 0.0;  // sum cos^2, sin^2, sin cos of theta_m
  double d = 0.0, e = 0.0;           // sum (rho_d - rho_m) cos, (rho_d - rho_m) sin
  double f = 0.0;                    // sum (rho_d - rho_m)^2, for the residual
  // Sum of the implied headings wrap(theta_m - theta_d) as offsets from the heading the
  // representations were aligned to (each within pi/2 of it), and their mean heading.
  double offset_sum = 0.0;
  double heading = 0.0;
  int unflipped = 0;
};

// Wraps to (-pi, pi] with additions only: a few steps for angles near the range,
// cheaper than std::remainder on this hot path.
double WrapNear(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a <= -kPi) a += 2.0 * kPi;
  return a;
}

LineSums Accumulate(const LinePair* pairs, size_t n, double heading) {
  LineSums s;
  for (size_t i = 0; i < n; ++i) {
    const Line2D& d = pairs[i].detected;
    const Line2D& m = pairs[i].map;
    // The implied heading theta_m - theta_d, as an offset from `heading`.
    double offset = WrapNear(m.theta - d.theta - heading);
    double rho_d = d.rho;
    if (std::abs(offset) > kPi / 2.0) {
      rho_d = -rho_d;  // (-rho, theta + pi): the same line
      offset = WrapNear(offset - kPi);
    } else {
      ++s.unflipped;
    }
    const double cm = std::cos(m.theta), sm = std::sin(m.theta);
    const double dr = rho_d - m.rho;
    s.a += cm * cm;
    s.b += sm * sm;
    s.c += sm * cm;
    s.d += dr * cm;
    s.e += dr * sm;
    s.f += dr * dr;
    s.offset_sum += offset;
  }
  s.heading = WrapAngle(heading + s.offset_sum / static_cast<double>(n));
  return s;
}

// Position from the sums: rank, observed direction, the estimate (minimum norm when
// rank 1) and the residual sum of squares of the rho equations.
struct PositionSolution {
  int rank = 0;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  Eigen::Vector2d u = Eigen::Vector2d::Zero();  // strongest direction
  Eigen::Vector2d v = Eigen::Vector2d::Zero();  // weakest direction
  double lambda_u = 0.0, lambda_v = 0.0;
  double residual = 0.0;
};

PositionSolution SolvePosition(const LineSums& s, double min_ratio) {
  PositionSolution sol;
  // Eigen decomposition of M = [[A, C], [C, B]] in closed form.
  const double half_trace = 0.5 * (s.a + s.b);
  const double half_diff = 0.5 * (s.a - s.b);
  const double gap = std::sqrt(half_diff * half_diff + s.c * s.c);
  sol.lambda_u = half_trace + gap;
  sol.lambda_v = half_trace - gap;
  // Eigenvector of lambda_u: (lambda_u - B, C) or (C, lambda_u - A), the longer one.
  const Eigen::Vector2d e1(sol.lambda_u - s.b, s.c), e2(s.c, sol.lambda_u - s.a);
  const Eigen::Vector2d e = e1.squaredNorm() >= e2.squaredNorm() ? e1 : e2;
  const double e_norm = e.norm();
  sol.u = e_norm > 0.0 ? Eigen::Vector2d(e / e_norm) : Eigen::Vector2d(1.0, 0.0);
  sol.v = {-sol.u.y(), sol.u.x()};
  if (sol.lambda_u <= 0.0) return sol;
  const Eigen::Vector2d g(-s.d, -s.e);  // M p = g
  if (sol.lambda_v > min_ratio * sol.lambda_u) {
    sol.rank = 2;
    // PAPER.md 2: x = (C E - B D) / (A B - C^2), y = (C D - A E) / (A B - C^2).
    const double det = s.a * s.b - s.c * s.c;
    sol.p = {(s.c * s.e - s.b * s.d) / det, (s.c * s.d - s.a * s.e) / det};
  } else {
    sol.rank = 1;
    sol.p = (sol.u.dot(g) / sol.lambda_u) * sol.u;
  }
  const Eigen::Matrix2d m = (Eigen::Matrix2d() << s.a, s.c, s.c, s.b).finished();
  sol.residual = std::max(0.0, s.f - 2.0 * g.dot(sol.p) + sol.p.dot(m * sol.p));
  return sol;
}

}  // namespace

void AlignLinePairs(const LinePair* pairs, size_t n, double heading, LinePair* out) {
  for (size_t i = 0; i < n; ++i) {
    LinePair pair = pairs[i];
    const double implied = WrapAngle(pair.map.theta - pair.detected.theta);
    if (std::abs(AngleDifference(implied, heading)) > kPi / 2.0) {
      pair.detected = Line2D{-pair.detected.rho, WrapAngle(pair.detected.theta + kPi)};
    }
    out[i] = pair;
  }
}

double AxialHeading(const LinePair* pairs, size_t n) {
  double s2 = 0.0, c2 = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double implied = pairs[i].map.theta - pairs[i].detected.theta;
    s2 += std::sin(2.0 * implied);
    c2 += std::cos(2.0 * implied);
  }
  const double axial = 0.5 * std::atan2(s2, c2);
  const LineSums s = Accumulate(pairs, n, axial);
  return 2 * s.unflipped >= static_cast<int>(n) ? axial : WrapAngle(axial + kPi);
}

std::optional<PoseFromLines> EstimatePoseFromLines(const LinePair* pairs, size_t n,
                                                   const PosePrior* prior,
                                                   const PoseFromLinesOptions& options) {
  PoseFromLines out;
  out.n_pairs = static_cast<int>(n);
  if (n == 0) {
    // No association: the prior is kept.
    if (!prior) return std::nullopt;
    out.map_from_robot = prior->map_from_robot;
    out.covariance = prior->covariance;
    out.prior_used = true;
    return out;
  }

  // Representations: against the prior heading, else the better of the two headings
  // that the lines' axes allow (with ties, and with fewer than three lines, both fit
  // equally: the majority of pairs decides).
  LineSums sums;
  PositionSolution position;
  if (prior) {
    sums = Accumulate(pairs, n, prior->map_from_robot.theta);
    position = SolvePosition(sums, options.min_information_ratio);
  } else {
    const double axial = AxialHeading(pairs, n);
    sums = Accumulate(pairs, n, axial);
    position = SolvePosition(sums, options.min_information_ratio);
    const LineSums other_sums = Accumulate(pairs, n, WrapAngle(axial + kPi));
    const PositionSolution other = SolvePosition(other_sums, options.min_information_ratio);
    constexpr double kResidualTie = 1e-9;  // m^2
    if (other.residual + kResidualTie < position.residual) {
      sums = other_sums;
      position = other;
    }
  }

  // PAPER.md 2: h = circular mean of wrap(theta_m - theta_d), R_h = sigma_theta^2 / N;
  // the mean is taken of the angles unwrapped around the aligned heading (all within
  // pi/2 of it), which needs no sin/cos per line.
  const double heading = sums.heading;
  const double var_rho = options.sigma_rho * options.sigma_rho;
  const double var_theta = options.sigma_theta * options.sigma_theta;
  out.heading_observed = true;
  out.position_rank = position.rank;
  out.observed_direction = position.u;

  // The lines' information: position along the observed directions, heading.
  Eigen::Matrix2d info_xy = position.lambda_u / var_rho * position.u * position.u.transpose();
  if (position.rank == 2) {
    info_xy += position.lambda_v / var_rho * position.v * position.v.transpose();
  }
  out.line_information.topLeftCorner<2, 2>() = info_xy;
  out.line_information(2, 2) = static_cast<double>(n) / var_theta;

  if (prior && options.fuse_prior) {
    // Information form: Lambda = P^-1 + I_lines, eta = P^-1 mu + I_lines z, with the
    // measured heading taken on the prior's side of the wrap.
    const Eigen::Vector3d mu = prior->map_from_robot.vector();
    const Eigen::Vector3d z(position.p.x(), position.p.y(),
                            mu.z() + AngleDifference(heading, mu.z()));
    const Eigen::LLT<Eigen::Matrix3d> prior_llt(prior->covariance);
    if (prior_llt.info() != Eigen::Success) return std::nullopt;
    const Eigen::Matrix3d prior_info = prior_llt.solve(Eigen::Matrix3d::Identity());
    const Eigen::Matrix3d info = prior_info + out.line_information;
    const Eigen::Vector3d eta = prior_info * mu + out.line_information * z;
    const Eigen::LLT<Eigen::Matrix3d> llt(info);
    const Eigen::Vector3d x = llt.solve(eta);
    out.map_from_robot = Pose2D(x.x(), x.y(), x.z());
    out.covariance = llt.solve(Eigen::Matrix3d::Identity());
    out.prior_used = true;
    return out;
  }

  // The article's estimate: R_xy = sigma_rho^2 M^-1 where observed.
  Eigen::Vector2d p = position.p;
  Eigen::Matrix2d cov_xy = var_rho / position.lambda_u * position.u * position.u.transpose();
  if (position.rank == 2) {
    cov_xy += var_rho / position.lambda_v * position.v * position.v.transpose();
  } else if (prior) {
    // Keep the prior along the direction the lines do not observe.
    const Eigen::Vector2d prior_p = prior->map_from_robot.translation();
    p += position.v.dot(prior_p) * position.v;
    cov_xy += position.v.dot(prior->covariance.topLeftCorner<2, 2>() * position.v) * position.v *
              position.v.transpose();
    out.prior_used = true;
  } else {
    cov_xy += options.unobserved_variance * position.v * position.v.transpose();
  }
  // Already wrapped: set the fields, no second wrap.
  out.map_from_robot.x = p.x();
  out.map_from_robot.y = p.y();
  out.map_from_robot.theta = heading;
  out.covariance.topLeftCorner<2, 2>() = cov_xy;
  out.covariance(2, 2) = var_theta / static_cast<double>(n);
  return out;
}

}  // namespace mrslam
