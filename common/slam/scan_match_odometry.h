#ifndef MRSLAM_COMMON_SLAM_SCAN_MATCH_ODOMETRY_H_
#define MRSLAM_COMMON_SLAM_SCAN_MATCH_ODOMETRY_H_

// Scan matching as odometry (not in the article, which uses the lines only): the raw beams
// of each fused scan are matched against a keyframe's, and the match, fused with the wheel
// odometry's motion, becomes the motion prior every particle then draws from
// (common/pose/scan_matcher.h does the matching). The keyframe is kept while the robot stays
// within keyframe_distance_m / keyframe_angle_deg of it, so that a robot standing still or
// creeping does not drift scan by scan. With ScanMatchOptions.submap_scans the reference is
// a local submap of recent fused scans instead (common/pose/scan_submap.h).

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "common/geometry/pose2d.h"
#include "common/pose/scan_match_options.pb.h"
#include "common/pose/scan_matcher.h"
#include "common/pose/scan_submap.h"
#include "common/slam/path_tree.h"
#include "common/time/time.h"

namespace mrslam::slam {

struct ScanMatchStats {
  uint64_t matches = 0;   // fused scans whose motion prior the match refined
  uint64_t refusals = 0;  // tried and refused (too few correspondences)
  // Among the matches: those that took the odometry's motion for wrong
  // (prior_outlier_chi2), and those accepted on the retry without the points the keyframe
  // could not see (retry_refused_in_view).
  uint64_t odometry_rejections = 0;
  uint64_t in_view_retries = 0;
  // With a submap, among the matches: those the submap refined, and those whose submap
  // match moved past ScanMatchOptions.submap_gate_chi2 from the previous scan's, which
  // then stood.
  uint64_t submap_matches = 0;
  uint64_t submap_disagreements = 0;
};

// Thread-compatible.
class ScanMatchOdometry {
 public:
  explicit ScanMatchOdometry(const ScanMatchOptions& options)
      : options_(options), submap_(options.max_correspondence_m()) {}

  // Forgets the keyframe and the counts (a filter initialised again).
  void Reset();

  // Refines the motion since the last fused scan, `delta` and its covariance (in the frame
  // of the pose there), by matching `points` against the keyframe's beams under the prior
  // covariance `prior` (the motion's with its floors). On a match, the correction is spread
  // by time over `pending` (the rows of the scans skipped since the last fused one, at
  // `last_fused`, up to `now`), so that the path does not jump at the fused scan. Then
  // `points` becomes the keyframe when there is none, the match failed, or the robot has
  // moved far enough from it (with a submap: joins it, see ScanMatchOptions.submap_scans).
  // Returns whether the motion was refined.
  bool Refine(const std::optional<ScanPoints>& points, const Eigen::Matrix3d& prior,
              Time last_fused, Time now, Pose2D* delta, Eigen::Matrix3d* delta_covariance,
              std::vector<StampedOffset>* pending);

  const ScanMatchStats& stats() const { return stats_; }
  // The scans the next fused scan will be matched against (0 or 1 without a submap).
  int reference_scans() const;

 private:
  struct SubmapScan {
    ScanPoints scan;
    Pose2D last_from_scan;  // relative to the last fused scan
  };
  bool UsesSubmap() const { return options_.submap_scans() > 1; }
  std::optional<ScanMatch> Match(const ScanPoints& points, const Pose2D& delta,
                                 const Eigen::Matrix3d& prior);
  // The match taken when the submap's moved `change` past the gate from the first's.
  ScanMatch OnDisagreement(const ScanMatch& first, const ScanMatch& refined,
                           const Eigen::Vector3d& change) const;
  void UpdateKeyframe(const std::optional<ScanPoints>& points, bool matched, const Pose2D& delta);
  void UpdateSubmap(const std::optional<ScanPoints>& points, bool matched, const Pose2D& delta);

  ScanMatchOptions options_;
  std::optional<ScanPoints> reference_scan_;  // the keyframe's beams
  Pose2D keyframe_from_last_;                 // the last fused scan's pose relative to it
  std::deque<SubmapScan> submap_scans_;       // oldest first; the last fused scan last
  ScanSubmap submap_;                         // built from submap_scans_ for each match
  ScanMatchStats stats_;
};

}  // namespace mrslam::slam

#endif  // MRSLAM_COMMON_SLAM_SCAN_MATCH_ODOMETRY_H_
