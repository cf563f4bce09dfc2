#include "common/sim/path_follower.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/check/check.h"

namespace mrslam::sim {
namespace {

// The projection is searched on the segments that start within this many look-ahead
// distances of the current progress point: far enough to follow the robot, too short to
// jump to a later pass of the path past the same place.
constexpr double kSearchWindowLookaheads = 2.0;
// A look-ahead point more than this far off the heading is turned to on the spot first.
constexpr double kTurnOnSpotAngle = 1.0;  // rad, ~57 deg
// Gain of the heading controller (turn on the spot), 1/s.
constexpr double kHeadingGain = 1.5;

double Clamp(double x, double limit) { return std::max(-limit, std::min(limit, x)); }

}  // namespace

PathFollower::PathFollower(std::vector<Eigen::Vector2d> path, std::optional<double> goal_theta,
                           const RobotOptions& options)
    : goal_theta_(goal_theta), options_(options) {
  // Drop repeated points: they make zero-length segments.
  for (const Eigen::Vector2d& p : path) {
    if (path_.empty() || (p - path_.back()).norm() > 1e-9) path_.push_back(p);
  }
  MRSLAM_CHECK_MSG(path_.size() >= 2, "a path needs two distinct points");
  arc_length_.push_back(0.0);
  for (size_t i = 1; i < path_.size(); ++i) {
    arc_length_.push_back(arc_length_.back() + (path_[i] - path_[i - 1]).norm());
  }
}

double PathFollower::remaining() const { return arc_length_.back() - progress_; }

void PathFollower::UpdateProgress(const Eigen::Vector2d& position) {
  const double window = kSearchWindowLookaheads * options_.lookahead();
  double best_distance = std::numeric_limits<double>::infinity();
  size_t best_segment = segment_;
  double best_progress = progress_;
  for (size_t i = segment_; i + 1 < path_.size(); ++i) {
    if (arc_length_[i] > progress_ + window) break;
    const Eigen::Vector2d a = path_[i], e = path_[i + 1] - path_[i];
    double u = std::clamp((position - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    double along = arc_length_[i] + u * e.norm();
    if (along < progress_) {  // never move backwards
      along = progress_;
      u = (along - arc_length_[i]) / e.norm();
    }
    const double distance = (a + u * e - position).norm();
    if (distance < best_distance) {
      best_distance = distance;
      best_segment = i;
      best_progress = along;
    }
  }
  segment_ = best_segment;
  progress_ = best_progress;
}

Eigen::Vector2d PathFollower::PointAhead(double distance) const {
  const double target = std::min(progress_ + distance, arc_length_.back());
  size_t i = segment_;
  while (i + 2 < path_.size() && arc_length_[i + 1] < target) ++i;
  const double length = arc_length_[i + 1] - arc_length_[i];
  const double u = length > 0.0 ? (target - arc_length_[i]) / length : 1.0;
  return path_[i] + std::clamp(u, 0.0, 1.0) * (path_[i + 1] - path_[i]);
}

SpeedCommand PathFollower::Limit(SpeedCommand wanted, double dt) {
  wanted.v = std::clamp(wanted.v, 0.0, options_.max_speed());
  wanted.w = Clamp(wanted.w, options_.max_yaw_rate());
  SpeedCommand out;
  out.v = last_.v + Clamp(wanted.v - last_.v, options_.max_acceleration() * dt);
  out.w = last_.w + Clamp(wanted.w - last_.w, options_.max_yaw_acceleration() * dt);
  last_ = out;
  return out;
}

SpeedCommand PathFollower::Update(const Pose2D& world_from_robot, double dt) {
  const Eigen::Vector2d position = world_from_robot.translation();
  SpeedCommand wanted;
  if (phase_ == Phase::kFollowing) {
    UpdateProgress(position);
    const double to_end = (path_.back() - position).norm();
    if (segment_ + 2 >= path_.size() && to_end < options_.goal_tolerance()) {
      phase_ = goal_theta_ ? Phase::kTurning : Phase::kDone;
    } else {
      const Eigen::Vector2d target_in_robot =
          world_from_robot.inverse() * PointAhead(options_.lookahead());
      const double alpha = std::atan2(target_in_robot.y(), target_in_robot.x());
      if (std::abs(alpha) > kTurnOnSpotAngle) {
        wanted.w = kHeadingGain * alpha;
      } else {
        // Pure pursuit: the arc through the target point has curvature 2 y / d^2.
        const double d2 = std::max(target_in_robot.squaredNorm(), 1e-6);
        const double curvature = 2.0 * target_in_robot.y() / d2;
        double v =
            options_.max_speed() / (1.0 + options_.curvature_slowdown() * std::abs(curvature));
        // Brake in time for the end of the path: v^2 = 2 a s.
        v = std::min(v,
                     std::sqrt(2.0 * options_.max_acceleration() * std::max(remaining(), to_end)));
        if (std::abs(v * curvature) > options_.max_yaw_rate()) {
          v = options_.max_yaw_rate() / std::abs(curvature);
        }
        wanted = {v, v * curvature};
      }
    }
  }
  if (phase_ == Phase::kTurning) {
    const double error = AngleDifference(*goal_theta_, world_from_robot.theta);
    if (std::abs(error) < options_.heading_tolerance()) {
      phase_ = Phase::kDone;
    } else {
      wanted.w = kHeadingGain * error;
    }
  }
  // Once done the wanted speeds are zero, and Limit reaches exactly zero (x + -x == 0)
  // within the deceleration limits: done() then holds.
  return Limit(wanted, dt);
}

}  // namespace mrslam::sim
