#ifndef MRSLAM_COMMON_SIM_PATH_FOLLOWER_H_
#define MRSLAM_COMMON_SIM_PATH_FOLLOWER_H_

// Drives the simulated wheelchair along a polyline path by pure pursuit (Coulter 1992):
// steer on the arc through a point one look-ahead distance further along the path.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "common/geometry/pose2d.h"
#include "common/sim/scenario.pb.h"

namespace mrslam::sim {

// Body speeds: forward v (m/s) and yaw rate w (rad/s).
struct SpeedCommand {
  double v = 0.0;
  double w = 0.0;
};

// Thread-compatible.
class PathFollower {
 public:
  // `path` starts at the start position and needs at least two distinct points. With
  // `goal_theta` the follower turns on the spot at the end until it faces goal_theta.
  PathFollower(std::vector<Eigen::Vector2d> path, std::optional<double> goal_theta,
               const RobotOptions& options);

  // The command for the next `dt` seconds from the true pose, within the speed and
  // acceleration limits of the options. Progress along the path only moves forward, so a
  // path that comes back along itself (a U-turn) is followed in order.
  SpeedCommand Update(const Pose2D& world_from_robot, double dt);

  // True once the end (and goal heading) is reached and the wheelchair stands still.
  bool done() const { return phase_ == Phase::kDone && last_.v == 0.0 && last_.w == 0.0; }
  // Path length from the current progress point to the end, m.
  double remaining() const;

 private:
  enum class Phase { kFollowing, kTurning, kDone };
  void UpdateProgress(const Eigen::Vector2d& position);
  Eigen::Vector2d PointAhead(double distance) const;
  SpeedCommand Limit(SpeedCommand wanted, double dt);

  std::vector<Eigen::Vector2d> path_;
  std::vector<double> arc_length_;  // path length from the start to each point
  std::optional<double> goal_theta_;
  RobotOptions options_;
  size_t segment_ = 0;   // current segment [segment_, segment_ + 1]
  double progress_ = 0;  // arc length of the projection of the robot on the path
  Phase phase_ = Phase::kFollowing;
  SpeedCommand last_;
};

}  // namespace mrslam::sim

#endif  // MRSLAM_COMMON_SIM_PATH_FOLLOWER_H_
