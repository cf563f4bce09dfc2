#include "common/slam/pose_graph.h"

#include <Eigen/Sparse>
#include <cmath>

#include "common/check/check.h"
#include "common/geometry/angle.h"

namespace mrslam::slam {
namespace {

Eigen::Matrix2d Rotation(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

}  // namespace

Eigen::Matrix3d ComposedCovariance(const Pose2D& a, const Eigen::Matrix3d& cov_a, const Pose2D& b,
                                   const Eigen::Matrix3d& cov_b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  Eigen::Matrix3d ja = Eigen::Matrix3d::Identity();
  ja(0, 2) = -s * b.x - c * b.y;
  ja(1, 2) = c * b.x - s * b.y;
  Eigen::Matrix3d jb = Eigen::Matrix3d::Identity();
  jb.topLeftCorner<2, 2>() = Rotation(a.theta);
  return ja * cov_a * ja.transpose() + jb * cov_b * jb.transpose();
}

Eigen::Vector3d RelativePoseError(const Pose2D& from, const Pose2D& to, const Pose2D& from_to) {
  const Pose2D e = from_to.inverse() * (from.inverse() * to);
  return {e.x, e.y, WrapAngle(e.theta)};
}

int PoseGraph::AddPose(const Pose2D& initial) {
  poses_.push_back(initial);
  return num_poses() - 1;
}

void PoseGraph::AddEdge(const PoseGraphEdge& edge) {
  MRSLAM_CHECK(edge.from >= 0 && edge.from < num_poses() && edge.to >= 0 && edge.to < num_poses() &&
               edge.from != edge.to);
  edges_.push_back(edge);
}

double PoseGraph::EdgeChi2(int i) const {
  const PoseGraphEdge& edge = edges_[i];
  const Eigen::Vector3d e = RelativePoseError(poses_[edge.from], poses_[edge.to], edge.from_to);
  return e.dot(edge.information * e);
}

int PoseGraph::Optimize(int iterations, double cauchy_scale) {
  MRSLAM_CHECK(cauchy_scale > 0.0);
  const int n = num_poses();
  if (n < 2 || edges_.empty()) return 0;
  int steps = 0;
  std::vector<Eigen::Triplet<double>> triplets;
  for (; steps < iterations; ++steps) {
    triplets.clear();
    triplets.reserve(edges_.size() * 36 + 3);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(3 * n);
    for (const PoseGraphEdge& edge : edges_) {
      const Pose2D& a = poses_[edge.from];
      const Pose2D& c = poses_[edge.to];
      const Eigen::Vector3d e = RelativePoseError(a, c, edge.from_to);
      // e_xy = Rz^T (Ra^T (tc - ta) - tz), e_theta = theta_c - theta_a - theta_z.
      const Eigen::Matrix2d rz_t = Rotation(edge.from_to.theta).transpose();
      const Eigen::Matrix2d ra_t = Rotation(a.theta).transpose();
      Eigen::Matrix2d dra_t;  // d Ra^T / d theta_a
      dra_t << -std::sin(a.theta), std::cos(a.theta), -std::cos(a.theta), -std::sin(a.theta);
      const Eigen::Vector2d dt = c.translation() - a.translation();
      Eigen::Matrix3d ja = Eigen::Matrix3d::Zero(), jc = Eigen::Matrix3d::Zero();
      ja.block<2, 2>(0, 0) = -rz_t * ra_t;
      ja.block<2, 1>(0, 2) = rz_t * dra_t * dt;
      ja(2, 2) = -1.0;
      jc.block<2, 2>(0, 0) = rz_t * ra_t;
      jc(2, 2) = 1.0;
      double weight = 1.0;
      if (edge.robust) weight = 1.0 / (1.0 + e.dot(edge.information * e) / cauchy_scale);
      const Eigen::Matrix3d info = weight * edge.information;
      const int ia = 3 * edge.from, ic = 3 * edge.to;
      const Eigen::Matrix3d haa = ja.transpose() * info * ja;
      const Eigen::Matrix3d hac = ja.transpose() * info * jc;
      const Eigen::Matrix3d hcc = jc.transpose() * info * jc;
      for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) {
          triplets.emplace_back(ia + r, ia + k, haa(r, k));
          triplets.emplace_back(ia + r, ic + k, hac(r, k));
          triplets.emplace_back(ic + r, ia + k, hac(k, r));
          triplets.emplace_back(ic + r, ic + k, hcc(r, k));
        }
      }
      b.segment<3>(ia) += ja.transpose() * info * e;
      b.segment<3>(ic) += jc.transpose() * info * e;
    }
    // The first pose is held where it is: a large prior on it fixes the gauge.
    for (int r = 0; r < 3; ++r) triplets.emplace_back(r, r, 1e12);
    Eigen::SparseMatrix<double> h(3 * n, 3 * n);
    h.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(h);
    if (solver.info() != Eigen::Success) break;
    const Eigen::VectorXd dx = solver.solve(-b);
    if (solver.info() != Eigen::Success || !dx.allFinite()) break;
    for (int i = 0; i < n; ++i) {
      poses_[i].x += dx(3 * i);
      poses_[i].y += dx(3 * i + 1);
      poses_[i].theta = WrapAngle(poses_[i].theta + dx(3 * i + 2));
    }
    if (dx.lpNorm<Eigen::Infinity>() < 1e-6) {
      ++steps;
      break;
    }
  }
  return steps;
}

}  // namespace mrslam::slam
