#ifndef MRSLAM_COMMON_SLAM_PATH_TREE_H_
#define MRSLAM_COMMON_SLAM_PATH_TREE_H_

// Particle paths as a tree of immutable nodes with parent pointers: resampling copies a
// pointer, so particles that share an ancestor share its whole past, and the best
// particle's complete trajectory is one walk up the tree at the end of a run. Memory is
// the number of distinct nodes still reachable (the shared trunk plus the branches of the
// live particles), not M times the path length.
//
// Scans between two filter updates do not get nodes of their own: the motion between
// updates is preintegrated once for all particles (it is the same for all of them), so
// those poses are stored once, as a shared list of offsets from the node's parent pose.

#include <cstdint>
#include <memory>
#include <vector>

#include "common/geometry/pose2d.h"
#include "common/time/time.h"

namespace mrslam::slam {

struct StampedOffset {
  Time stamp;
  Pose2D parent_from_robot;  // pose at `stamp` relative to the parent node's pose
};
using SharedOffsets = std::shared_ptr<const std::vector<StampedOffset>>;

class PathNode {
 public:
  PathNode(Time stamp, const Pose2D& map_from_robot, std::shared_ptr<const PathNode> parent,
           SharedOffsets offsets_before = nullptr)
      : stamp_(stamp),
        map_from_robot_(map_from_robot),
        parent_(std::move(parent)),
        offsets_before_(std::move(offsets_before)),
        depth_(parent_ ? parent_->depth_ + 1 : 0) {}
  // Iterative: a long unshared chain is released without deep recursion.
  ~PathNode();

  PathNode(const PathNode&) = delete;
  PathNode& operator=(const PathNode&) = delete;

  Time stamp() const { return stamp_; }
  const Pose2D& map_from_robot() const { return map_from_robot_; }
  const std::shared_ptr<const PathNode>& parent() const { return parent_; }
  // Poses between the parent and this node, relative to the parent's pose (may be null).
  const SharedOffsets& offsets_before() const { return offsets_before_; }
  // Nodes above this one (the root: 0).
  uint32_t depth() const { return depth_; }

 private:
  Time stamp_;
  Pose2D map_from_robot_;
  std::shared_ptr<const PathNode> parent_;
  SharedOffsets offsets_before_;
  uint32_t depth_;
};

using PathNodePtr = std::shared_ptr<const PathNode>;

struct PathPose {
  Time stamp;
  Pose2D map_from_robot;
};

// The deepest node that every one of `leaves` descends from (a leaf counts as its own
// descendant): where the particles' paths meet. Null when `leaves` is empty or holds a null
// or they lie in different trees. Walks up from the deepest, so it costs the number of
// particles times the depth below the meeting point, not the paths' lengths.
const PathNode* CommonAncestor(std::vector<const PathNode*> leaves);

// The whole path ending at `leaf`, oldest first, the in-between offsets expanded, then
// `trailing` (poses after the leaf, relative to the leaf's pose). The root (the node
// without parent) is the start pose, not a row: it is not listed itself.
std::vector<PathPose> ExtractPath(const PathNodePtr& leaf,
                                  const std::vector<StampedOffset>& trailing = {});

// The weighted mean of the paths ending at `leaves`, row by row: positions averaged, headings
// by the mean of their unit vectors, `trailing` after each leaf as in ExtractPath. A filter's
// best particle's path is one sample of the paths its particles hold; this is their mean,
// the estimate of the whole path given all the data that a sample scatters about. Where the
// paths have met, it is their shared path exactly. Weights need not be normalised. The
// leaves must lie at one depth with as many offsets between the same levels (a filter's
// particles do: each fused update adds one node to every particle); otherwise, or without
// a positive finite total weight, it is the path of the heaviest leaf (of those with a
// finite weight; the first on a tie). Costs the rows plus the distinct nodes below the
// meeting point.
std::vector<PathPose> MeanPath(const std::vector<PathNodePtr>& leaves,
                               const std::vector<double>& weights,
                               const std::vector<StampedOffset>& trailing = {});

}  // namespace mrslam::slam

#endif  // MRSLAM_COMMON_SLAM_PATH_TREE_H_
