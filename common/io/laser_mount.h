#ifndef MRSLAM_COMMON_IO_LASER_MOUNT_H_
#define MRSLAM_COMMON_IO_LASER_MOUNT_H_

// Whether a log's laser mount is one. A ROBOTLASER1 line writes the laser's pose and the
// robot's pose, and the mount is read as robot_pose^-1 * laser_pose on every line. When a
// log writes the laser's pose from another estimate (a corrected, map-frame pose beside
// the raw odometry, or the two sampled at different times), that "mount" wanders by
// metres over the log and every scan is projected from the wrong place: intel.clf as
// ROBOTLASER1 lines with its corrected pose as laser_pose gives 7.4 m instead of 0.05 m.
// A laser bolted to a wheelchair does not move: a mount that does is replaced by one
// fixed mount, found from how the two poses move (below).

#include <optional>
#include <string>
#include <vector>

#include "common/geometry/pose2d.h"

namespace mrslam {

struct LaserMountCheck {
  Pose2D median;                // per component (the angle about the first line's)
  double spread_m = 0.0;        // 95th percentile distance of a line's mount from it
  double spread_rad = 0.0;      // and of its angle
  std::optional<Pose2D> fixed;  // the mount to use instead, when it is not steady
  std::string how;              // how `fixed` was found, in words
};

struct LaserMountOptions {
  double steady_m = 0.01;      // a steady mount stays within these of its median
  double steady_rad = 0.0087;  // 0.5 deg
  // The motions compared are over this many scans: the shorter, the less the laser
  // poses' frame drifts within one (on intel.clf as corrected laser poses, 1 scan finds
  // the mount to 6 cm and 0.3 deg, 10 scans to 9 cm and 1.4 deg).
  int window_scans = 1;
  double max_mount_m = 2.0;  // a mount further than this from the robot is no mount
};

// Checks the mounts `robot_from_laser` of scans whose odometry poses are `odom_from_robot`
// (parallel). When the mounts are not steady, `fixed` is the mount M that best explains
// the laser's motion by the robot's: over each window, laser motion = M^-1 (robot motion)
// M, whatever frame the laser poses were written in, as long as that frame drifts slowly
// (the hand-eye calibration of the two pose streams, in closed form, twice, the second
// time without the windows the first fit explains worst: the frame's jumps). When the
// motion cannot tell (no turns) or tells an impossible mount, the median mount if it is
// possible, else the robot's centre.
LaserMountCheck CheckLaserMount(const std::vector<Pose2D>& robot_from_laser,
                                const std::vector<Pose2D>& odom_from_robot,
                                const LaserMountOptions& options = LaserMountOptions());

}  // namespace mrslam

#endif  // MRSLAM_COMMON_IO_LASER_MOUNT_H_
