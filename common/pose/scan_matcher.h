#ifndef MRSLAM_COMMON_POSE_SCAN_MATCHER_H_
#define MRSLAM_COMMON_POSE_SCAN_MATCHER_H_

// Point-to-line scan matching (ICP) of two raw laser scans, fused with a Gaussian prior
// on their relative pose (the odometry's motion between them): a maximum a posteriori
// estimate, so that a direction the scans cannot fix (along a corridor) keeps the prior.
//
// Why, next to the line features: a scan yields 3-6 walls, but 180-360 beams. The beams
// of two scans 0.2 m apart fix their relative pose to about a centimetre and a few tenths
// of a degree wherever there is structure, which is what keeps a particle filter's
// odometry from drifting between loop closures (GMapping's scan-matched proposal does the
// same against its grid). Pure: no I/O, no state.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "common/geometry/angle.h"
#include "common/geometry/pose2d.h"
#include "common/pose/scan_match_options.pb.h"
#include "common/sensor/sensor_data.h"

namespace mrslam {

// Whether `bearing` lies within `half_width` of `center` (rad; the span may cross pi).
inline bool BearingInSpan(double bearing, double center, double half_width) {
  return std::abs(AngleDifference(bearing, center)) <= half_width;
}

// The usable beam end points of one scan in the robot frame, in beam order, with a unit
// normal for each point whose neighbours lie on a line (zero where they do not).
struct ScanPoints {
  std::vector<Eigen::Vector2d> points;
  std::vector<Eigen::Vector2d> normals;
  std::vector<double> bearings;  // rad, in the laser frame, increasing
  Pose2D robot_from_laser;
  double angle_increment = 0.0;
  // The bearings the scanner looked at, valid beams or not, half a beam beyond the outer
  // ones (rad, laser frame): within view_half_width of view_center, the span may cross pi.
  // The whole circle (half width pi) for a 360-degree scanner or one of unknown span.
  double view_center = 0.0;
  double view_half_width = kPi;
  bool InView(double bearing) const {
    return BearingInSpan(bearing, view_center, view_half_width);
  }
};

// Drops invalid beams (NaN, below range_min, at or beyond range_max or max_range_m).
ScanPoints MakeScanPoints(const LaserScan& scan, const ScanMatchOptions& options);

struct ScanMatch {
  Pose2D base_from_current;  // the robot at the current scan, in the base frame
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of (x, y, theta), posterior
  int inliers = 0;     // correspondences within the final distance limit
  int usable = 0;      // points of the current scan that were tried
  double rms_m = 0.0;  // of the inliers' point-to-line residuals
  // (x - prior)^T P^-1 (x - prior) for the pose x matched under the prior (weakened a
  // hundredfold with floors), before any rejection.
  double prior_mahalanobis2 = 0.0;
  // Past ScanMatchOptions.prior_outlier_chi2: matched again under the weakened prior only.
  bool prior_rejected = false;
  // Refused at first, matched by the ScanMatchOptions.retry_refused_in_view retry.
  bool retried_in_view = false;
};

// What a scan is matched against: points with unit normals in one frame (zero normals are
// never paired), and the search for the nearest of them. One scan (MatchScans) or several
// merged into a local submap (common/pose/scan_submap.h).
class MatchReference {
 public:
  virtual ~MatchReference() = default;
  virtual bool empty() const = 0;
  virtual const Eigen::Vector2d& point(int j) const = 0;
  virtual const Eigen::Vector2d& normal(int j) const = 0;
  // The point with a normal nearest to `q` (reference frame), -1 if none; one farther than
  // `radius` may be returned or not. `in_view`, if not null: whether a scanner of the
  // reference could have seen q (the in-view retry leaves out the points it could not).
  virtual int Nearest(const Eigen::Vector2d& q, double radius, double* distance2,
                      bool* in_view) const = 0;
};

// Matches `current` against `reference`, for the pose base_from_current, starting at and
// regularised by the prior N(prior_mean, prior_covariance) on it (prior_covariance must be
// positive definite). The base frame is where the motion prior lives (the last fused scan);
// `reference_from_base` places it in the reference scan's frame (identity when the
// reference is that scan; a keyframe's pose relative to it otherwise, taken as exact).
// nullopt when too few points correspond (min_inliers, min_inlier_fraction), even in the
// ScanMatchOptions.retry_refused_in_view retry if set: the caller keeps its prior. A match
// farther from the prior than ScanMatchOptions.prior_outlier_chi2 takes the prior for wrong
// (ScanMatch.prior_rejected) and is matched again under a weakened prior; if that second
// match fails, the first stands (not rejected).
std::optional<ScanMatch> MatchScans(const ScanPoints& reference, const Pose2D& reference_from_base,
                                    const ScanPoints& current, const Pose2D& prior_mean,
                                    const Eigen::Matrix3d& prior_covariance,
                                    const ScanMatchOptions& options);

// The same against any reference, starting the iterations at `start` (the prior mean when
// null; the prior stays what it is).
std::optional<ScanMatch> MatchToReference(const MatchReference& reference,
                                          const Pose2D& reference_from_base,
                                          const ScanPoints& current, const Pose2D& prior_mean,
                                          const Eigen::Matrix3d& prior_covariance,
                                          const ScanMatchOptions& options,
                                          const Pose2D* start = nullptr);

// x - prior as (dx, dy, dtheta wrapped): the error of a pose estimate from its prior.
Eigen::Vector3d PoseInnovation(const Eigen::Vector3d& x, const Pose2D& prior);

// One Gauss-Newton step of a matcher, x -= H^-1 g. False when the step is not finite;
// `converged` says whether it was below 10 um and 1 urad.
bool GaussNewtonStep(const Eigen::Matrix3d& hessian, const Eigen::Vector3d& gradient,
                     Eigen::Vector3d* x, bool* converged);

// The information `info` of a pose (x, y, theta) measurement, possibly singular (a
// corridor), with floors sigma_xy and sigma_theta added to its covariance:
// (info^-1 + F)^-1 = info (I + F info)^-1, without inverting `info`.
Eigen::Matrix3d FloorInformation(const Eigen::Matrix3d& info, double sigma_xy, double sigma_theta);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_POSE_SCAN_MATCHER_H_
