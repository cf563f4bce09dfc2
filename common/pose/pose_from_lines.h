#ifndef MRSLAM_COMMON_POSE_POSE_FROM_LINES_H_
#define MRSLAM_COMMON_POSE_POSE_FROM_LINES_H_

// Least-squares robot pose from associated line pairs (PAPER.md 2; the article's
// Algorithm 2 "PoseEst"), with its covariance, the degenerate cases, and an
// information-form fusion with a prior pose (what the FastSLAM 2.0 proposal uses).

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

#include "common/geometry/line2d.h"
#include "common/geometry/pose2d.h"

namespace mrslam {

// One association j = H(i): a line detected in the robot frame and the map line (map
// frame) it was associated with. Either representation of each line is accepted:
// (rho, theta) and (-rho, theta + pi) are resolved against the prior heading (or, with
// no prior, against the heading that fits best).
struct LinePair {
  Line2D detected;  // robot frame
  Line2D map;       // map frame
};

// A Gaussian prior on map_from_robot (x, y, theta), e.g. the motion model's prediction.
struct PosePrior {
  Pose2D map_from_robot;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // m^2, m rad, rad^2
};

struct PoseFromLinesOptions {
  // Noise of the detected lines (PAPER.md 2: R_xy = sigma_rho^2 [[A, C], [C, B]]^-1,
  // R_h = sigma_theta^2 / N).
  double sigma_rho = 0.02;    // m
  double sigma_theta = 0.01;  // rad
  // Position is observed along a direction only when its information is at least this
  // fraction of the strongest direction's (all lines parallel: one direction only).
  double min_information_ratio = 1e-4;
  // With a prior: fuse it in information form (true), or only fill the directions the
  // lines do not observe with it (false; the article keeps the prior position then).
  bool fuse_prior = true;
  // Without a prior, the variance reported along a direction that nothing observes, m^2.
  double unobserved_variance = 1e6;
};

struct PoseFromLines {
  Pose2D map_from_robot;
  // (x, y, theta) covariance of the estimate, m^2, m rad, rad^2.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  // Information from the lines alone: exact, zero along what they do not observe.
  Eigen::Matrix3d line_information = Eigen::Matrix3d::Zero();
  // Directions observed by the lines: 2 (position), 1 (all lines parallel: only across
  // them, along observed_direction), 0 (no association).
  int position_rank = 0;
  Eigen::Vector2d observed_direction = Eigen::Vector2d::Zero();  // unit, map frame
  bool heading_observed = false;
  bool prior_used = false;
  int n_pairs = 0;
};

// The LS pose. Returns nullopt only when there is nothing to return: no pair and no
// prior, or a prior to fuse whose covariance is not positive definite. With no pair,
// the prior is returned as it is (nothing observed).
std::optional<PoseFromLines> EstimatePoseFromLines(const LinePair* pairs, size_t n,
                                                   const PosePrior* prior,
                                                   const PoseFromLinesOptions& options);

inline std::optional<PoseFromLines> EstimatePoseFromLines(const std::vector<LinePair>& pairs,
                                                          const std::optional<PosePrior>& prior,
                                                          const PoseFromLinesOptions& options) {
  return EstimatePoseFromLines(pairs.data(), pairs.size(), prior ? &*prior : nullptr, options);
}

// The representation fix shared with the baseline: flips each pair's detected line to
// the representation whose implied heading wrap(theta_m - theta_d) is within pi/2 of
// `heading`. Writes `n` pairs to `out` (which may be `pairs`).
void AlignLinePairs(const LinePair* pairs, size_t n, double heading, LinePair* out);

// A heading to align against when there is no prior: the axial mean of the implied
// headings, turned by pi if most pairs imply the other way.
double AxialHeading(const LinePair* pairs, size_t n);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_POSE_POSE_FROM_LINES_H_
