#include "common/slam/path_tree.h"

#include <algorithm>

namespace mrslam::slam {

PathNode::~PathNode() {
  // Unlink the chain while this node holds the last reference to its parent, so that the
  // default recursive destruction never goes deeper than one level.
  std::shared_ptr<const PathNode> next = std::move(parent_);
  while (next && next.use_count() == 1) {
    // const_cast is safe: we hold the only reference and are about to destroy it.
    std::shared_ptr<const PathNode> grand = std::move(const_cast<PathNode&>(*next).parent_);
    next = std::move(grand);
  }
}

const PathNode* CommonAncestor(std::vector<const PathNode*> leaves) {
  if (leaves.empty()) return nullptr;
  for (;;) {
    uint32_t deepest = 0;
    bool all_same = true;
    for (const PathNode* node : leaves) {
      if (node == nullptr) return nullptr;
      deepest = std::max(deepest, node->depth());
      all_same = all_same && node == leaves.front();
    }
    if (all_same) return leaves.front();
    if (deepest == 0) return nullptr;  // distinct roots
    for (const PathNode*& node : leaves) {
      if (node->depth() == deepest) node = node->parent().get();
    }
  }
}

std::vector<PathPose> ExtractPath(const PathNodePtr& leaf,
                                  const std::vector<StampedOffset>& trailing) {
  std::vector<const PathNode*> chain;
  for (const PathNode* node = leaf.get(); node != nullptr; node = node->parent().get()) {
    chain.push_back(node);
  }
  std::reverse(chain.begin(), chain.end());
  std::vector<PathPose> path;
  for (size_t i = 0; i < chain.size(); ++i) {
    if (i > 0 && chain[i]->offsets_before()) {
      const Pose2D& base = chain[i - 1]->map_from_robot();
      for (const StampedOffset& offset : *chain[i]->offsets_before()) {
        path.push_back({offset.stamp, base * offset.parent_from_robot});
      }
    }
    if (i > 0) path.push_back({chain[i]->stamp(), chain[i]->map_from_robot()});
  }
  if (leaf) {
    for (const StampedOffset& offset : trailing) {
      path.push_back({offset.stamp, leaf->map_from_robot() * offset.parent_from_robot});
    }
  }
  return path;
}

}  // namespace mrslam::slam
