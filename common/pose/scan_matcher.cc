#include "common/pose/scan_matcher.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "common/geometry/angle.h"

namespace mrslam {
namespace {

// Neighbours on each side considered for a normal (and within normal_radius_m). Few, on
// purpose: on a near wall the beams are millimetres apart and the range noise then fails
// the flatness test, so near points seldom become references and a near wall (or a person
// beside the robot) does not outweigh the far structure that fixes the heading. Fitting over
// the whole radius instead made fr079 2.44 m and mit-csail 0.84 m over ten seeds (README).
constexpr int kNormalNeighbours = 4;
// A normal needs this many points (the point included) ...
constexpr int kMinNormalPoints = 3;
// ... spread along a line: smallest over largest eigenvalue of their scatter.
constexpr double kMaxFlatness = 0.04;

Eigen::Vector2d NormalAt(const std::vector<Eigen::Vector2d>& points, int i, double radius) {
  const int n = static_cast<int>(points.size());
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  int count = 0;
  const int lo = std::max(0, i - kNormalNeighbours), hi = std::min(n - 1, i + kNormalNeighbours);
  for (int j = lo; j <= hi; ++j) {
    if ((points[j] - points[i]).norm() > radius) continue;
    mean += points[j];
    ++count;
  }
  if (count < kMinNormalPoints) return Eigen::Vector2d::Zero();
  mean /= count;
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (int j = lo; j <= hi; ++j) {
    if ((points[j] - points[i]).norm() > radius) continue;
    const Eigen::Vector2d d = points[j] - mean;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
  const Eigen::Vector2d values = eigen.eigenvalues();  // increasing
  if (values(1) <= 0.0 || values(0) > kMaxFlatness * values(1)) return Eigen::Vector2d::Zero();
  return eigen.eigenvectors().col(0).normalized();
}

// One scan as the reference: its points are in beam order, so the nearest one is searched
// within a window of bearings around q's projection into its laser (the window is set by
// ScanMatchOptions.search_window_deg; `radius` is not needed).
class ScanReference : public MatchReference {
 public:
  ScanReference(const ScanPoints& scan, const ScanMatchOptions& options)
      : scan_(scan), laser_from_robot_(scan.robot_from_laser.inverse()) {
    const double increment =
        std::abs(scan.angle_increment) > 1e-6 ? std::abs(scan.angle_increment) : DegToRad(1.0);
    window_ = std::max(
        1, static_cast<int>(std::ceil(DegToRad(options.search_window_deg()) / increment)));
  }
  bool empty() const override { return scan_.points.empty(); }
  const Eigen::Vector2d& point(int j) const override { return scan_.points[j]; }
  const Eigen::Vector2d& normal(int j) const override { return scan_.normals[j]; }
  int Nearest(const Eigen::Vector2d& q, double /*radius*/, double* distance2,
              bool* in_view) const override {
    const Eigen::Vector2d in_laser = laser_from_robot_ * q;
    const double bearing = std::atan2(in_laser.y(), in_laser.x());
    if (in_view != nullptr) *in_view = scan_.InView(bearing);
    const int n = static_cast<int>(scan_.bearings.size());
    const int center = static_cast<int>(
        std::lower_bound(scan_.bearings.begin(), scan_.bearings.end(), bearing) -
        scan_.bearings.begin());
    int best = -1;
    double best_d2 = 0.0;
    for (int j = std::max(0, center - window_); j < std::min(n, center + window_ + 1); ++j) {
      if (scan_.normals[j].isZero()) continue;
      const double d2 = (scan_.points[j] - q).squaredNorm();
      if (best < 0 || d2 < best_d2) {
        best = j;
        best_d2 = d2;
      }
    }
    *distance2 = best_d2;
    return best;
  }

 private:
  const ScanPoints& scan_;
  Pose2D laser_from_robot_;
  int window_ = 1;
};

}  // namespace

ScanPoints MakeScanPoints(const LaserScan& scan, const ScanMatchOptions& options) {
  ScanPoints out;
  out.robot_from_laser = scan.robot_from_laser;
  out.angle_increment = scan.angle_increment;
  // A single beam or a zero increment says nothing of the span: then everything is in
  // view, and the in-view retry drops no point.
  const double beam_count = static_cast<double>(scan.ranges.size());
  if (beam_count >= 2 && scan.angle_increment != 0.0) {
    out.view_center = WrapAngle(scan.angle_min + 0.5 * scan.angle_increment * (beam_count - 1.0));
    out.view_half_width = std::min(kPi, 0.5 * std::abs(scan.angle_increment) * beam_count);
  }
  // A scan without a sensible maximum (unset, 0) is limited by max_range_m alone.
  const double max_range = scan.range_max > scan.range_min
                               ? std::min<double>(options.max_range_m(), scan.range_max)
                               : options.max_range_m();
  // Bearings wrapped into (-pi, pi] and in increasing order (the correspondence search
  // bisects them), whatever the scanner's start angle and direction. A 360-degree scanner
  // loses only the neighbours across the seam at -pi.
  std::vector<std::pair<double, Eigen::Vector2d>> beams;
  beams.reserve(scan.ranges.size());
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r < scan.range_min || r >= max_range || r <= 0.0) continue;
    const double bearing =
        WrapAngle(scan.angle_min + scan.angle_increment * static_cast<double>(i));
    beams.emplace_back(bearing, Eigen::Vector2d(r * std::cos(bearing), r * std::sin(bearing)));
  }
  std::stable_sort(beams.begin(), beams.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [bearing, in_laser] : beams) {
    out.bearings.push_back(bearing);
    out.points.push_back(scan.robot_from_laser * in_laser);
  }
  out.normals.resize(out.points.size());
  for (size_t i = 0; i < out.points.size(); ++i) {
    out.normals[i] = NormalAt(out.points, static_cast<int>(i), options.normal_radius_m());
  }
  return out;
}

