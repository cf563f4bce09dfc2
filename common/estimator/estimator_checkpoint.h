#ifndef MRSLAM_COMMON_ESTIMATOR_ESTIMATOR_CHECKPOINT_H_
#define MRSLAM_COMMON_ESTIMATOR_ESTIMATOR_CHECKPOINT_H_

// What a restarted estimator needs to carry on in the same map frame (as AMCL saves its
// last pose for the next start): the last estimate, the integrated odometry pose that went
// with it, and the map version reached. The map itself comes back from the map server
// (mrslam/map, transient local). While the estimator was down the robot went on moving;
// the odometry's own integrated pose bridges that gap:
//   map_from_robot(now) = map_from_robot(saved) * odom_from_robot(saved)^-1 * odom_from_robot(now)
// Pure: text encoding and the bridge. The service writes the file (atomically).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "common/geometry/pose2d.h"
#include "common/status/status.h"
#include "common/time/time.h"

namespace mrslam {

struct EstimatorCheckpoint {
  Time stamp;
  Pose2D map_from_robot;
  std::optional<Pose2D> odom_from_robot;
  uint64_t map_version = 0;
};

std::string EncodeEstimatorCheckpoint(const EstimatorCheckpoint& checkpoint);
// Refuses text that does not parse, a missing stamp or pose, or values that are not finite.
Status DecodeEstimatorCheckpoint(std::string_view text, EstimatorCheckpoint* checkpoint);

// The pose to resume from, given the first odometry pose after the restart (or none: then
// the saved pose, unbridged).
Pose2D ResumePose(const EstimatorCheckpoint& checkpoint,
                  const std::optional<Pose2D>& odom_from_robot_now);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_ESTIMATOR_ESTIMATOR_CHECKPOINT_H_
