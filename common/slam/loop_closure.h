#ifndef MRSLAM_COMMON_SLAM_LOOP_CLOSURE_H_
#define MRSLAM_COMMON_SLAM_LOOP_CLOSURE_H_

// Loop closure over the filter's whole path (not in the article): the beams of keyframes
// along the path are matched against those of keyframes the robot passed near before, and
// the path is bent to agree with the matches by a pose graph (common/slam/pose_graph.h),
// the way Cartographer's global SLAM and graph-based back ends close loops.
//
// Why, next to the particles: a particle filter closes a loop only if it still holds a
// particle whose map agrees with where the robot comes back, and only through the walls
// its gate lets in. Coming back to a corridor 0.45 m and 2 degrees off, the line gate
// refuses the old wall and the wall is mapped a second time (intel, docs/results/
// eval-suite.md). The beams of two passes through the same corridor, matched from the
// filter's guess with a wide prior, find that offset; the graph then spreads it over the
// path between the passes, where the filter's relative motion is good to about a
// centimetre per step. The live pose and the map stay the filter's. Pure: no I/O.

#include <vector>

#include "common/pose/scan_match_options.pb.h"
#include "common/pose/scan_matcher.h"
#include "common/slam/fastslam_options.pb.h"
#include "common/slam/path_tree.h"
#include "common/time/time.h"

namespace mrslam::slam {

// A fused scan's beams, kept for loop closure; `stamp` is its path row's.
// `motion_covariance`: of the filter's motion prior from the keyframe before (the scan
// matches' where they held, the odometry's where they could not: along a corridor), in
// that keyframe's frame. The graph bends the path where this says it is least sure.
struct LoopKeyframe {
  Time stamp;
  ScanPoints points;
  Eigen::Matrix3d motion_covariance = Eigen::Matrix3d::Zero();
};

struct LoopClosureStats {
  int keyframes = 0;  // on the path
  int tried = 0;      // matches tried against an earlier pass
  int matched = 0;    // of those, well-constrained matches made edges
  int kept = 0;       // of those, consistent with the rest after optimisation
  int iterations = 0;
};

// `path` with each row moved by the correction of the keyframe at or before it (the
// first keyframe's for rows before it). Rows without keyframes, or no loop found: `path`
// as it is. `match` is the scan matcher's options (the loop match widens its search).
std::vector<PathPose> CloseLoops(const std::vector<PathPose>& path,
                                 const std::vector<LoopKeyframe>& keyframes,
                                 const LoopClosureOptions& options, const ScanMatchOptions& match,
                                 LoopClosureStats* stats = nullptr);

}  // namespace mrslam::slam

#endif  // MRSLAM_COMMON_SLAM_LOOP_CLOSURE_H_
