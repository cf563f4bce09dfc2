#include "common/slam/path_tree.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "common/geometry/pose_mean.h"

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

namespace {

std::vector<PathPose> ExtractPathFrom(const PathNode* leaf,
                                      const std::vector<StampedOffset>& trailing) {
  std::vector<const PathNode*> chain;
  for (const PathNode* node = leaf; node != nullptr; node = node->parent().get()) {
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
  if (leaf != nullptr) {
    for (const StampedOffset& offset : trailing) {
      path.push_back({offset.stamp, leaf->map_from_robot() * offset.parent_from_robot});
    }
  }
  return path;
}

struct WeightedNode {
  const PathNode* node;
  double weight;
};

// One entry per distinct node, its weights summed.
std::vector<WeightedNode> MergeSameNodes(std::vector<WeightedNode> nodes) {
  std::sort(nodes.begin(), nodes.end(), [](const WeightedNode& a, const WeightedNode& b) {
    return std::less<const PathNode*>()(a.node, b.node);
  });
  std::vector<WeightedNode> merged;
  for (const WeightedNode& n : nodes) {
    if (!merged.empty() && merged.back().node == n.node) {
      merged.back().weight += n.weight;
    } else {
      merged.push_back(n);
    }
  }
  return merged;
}

size_t OffsetCount(const PathNode& node) {
  return node.offsets_before() ? node.offsets_before()->size() : 0;
}

}  // namespace

std::vector<PathPose> ExtractPath(const PathNodePtr& leaf,
                                  const std::vector<StampedOffset>& trailing) {
  return ExtractPathFrom(leaf.get(), trailing);
}

std::vector<PathPose> MeanPath(const std::vector<PathNodePtr>& leaves,
                               const std::vector<double>& weights,
                               const std::vector<StampedOffset>& trailing) {
  if (leaves.empty() || leaves.size() != weights.size()) return {};
  size_t heaviest = 0;
  double total = 0.0;
  bool usable = true;
  for (size_t k = 0; k < leaves.size(); ++k) {
    usable = usable && leaves[k] != nullptr && std::isfinite(weights[k]) && weights[k] >= 0.0 &&
             leaves[k]->depth() == leaves.front()->depth();
    total += weights[k];
    if (std::isfinite(weights[k]) &&
        (!std::isfinite(weights[heaviest]) || weights[k] > weights[heaviest])) {
      heaviest = k;
    }
  }
  const auto heaviest_path = [&] { return ExtractPathFrom(leaves[heaviest].get(), trailing); };
  if (!usable || !(total > 0.0) || !std::isfinite(total)) return heaviest_path();

  // Levels of distinct nodes from the leaves up to where the paths meet (one node, which
  // carries the whole weight) or to their distinct roots.
  std::vector<std::vector<WeightedNode>> levels(1);
  for (size_t k = 0; k < leaves.size(); ++k) {
    levels[0].push_back({leaves[k].get(), weights[k] / total});
  }
  levels[0] = MergeSameNodes(std::move(levels[0]));
  while (levels.back().size() > 1 && levels.back().front().node->depth() > 0) {
    std::vector<WeightedNode> up;
    up.reserve(levels.back().size());
    for (const WeightedNode& n : levels.back()) up.push_back({n.node->parent().get(), n.weight});
    levels.push_back(MergeSameNodes(std::move(up)));
  }
  for (const std::vector<WeightedNode>& level : levels) {
    for (const WeightedNode& n : level) {
      if (OffsetCount(*n.node) != OffsetCount(*level.front().node)) return heaviest_path();
    }
  }

  std::vector<PathPose> path;
  if (levels.back().size() == 1) path = ExtractPathFrom(levels.back().front().node, {});
  for (size_t i = levels.size() - 1; i-- > 0;) {
    const std::vector<WeightedNode>& level = levels[i];
    const PathNode& first = *level.front().node;
    for (size_t j = 0; j < OffsetCount(first); ++j) {
      WeightedPoseMean mean;
      for (const WeightedNode& n : level) {
        mean.Add(
            n.node->parent()->map_from_robot() * (*n.node->offsets_before())[j].parent_from_robot,
            n.weight);
      }
      path.push_back({(*first.offsets_before())[j].stamp, mean.Mean()});
    }
    WeightedPoseMean mean;
    for (const WeightedNode& n : level) mean.Add(n.node->map_from_robot(), n.weight);
    path.push_back({first.stamp(), mean.Mean()});
  }
  for (const StampedOffset& offset : trailing) {
    WeightedPoseMean mean;
    for (const WeightedNode& n : levels.front()) {
      mean.Add(n.node->map_from_robot() * offset.parent_from_robot, n.weight);
    }
    path.push_back({offset.stamp, mean.Mean()});
  }
  return path;
}

}  // namespace mrslam::slam
