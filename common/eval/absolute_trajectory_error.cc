#include "common/eval/absolute_trajectory_error.h"

#include <algorithm>
#include <cmath>

#include "common/check/check.h"
#include "common/geometry/angle.h"

namespace mrslam::eval {

Pose2D AlignRigid2D(const std::vector<Eigen::Vector2d>& source,
                    const std::vector<Eigen::Vector2d>& target) {
  MRSLAM_CHECK(source.size() == target.size());
  if (source.empty()) return Pose2D();
  Eigen::Vector2d source_mean = Eigen::Vector2d::Zero(), target_mean = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < source.size(); ++i) {
    source_mean += source[i];
    target_mean += target[i];
  }
  source_mean /= static_cast<double>(source.size());
  target_mean /= static_cast<double>(target.size());
  // The optimal rotation angle maximises sum (R a_i) . b_i over centred points:
  // atan2(sum a x b, sum a . b) (the planar case of Horn's / Umeyama's SVD solution).
  double cross = 0.0, dot = 0.0;
  for (size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector2d a = source[i] - source_mean;
    const Eigen::Vector2d b = target[i] - target_mean;
    cross += a.x() * b.y() - a.y() * b.x();
    dot += a.dot(b);
  }
  const double angle = source.size() < 2 ? 0.0 : std::atan2(cross, dot);
  const double c = std::cos(angle), s = std::sin(angle);
  const Eigen::Vector2d rotated_mean(c * source_mean.x() - s * source_mean.y(),
                                     s * source_mean.x() + c * source_mean.y());
  const Eigen::Vector2d t = target_mean - rotated_mean;
  return Pose2D(t.x(), t.y(), angle);
}

AteResult EvaluateAte(const Trajectory& estimate, const Trajectory& truth,
                      const AteOptions& options) {
  const Trajectory sorted = SortedByStamp(estimate);
  AteResult result;
  std::vector<Pose2D> estimated, reference;
  for (const StampedPose& row : truth) {
    const std::optional<Pose2D> pose = PoseAt(sorted, row.stamp, options.max_interpolation_gap);
    if (!pose) {
      ++result.missed;
      continue;
    }
    estimated.push_back(*pose);
    reference.push_back(row.pose);
  }
  result.used = static_cast<int>(estimated.size());
  if (estimated.empty()) return result;
  std::vector<Eigen::Vector2d> source, target;
  for (size_t i = 0; i < estimated.size(); ++i) {
    source.push_back(estimated[i].translation());
    target.push_back(reference[i].translation());
  }
  result.truth_from_estimate = AlignRigid2D(source, target);
  std::vector<double> translation, rotation;
  double squares = 0.0;
  for (size_t i = 0; i < estimated.size(); ++i) {
    const Pose2D aligned = result.truth_from_estimate * estimated[i];
    const double e = std::hypot(aligned.x - reference[i].x, aligned.y - reference[i].y);
    translation.push_back(e);
    squares += e * e;
    result.max_translation = std::max(result.max_translation, e);
    rotation.push_back(RadToDeg(std::abs(AngleDifference(aligned.theta, reference[i].theta))));
  }
  result.rmse = std::sqrt(squares / static_cast<double>(estimated.size()));
  result.translation = ComputeStatistics(translation);
  result.rotation = ComputeStatistics(rotation);
  return result;
}

}  // namespace mrslam::eval
