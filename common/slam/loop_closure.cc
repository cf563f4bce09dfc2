#include "common/slam/loop_closure.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>

#include "common/geometry/angle.h"
#include "common/pose/scan_submap.h"
#include "common/slam/pose_graph.h"

namespace mrslam::slam {
namespace {

Eigen::Matrix3d DiagonalCovariance(double sigma_xy, double sigma_theta) {
  return Eigen::Vector3d(sigma_xy * sigma_xy, sigma_xy * sigma_xy, sigma_theta * sigma_theta)
      .asDiagonal();
}

struct Node {
  int row = 0;  // in the path
  const LoopKeyframe* keyframe = nullptr;
  double travelled = 0.0;  // path length from the first node, m
  Eigen::Matrix3d motion_covariance = Eigen::Matrix3d::Zero();  // from the node before
};

}  // namespace

std::vector<PathPose> CloseLoops(const std::vector<PathPose>& path,
                                 const std::vector<LoopKeyframe>& keyframes,
                                 const LoopClosureOptions& options, const ScanMatchOptions& match,
                                 LoopClosureStats* stats) {
  LoopClosureStats local;
  LoopClosureStats& s = stats ? *stats : local;
  s = LoopClosureStats();
  // Keyframes to path rows, by stamp (both in time order).
  std::vector<Node> nodes;
  size_t row = 0;
  // The motion covariance of keyframes left out, carried on to the next one.
  Eigen::Matrix3d skipped = Eigen::Matrix3d::Zero();
  for (const LoopKeyframe& k : keyframes) {
    while (row < path.size() && path[row].stamp < k.stamp) ++row;
    if (row == path.size()) break;
    skipped += k.motion_covariance;
    if (path[row].stamp != k.stamp || k.points.points.empty()) continue;
    Node node{static_cast<int>(row), &k, 0.0, skipped};
    skipped.setZero();
    if (!nodes.empty()) {
      const Pose2D step =
          RelativePose(path[nodes.back().row].map_from_robot, path[row].map_from_robot);
      node.travelled = nodes.back().travelled + step.translation().norm();
    }
    nodes.push_back(node);
  }
  s.keyframes = static_cast<int>(nodes.size());
  if (nodes.size() < 3) return path;

  PoseGraph graph;
  for (const Node& n : nodes) graph.AddPose(path[n.row].map_from_robot);
  for (size_t i = 1; i < nodes.size(); ++i) {
    const Pose2D step = RelativePose(graph.pose(i - 1), graph.pose(i));
    const double d = step.translation().norm();
    PoseGraphEdge edge;
    edge.from = static_cast<int>(i - 1);
    edge.to = static_cast<int>(i);
    edge.from_to = step;
    const double sigma_xy = options.step_sigma_xy_m() + options.step_sigma_xy_per_m() * d;
    const double sigma_theta =
        DegToRad(options.step_sigma_theta_deg() + options.step_sigma_theta_deg_per_m() * d);
    edge.information =
        (nodes[i].motion_covariance + DiagonalCovariance(sigma_xy, sigma_theta)).inverse();
    graph.AddEdge(edge);
  }

  ScanMatchOptions loop_match = match;
  loop_match.set_max_correspondence_m(options.max_correspondence_m());
  loop_match.set_prior_outlier_chi2(0.0);
  loop_match.set_min_inlier_fraction(options.min_inlier_fraction());
  const Eigen::Matrix3d prior =
      DiagonalCovariance(options.prior_sigma_xy_m(), DegToRad(options.prior_sigma_theta_deg()));
  const double radius2 = options.search_radius_m() * options.search_radius_m();
  const double max_turn = DegToRad(options.search_heading_deg());
  const int half = options.reference_keyframes();
  // The keyframes by grid cell of the search radius: the candidates lie in the 3 x 3 cells
  // around a keyframe's, so that the search does not grow with the square of the path.
  const double cell = options.search_radius_m();
  auto cell_of = [cell](const Pose2D& p) {
    return std::make_pair(static_cast<int64_t>(std::floor(p.x / cell)),
                          static_cast<int64_t>(std::floor(p.y / cell)));
  };
  std::map<std::pair<int64_t, int64_t>, std::vector<int>> cells;
  for (int k = 0; k < graph.num_poses(); ++k) cells[cell_of(graph.pose(k))].push_back(k);
  for (size_t i = 0; i < nodes.size(); i += std::max(1, options.keyframe_stride())) {
    const Pose2D& pi = graph.pose(static_cast<int>(i));
    // The nearest keyframe min_travel_m of path back or more (the first of equals).
    int best = -1;
    double best_d2 = radius2;
    const auto [cx, cy] = cell_of(pi);
    for (int64_t x = cx - 1; x <= cx + 1; ++x) {
      for (int64_t y = cy - 1; y <= cy + 1; ++y) {
        const auto found = cells.find({x, y});
        if (found == cells.end()) continue;
        for (const int j : found->second) {
          if (j >= static_cast<int>(i)) break;  // ascending
          if (nodes[i].travelled - nodes[j].travelled < options.min_travel_m()) continue;
          const Pose2D& pj = graph.pose(j);
          const double d2 = (pi.translation() - pj.translation()).squaredNorm();
          if (d2 > best_d2 || (d2 == best_d2 && j > best) ||
              std::abs(AngleDifference(pi.theta, pj.theta)) > max_turn) {
            continue;
          }
          best = j;
          best_d2 = d2;
        }
      }
    }
    if (best < 0) continue;
    ++s.tried;
    const Pose2D& pj = graph.pose(best);
    ScanSubmap reference(options.max_correspondence_m());
    for (int m = std::max(0, best - half); m <= std::min<int>(nodes.size() - 1, best + half); ++m) {
      // Not across a jump of the path (a reset of the odometry): only keyframes near
      // `best` along it.
      if (m >= static_cast<int>(i) ||
          std::abs(nodes[m].travelled - nodes[best].travelled) > options.min_travel_m()) {
        continue;
      }
      reference.Add(nodes[m].keyframe->points, RelativePose(pj, graph.pose(m)));
    }
    const std::optional<ScanMatch> found = MatchToReference(
        reference, Pose2D(), nodes[i].keyframe->points, RelativePose(pj, pi), prior, loop_match);
    if (!found || found->rms_m > options.max_rms_m()) continue;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> position(
        found->covariance.topLeftCorner<2, 2>());
    const double ratio = options.max_match_sigma_ratio();
    if (position.eigenvalues().maxCoeff() >
            options.max_match_sigma_xy_m() * options.max_match_sigma_xy_m() ||
        position.eigenvalues().maxCoeff() > ratio * ratio * position.eigenvalues().minCoeff()) {
      continue;  // along a corridor: the beams cannot tell where on the old pass it is
    }
    PoseGraphEdge edge;
    edge.from = best;
    edge.to = static_cast<int>(i);
    edge.from_to = found->base_from_current;
    edge.information =
        (found->covariance +
         DiagonalCovariance(options.match_sigma_xy_m(), DegToRad(options.match_sigma_theta_deg())))
            .inverse();
    edge.robust = true;
    graph.AddEdge(edge);
    ++s.matched;
  }
  if (s.matched == 0) return path;

  // Optimise; drop the loop edges the optimised graph disagrees with, and again.
  PoseGraph solved = graph;
  s.iterations += solved.Optimize(options.iterations(), options.cauchy_chi2());
  s.kept = s.matched;
  for (int round = 0; round < 2; ++round) {
    PoseGraph next;
    for (int i = 0; i < graph.num_poses(); ++i) next.AddPose(graph.pose(i));
    int kept = 0;
    for (int e = 0; e < static_cast<int>(solved.edges().size()); ++e) {
      const PoseGraphEdge& edge = solved.edges()[e];
      if (edge.robust && solved.EdgeChi2(e) > options.outlier_chi2()) continue;
      if (edge.robust) ++kept;
      next.AddEdge(edge);
    }
    if (kept == s.kept) break;
    s.kept = kept;
    if (kept == 0) return path;
    solved = next;
    s.iterations += solved.Optimize(options.iterations(), options.cauchy_chi2());
  }

  std::vector<PathPose> out = path;
  size_t n = 0;
  for (size_t r = 0; r < out.size(); ++r) {
    while (n + 1 < nodes.size() && nodes[n + 1].row <= static_cast<int>(r)) ++n;
    const Pose2D& before = path[nodes[n].row].map_from_robot;
    out[r].map_from_robot =
        solved.pose(static_cast<int>(n)) * RelativePose(before, path[r].map_from_robot);
  }
  return out;
}

}  // namespace mrslam::slam