std::optional<ScanMatch> MatchScans(const ScanPoints& reference, const Pose2D& reference_from_base,
                                    const ScanPoints& current, const Pose2D& prior_mean,
                                    const Eigen::Matrix3d& prior_covariance,
                                    const ScanMatchOptions& options) {
  return MatchToReference(ScanReference(reference, options), reference_from_base, current,
                          prior_mean, prior_covariance, options);
}

std::optional<ScanMatch> MatchToReference(const MatchReference& reference,
                                          const Pose2D& reference_from_base,
                                          const ScanPoints& current, const Pose2D& prior_mean,
                                          const Eigen::Matrix3d& prior_covariance,
                                          const ScanMatchOptions& options, const Pose2D* start) {
  if (reference.empty() || current.points.empty()) return std::nullopt;
  const Eigen::Matrix3d prior_info_full = prior_covariance.inverse();
  if (!prior_info_full.allFinite()) return std::nullopt;
  // With floors, the beams are matched under a prior weakened a hundredfold (it only keeps
  // unconstrained directions in place) and the match is fused with the full prior after.
  const bool floored = options.min_sigma_xy_m() > 0.0 || options.min_sigma_theta_deg() > 0.0;
  constexpr double kWeakening = 100.0;
  const Eigen::Matrix3d weakened_prior_info = prior_info_full / kWeakening;
  const Eigen::Matrix3d& prior_info = floored ? weakened_prior_info : prior_info_full;
  const double inv_var = 1.0 / (options.point_sigma_m() * options.point_sigma_m());
  const int stride = options.current_stride();
  const double cb = std::cos(reference_from_base.theta), sb = std::sin(reference_from_base.theta);
  const int iterations = options.iterations();
  const int shrink_iterations = std::max(1, iterations / 2);

  // Gauss-Newton from *x under the prior information `weight`; false when a step is not
  // finite. Leaves the last iteration's Hessian (prior included) and inlier counts.
  ScanMatch match;
  bool view_only = false;
  Eigen::Matrix3d hessian = prior_info;
  const auto iterate = [&](const Eigen::Matrix3d& weight, Eigen::Vector3d* x) {
    for (int it = 0; it < iterations; ++it) {
      const double fraction = std::min(1.0, static_cast<double>(it) / shrink_iterations);
      const double limit =
          options.max_correspondence_m() +
          (options.min_correspondence_m() - options.max_correspondence_m()) * fraction;
      const Pose2D t(x->x(), x->y(), x->z());
      const Pose2D reference_from_current = reference_from_base * t;
      const double c = std::cos(t.theta), s = std::sin(t.theta);
      const Eigen::Vector3d prior_error = PoseInnovation(*x, prior_mean);
      hessian = weight;
      Eigen::Vector3d gradient = weight * prior_error;
      int inliers = 0, usable = 0;
      double sum_r2 = 0.0;
      for (size_t i = 0; i < current.points.size(); i += stride) {
        const Eigen::Vector2d& p = current.points[i];
        const Eigen::Vector2d q = reference_from_current * p;
        double d2 = 0.0;
        bool in_view = true;  // asked in the retry only
        const int j = reference.Nearest(q, limit, &d2, view_only ? &in_view : nullptr);
        // In the retry, a point the reference scan could not have seen (the robot turned
        // it into view) is neither paired nor counted against the match.
        if (view_only && !in_view) continue;
        ++usable;
        if (j < 0 || d2 > limit * limit) continue;
        const Eigen::Vector2d& n = reference.normal(j);
        const double r = n.dot(q - reference.point(j));
        // r = n^T (A (R(theta) p + t) - q_j) for A = reference_from_base: the derivatives
        // take the normal into the base frame.
        const Eigen::Vector2d nb(cb * n.x() + sb * n.y(), -sb * n.x() + cb * n.y());
        const Eigen::Vector3d jac(
            nb.x(), nb.y(), nb.x() * (-s * p.x() - c * p.y()) + nb.y() * (c * p.x() - s * p.y()));
        const double w = std::abs(r) <= options.huber_m() ? 1.0 : options.huber_m() / std::abs(r);
        hessian += w * inv_var * jac * jac.transpose();
        gradient += w * inv_var * r * jac;
        ++inliers;
        sum_r2 += r * r;
      }
      match.inliers = inliers;
      match.usable = usable;
      match.rms_m = inliers > 0 ? std::sqrt(sum_r2 / inliers) : 0.0;
      bool converged = false;
      if (!GaussNewtonStep(hessian, gradient, x, &converged)) return false;
      if (fraction >= 1.0 && converged) break;
    }
    return true;
  };

  const auto too_few = [&] {
    return match.inliers < options.min_inliers() ||
           match.inliers < options.min_inlier_fraction() * match.usable;
  };
  const Eigen::Vector3d x0 = start != nullptr ? start->vector() : prior_mean.vector();
  Eigen::Vector3d x = x0;
  bool matched = iterate(prior_info, &x) && !too_few();
  if (!matched && options.retry_refused_in_view()) {
    view_only = true;
    x = x0;
    matched = iterate(prior_info, &x) && !too_few();
    match.retried_in_view = matched;
  }
  if (!matched) return std::nullopt;
  // An odometry fault (a slipping wheel, a log that lost the sign of reversing) puts the
  // prior far from where the beams put the robot, and the match fused with it lands in
  // between. Past the gate the beams are matched again, from there, under the weakened
  // prior only (with floors they were already), which then just holds the directions the
  // beams leave open. The gate sees the pull the beams win against the prior, so a prior
  // far more certain than the beams hides its own fault. Should the second match fail,
  // the first one stands: it is still better than the odometry alone.
  const Eigen::Vector3d pull = PoseInnovation(x, prior_mean);
  match.prior_mahalanobis2 = pull.dot(prior_info_full * pull);
  match.prior_rejected =
      options.prior_outlier_chi2() > 0.0 && match.prior_mahalanobis2 > options.prior_outlier_chi2();
  if (match.prior_rejected && !floored) {
    const ScanMatch first = match;
    const Eigen::Vector3d first_x = x;
    const Eigen::Matrix3d first_hessian = hessian;
    if (!iterate(weakened_prior_info, &x) || too_few()) {
      match = first;
      match.prior_rejected = false;
      x = first_x;
      hessian = first_hessian;
    }
  }
  if (floored) {
    // The beams' own information B (singular along a corridor), floored, B_f = (B^-1 + F)^-1
    // = B (I + F B)^-1, fused with the prior in information form: a direction the beams
    // leave open keeps the prior, and no singular matrix is inverted.
    const Eigen::Matrix3d beams_info = hessian - prior_info;
    const Eigen::Matrix3d floored_info = FloorInformation(beams_info, options.min_sigma_xy_m(),
                                                          DegToRad(options.min_sigma_theta_deg()));
    hessian = (match.prior_rejected ? weakened_prior_info : prior_info_full) + floored_info;
    x = prior_mean.vector() + hessian.ldlt().solve(floored_info * pull);
    if (!x.allFinite()) return std::nullopt;
  }
  match.base_from_current = Pose2D(x.x(), x.y(), x.z());
  const Eigen::Matrix3d covariance = hessian.inverse();
  match.covariance = 0.5 * (covariance + covariance.transpose());
  if (!match.covariance.allFinite()) return std::nullopt;
  return match;
}

Eigen::Vector3d PoseInnovation(const Eigen::Vector3d& x, const Pose2D& prior) {
  return Eigen::Vector3d(x.x() - prior.x, x.y() - prior.y, AngleDifference(x.z(), prior.theta));
}

bool GaussNewtonStep(const Eigen::Matrix3d& hessian, const Eigen::Vector3d& gradient,
                     Eigen::Vector3d* x, bool* converged) {
  const Eigen::Vector3d step = -hessian.ldlt().solve(gradient);
  if (!step.allFinite()) return false;
  *x += step;
  *converged = step.head<2>().norm() < 1e-5 && std::abs(step.z()) < 1e-6;
  return true;
}

Eigen::Matrix3d FloorInformation(const Eigen::Matrix3d& info, double sigma_xy, double sigma_theta) {
  const Eigen::Matrix3d floor =
      Eigen::Vector3d(sigma_xy * sigma_xy, sigma_xy * sigma_xy, sigma_theta * sigma_theta)
          .asDiagonal();
  return info * (Eigen::Matrix3d::Identity() + floor * info).inverse();
}

}  // namespace mrslam
