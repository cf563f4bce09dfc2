#include "common/slam/scan_match_odometry.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "common/geometry/angle.h"

namespace mrslam::slam {

void ScanMatchOdometry::Reset() {
  reference_scan_.reset();
  keyframe_from_last_ = Pose2D();
  submap_scans_.clear();
  stats_ = ScanMatchStats();
}

int ScanMatchOdometry::reference_scans() const {
  return UsesSubmap() ? static_cast<int>(submap_scans_.size()) : (reference_scan_ ? 1 : 0);
}

std::optional<ScanMatch> ScanMatchOdometry::Match(const ScanPoints& points, const Pose2D& delta,
                                                  const Eigen::Matrix3d& prior) {
  if (!UsesSubmap()) {
    if (!reference_scan_) return std::nullopt;
    return MatchScans(*reference_scan_, keyframe_from_last_, points, delta, prior, options_);
  }
  if (submap_scans_.empty()) return std::nullopt;
  // First against the previous fused scan alone, as without a submap: its bearing-ordered
  // search is the surer start in a fast turn. Then from there against the whole submap.
  const std::optional<ScanMatch> first =
      MatchScans(submap_scans_.back().scan, Pose2D(), points, delta, prior, options_);
  if (!first || submap_scans_.size() < 2) return first;
  submap_.Clear();
  for (const SubmapScan& member : submap_scans_) submap_.Add(member.scan, member.last_from_scan);
  const std::optional<ScanMatch> refined = MatchToReference(
      submap_, Pose2D(), points, delta, prior, options_, &first->base_from_current);
  if (!refined) return first;
  const Eigen::Vector3d change = PoseInnovation(refined->base_from_current.vector(),
                                                first->base_from_current);
  if (options_.submap_gate_chi2() > 0.0 &&
      change.dot(first->covariance.inverse() * change) > options_.submap_gate_chi2()) {
    ++stats_.submap_disagreements;
    return OnDisagreement(*first, *refined, change);
  }
  ++stats_.submap_matches;
  return refined;
}

ScanMatch ScanMatchOdometry::OnDisagreement(const ScanMatch& first, const ScanMatch& refined,
                                            const Eigen::Vector3d& change) const {
  ScanMatch taken = first;
  switch (options_.submap_disagreement()) {
    case ScanMatchOptions::PREVIOUS_SCAN:
      break;
    case ScanMatchOptions::PREVIOUS_SCAN_WIDENED:
      taken.covariance += change * change.transpose();
      break;
    case ScanMatchOptions::EVEN_MIXTURE: {
      const Eigen::Vector3d mid = first.base_from_current.vector() + 0.5 * change;
      taken.base_from_current = Pose2D(mid.x(), mid.y(), WrapAngle(mid.z()));
      taken.covariance =
          0.5 * (first.covariance + refined.covariance) + 0.25 * change * change.transpose();
      break;
    }
  }
  return taken;
}

bool ScanMatchOdometry::Refine(const std::optional<ScanPoints>& points,
                               const Eigen::Matrix3d& prior, Time last_fused, Time now,
                               Pose2D* delta, Eigen::Matrix3d* delta_covariance,
                               std::vector<StampedOffset>* pending) {
  bool matched = false;
  if (points && reference_scans() > 0) {
    const std::optional<ScanMatch> match = Match(*points, *delta, prior);
    if (match) {
      const Pose2D correction = RelativePose(*delta, match->base_from_current);
      const double span = SecondsBetween(last_fused, now);
      for (StampedOffset& row : *pending) {
        const double since = SecondsBetween(last_fused, row.stamp);
        const double f = span > 0.0 ? std::clamp(since / span, 0.0, 1.0) : 1.0;
        row.parent_from_robot = row.parent_from_robot *
                                Pose2D(f * correction.x, f * correction.y, f * correction.theta);
      }
      *delta = match->base_from_current;
      *delta_covariance = match->covariance;
      ++stats_.matches;
      if (match->prior_rejected) ++stats_.odometry_rejections;
      if (match->retried_in_view) ++stats_.in_view_retries;
      matched = true;
    } else {
      ++stats_.refusals;
    }
  }
  if (UsesSubmap()) {
    UpdateSubmap(points, matched, *delta);
  } else {
    UpdateKeyframe(points, matched, *delta);
  }
  return matched;
}

void ScanMatchOdometry::UpdateKeyframe(const std::optional<ScanPoints>& points, bool matched,
                                       const Pose2D& delta) {
  if (matched) keyframe_from_last_ = keyframe_from_last_ * delta;
  const bool keyframes =
      options_.keyframe_distance_m() > 0.0 || options_.keyframe_angle_deg() > 0.0;
  if (!points) {
    reference_scan_.reset();
  } else if (!matched || !keyframes ||
             (options_.keyframe_distance_m() > 0.0 &&
              keyframe_from_last_.translation().norm() >= options_.keyframe_distance_m()) ||
             (options_.keyframe_angle_deg() > 0.0 &&
              std::abs(keyframe_from_last_.theta) >= DegToRad(options_.keyframe_angle_deg()))) {
    reference_scan_ = points;  // a copy only when the scan becomes the reference
    keyframe_from_last_ = Pose2D();
  }
}

void ScanMatchOdometry::UpdateSubmap(const std::optional<ScanPoints>& points, bool matched,
                                     const Pose2D& delta) {
  if (!points || !matched) {
    // Without a match the submap cannot be placed relative to the current scan.
    submap_scans_.clear();
    if (points) submap_scans_.push_back({*points, Pose2D()});
    return;
  }
  const Pose2D current_from_last = delta.inverse();
  for (SubmapScan& member : submap_scans_) {
    member.last_from_scan = current_from_last * member.last_from_scan;
  }
  // The previous fused scan stays only when it is far enough from the one before it.
  const size_t n = submap_scans_.size();
  if (n >= 2) {
    const Pose2D apart =
        RelativePose(submap_scans_[n - 2].last_from_scan, submap_scans_[n - 1].last_from_scan);
    if (apart.translation().norm() < options_.submap_spacing_m() &&
        std::abs(apart.theta) < DegToRad(options_.submap_spacing_deg())) {
      submap_scans_.pop_back();
    }
  }
  submap_scans_.push_back({*points, Pose2D()});
  while (static_cast<int>(submap_scans_.size()) > options_.submap_scans()) {
    submap_scans_.pop_front();
  }
}

}  // namespace mrslam::slam
