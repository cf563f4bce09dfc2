#ifndef MRSLAM_COMMON_SLAM_POSE_GRAPH_H_
#define MRSLAM_COMMON_SLAM_POSE_GRAPH_H_

// A 2D pose graph: poses (x, y, theta) tied by relative-pose measurements, solved by
// Gauss-Newton on the sparse normal equations with the first pose held fixed (Grisetti et
// al. 2010, "A tutorial on graph-based SLAM"). Edges marked robust are weighted by a
// Cauchy kernel, so that a wrong loop closure pulls less the farther it lies from the
// rest of the graph. Used by common/slam/loop_closure.h on the filter's path. Pure.

#include <Eigen/Core>
#include <vector>

#include "common/geometry/pose2d.h"

namespace mrslam::slam {

struct PoseGraphEdge {
  int from = 0;
  int to = 0;
  Pose2D from_to;  // the pose `to` measured in the frame of `from`
  // Of the error RelativePoseError, which is in the measured pose's frame; the caller's
  // information about from_to's (x, y) in `from`'s frame is taken as it is (as g2o's SE2
  // edges do): exact for an isotropic position or a measured turn of 0.
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  bool robust = false;
};

// Thread-compatible.
class PoseGraph {
 public:
  // Returns the new pose's index.
  int AddPose(const Pose2D& initial);
  // Both ends must exist; the information must be symmetric positive definite.
  void AddEdge(const PoseGraphEdge& edge);

  // Up to `iterations` Gauss-Newton steps (fewer once a step moves no pose by more than
  // 1e-6). `cauchy_scale`: the Cauchy kernel's scale on the robust edges' squared
  // Mahalanobis distance (weight 1 / (1 + chi2 / scale)). Returns the steps taken.
  int Optimize(int iterations, double cauchy_scale);

  // e^T I e for edge i at the current poses, e the error of its measurement.
  double EdgeChi2(int i) const;

  int num_poses() const { return static_cast<int>(poses_.size()); }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }
  const Pose2D& pose(int i) const { return poses_[i]; }

 private:
  std::vector<Pose2D> poses_;
  std::vector<PoseGraphEdge> edges_;
};

// The covariance of a * b for independent a and b of covariances cov_a and cov_b (first
// order): J_a cov_a J_a^T + J_b cov_b J_b^T.
Eigen::Matrix3d ComposedCovariance(const Pose2D& a, const Eigen::Matrix3d& cov_a, const Pose2D& b,
                                   const Eigen::Matrix3d& cov_b);

// The error of a measurement `from_to` of the pose of `to` in the frame of `from`:
// (Z^-1 (From^-1 To)) as (x, y, theta wrapped).
Eigen::Vector3d RelativePoseError(const Pose2D& from, const Pose2D& to, const Pose2D& from_to);

}  // namespace mrslam::slam

#endif  // MRSLAM_COMMON_SLAM_POSE_GRAPH_H_
