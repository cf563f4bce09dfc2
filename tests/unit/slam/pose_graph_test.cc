#include "common/slam/pose_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/geometry/angle.h"

namespace mrslam::slam {
namespace {

// A square of side 4 m, one pose per metre, driven counter-clockwise back to the start.
std::vector<Pose2D> SquareTruth() {
  std::vector<Pose2D> poses;
  for (int side = 0; side < 4; ++side) {
    const double heading = side * kPi / 2.0;
    const Pose2D corner = side == 0   ? Pose2D(0, 0, 0)
                          : side == 1 ? Pose2D(4, 0, 0)
                          : side == 2 ? Pose2D(4, 4, 0)
                                      : Pose2D(0, 4, 0);
    for (int k = 0; k < 4; ++k) {
      poses.push_back(Pose2D(corner.x + k * std::cos(heading), corner.y + k * std::sin(heading),
                             WrapAngle(heading)));
    }
  }
  return poses;
}

PoseGraphEdge Edge(int from, int to, const Pose2D& from_to, double sigma_xy, double sigma_theta,
                   bool robust = false) {
  PoseGraphEdge edge;
  edge.from = from;
  edge.to = to;
  edge.from_to = from_to;
  edge.information = Eigen::Vector3d(1 / (sigma_xy * sigma_xy), 1 / (sigma_xy * sigma_xy),
                                     1 / (sigma_theta * sigma_theta))
                         .asDiagonal();
  edge.robust = robust;
  return edge;
}

double PositionError(const PoseGraph& graph, const std::vector<Pose2D>& truth) {
  double worst = 0.0;
  for (int i = 0; i < graph.num_poses(); ++i) {
    worst = std::max(worst, (graph.pose(i).translation() - truth[i].translation()).norm());
  }
  return worst;
}

TEST(PoseGraphTest, TheErrorOfAnExactMeasurementIsZero) {
  const Pose2D a(1, 2, 0.3), b(-0.5, 4, 2.9);
  EXPECT_LT(RelativePoseError(a, b, RelativePose(a, b)).norm(), 1e-12);
  const Eigen::Vector3d e = RelativePoseError(a, b, RelativePose(a, b) * Pose2D(0, 0, 0.1));
  EXPECT_NEAR(e.z(), -0.1, 1e-12);
}

TEST(PoseGraphTest, ComposingCarriesTheFirstHeadingErrorIntoTheSecondsPosition) {
  // 1 m ahead after a pose whose heading is uncertain: the end's y error grows with it.
  Eigen::Matrix3d heading = Eigen::Matrix3d::Zero();
  heading(2, 2) = 0.01;
  const Eigen::Matrix3d composed =
      ComposedCovariance(Pose2D(0, 0, 0), heading, Pose2D(1, 0, 0), Eigen::Matrix3d::Zero());
  EXPECT_NEAR(composed(1, 1), 0.01, 1e-12);
  EXPECT_NEAR(composed(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(composed(1, 2), 0.01, 1e-12);
  // The second motion's own covariance, turned into the first frame (here by 90 deg).
  Eigen::Matrix3d along = Eigen::Matrix3d::Zero();
  along(0, 0) = 0.04;
  const Eigen::Matrix3d turned =
      ComposedCovariance(Pose2D(0, 0, kPi / 2), Eigen::Matrix3d::Zero(), Pose2D(1, 0, 0), along);
  EXPECT_NEAR(turned(1, 1), 0.04, 1e-12);
  EXPECT_NEAR(turned(0, 0), 0.0, 1e-12);
}

TEST(PoseGraphTest, ComposedCovarianceIsTheFirstOrderPropagationAtAnyPoses) {
  // Against numerical Jacobians of a * b, at poses with every term of them non-zero.
  const Pose2D a(0.7, -1.2, 0.9), b(1.3, 0.4, -0.5);
  auto compose = [](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
    const Pose2D c = Pose2D(x.x(), x.y(), x.z()) * Pose2D(y.x(), y.y(), y.z());
    return Eigen::Vector3d(c.x, c.y, c.theta);
  };
  Eigen::Matrix3d ja, jb;
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(k);
    ja.col(k) =
        (compose(a.vector() + step, b.vector()) - compose(a.vector() - step, b.vector())) / (2 * h);
    jb.col(k) =
        (compose(a.vector(), b.vector() + step) - compose(a.vector(), b.vector() - step)) / (2 * h);
  }
  Eigen::Matrix3d cov_a, cov_b;
  cov_a << 0.04, 0.01, 0.002, 0.01, 0.09, -0.003, 0.002, -0.003, 0.01;
  cov_b << 0.02, -0.005, 0.001, -0.005, 0.01, 0.0, 0.001, 0.0, 0.005;
  const Eigen::Matrix3d expected = ja * cov_a * ja.transpose() + jb * cov_b * jb.transpose();
  EXPECT_LT((ComposedCovariance(a, cov_a, b, cov_b) - expected).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(PoseGraphTest, ALoopEdgeTakesTheDriftOutOfTheOdometryChain) {
  const std::vector<Pose2D> truth = SquareTruth();
  PoseGraph graph;
  // The odometry turns 2 degrees too few at each step; the initial guess is its chain.
  Pose2D chained = truth[0];
  graph.AddPose(chained);
  for (size_t i = 1; i < truth.size(); ++i) {
    const Pose2D step = RelativePose(truth[i - 1], truth[i]) * Pose2D(0, 0, DegToRad(-2));
    chained = chained * step;
    graph.AddPose(chained);
    graph.AddEdge(Edge(static_cast<int>(i - 1), static_cast<int>(i), step, 0.05, DegToRad(2)));
  }
  const int last = graph.num_poses() - 1;
  // The last pose seen again from the first, exactly.
  graph.AddEdge(Edge(0, last, RelativePose(truth[0], truth[last]), 0.01, DegToRad(0.2)));
  const double before = PositionError(graph, truth);
  EXPECT_GT(before, 1.0);
  EXPECT_GT(graph.Optimize(20, 9.0), 0);
  EXPECT_LT(PositionError(graph, truth), 0.4 * before);
  EXPECT_LT((graph.pose(last).translation() - truth[last].translation()).norm(), 0.05);
  // The first pose holds the graph where it was.
  EXPECT_NEAR(graph.pose(0).x, 0.0, 1e-9);
  EXPECT_NEAR(graph.pose(0).theta, 0.0, 1e-9);
}

TEST(PoseGraphTest, AWrongRobustEdgePullsLittleAndStaysFarFromTheSolution) {
  const std::vector<Pose2D> truth = SquareTruth();
  PoseGraph graph;
  for (const Pose2D& p : truth) graph.AddPose(p);
  for (size_t i = 1; i < truth.size(); ++i) {
    graph.AddEdge(Edge(static_cast<int>(i - 1), static_cast<int>(i),
                       RelativePose(truth[i - 1], truth[i]), 0.02, DegToRad(0.5)));
  }
  // Pose 10 said to be 1.5 m from where it is, as confidently as a good match.
  const Pose2D wrong = RelativePose(truth[2], truth[10]) * Pose2D(1.5, 0, 0);
  PoseGraph robust = graph, plain = graph;
  robust.AddEdge(Edge(2, 10, wrong, 0.02, DegToRad(0.5), /*robust=*/true));
  plain.AddEdge(Edge(2, 10, wrong, 0.02, DegToRad(0.5), /*robust=*/false));
  robust.Optimize(20, 9.0);
  plain.Optimize(20, 9.0);
  EXPECT_LT(PositionError(robust, truth), 0.5 * PositionError(plain, truth));
  EXPECT_GT(robust.EdgeChi2(static_cast<int>(robust.edges().size()) - 1), 25.0);
}

}  // namespace
}  // namespace mrslam::slam
