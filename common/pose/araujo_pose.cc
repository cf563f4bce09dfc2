#include "common/pose/araujo_pose.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "common/geometry/angle.h"

namespace mrslam {

int RealQuarticRoots(double c3, double c2, double c1, double c0, double roots[4],
                     double imaginary_tolerance) {
  Eigen::Matrix4d companion = Eigen::Matrix4d::Zero();
  companion(1, 0) = companion(2, 1) = companion(3, 2) = 1.0;
  companion(0, 3) = -c0;
  companion(1, 3) = -c1;
  companion(2, 3) = -c2;
  companion(3, 3) = -c3;
  const Eigen::EigenSolver<Eigen::Matrix4d> solver(companion, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) return 0;
  const Eigen::Vector4cd values = solver.eigenvalues();
  double scale = 1.0;
  for (int k = 0; k < 4; ++k) scale = std::max(scale, std::abs(values[k]));
  int count = 0;
  for (int k = 0; k < 4; ++k) {
    if (std::abs(values[k].imag()) <= imaginary_tolerance * scale) {
      roots[count++] = values[k].real();
    }
  }
  return count;
}

std::optional<Pose2D> EstimatePoseAraujo(const LinePair* pairs, size_t n, const PosePrior* prior,
                                         bool prefer_reference_heading) {
  if (n == 0) return std::nullopt;
  const double reference = prior ? prior->map_from_robot.theta : AxialHeading(pairs, n);

  // M = sum N_i (N_i = n_m n_m^T) and t0 = M^-1 sum rho_m n_m, T = -M^-1 sum rho_d N_i K_i,
  // with R(h) n_d = K_i q, K_i = [[n_dx, -n_dy], [n_dy, n_dx]]: t = t0 + T q.
  Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
  Eigen::Vector2d sum_a = Eigen::Vector2d::Zero();
  Eigen::Matrix2d sum_nk = Eigen::Matrix2d::Zero();
  constexpr size_t kMaxStack = 64;
  LinePair stack_pairs[kMaxStack];
  std::vector<LinePair> heap_pairs;
  LinePair* aligned = stack_pairs;
  if (n > kMaxStack) {
    heap_pairs.resize(n);
    aligned = heap_pairs.data();
  }
  AlignLinePairs(pairs, n, reference, aligned);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d nm = aligned[i].map.normal();
    const Eigen::Vector2d nd = aligned[i].detected.normal();
    const Eigen::Matrix2d ni = nm * nm.transpose();
    const Eigen::Matrix2d ki = (Eigen::Matrix2d() << nd.x(), -nd.y(), nd.y(), nd.x()).finished();
    m += ni;
    sum_a += aligned[i].map.rho * nm;
    sum_nk += aligned[i].detected.rho * ni * ki;
  }
  constexpr double kMinDeterminant = 1e-6;  // of M (sum of unit normal outer products)
  if (m.determinant() < kMinDeterminant) return std::nullopt;
  const Eigen::Matrix2d m_inv = m.inverse();
  const Eigen::Vector2d t0 = m_inv * sum_a;
  const Eigen::Matrix2d t_q = -m_inv * sum_nk;

  // e_i = b_i - F_i q with b_i = rho_m n_m - N_i t0, F_i = rho_d K_i + N_i T.
  // J(q) = q^T Q q - 2 g^T q + const.
  Eigen::Matrix2d q_mat = Eigen::Matrix2d::Zero();
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d nm = aligned[i].map.normal();
    const Eigen::Vector2d nd = aligned[i].detected.normal();
    const Eigen::Matrix2d ni = nm * nm.transpose();
    const Eigen::Matrix2d ki = (Eigen::Matrix2d() << nd.x(), -nd.y(), nd.y(), nd.x()).finished();
    const Eigen::Vector2d bi = aligned[i].map.rho * nm - ni * t0;
    const Eigen::Matrix2d fi = aligned[i].detected.rho * ki + ni * t_q;
    q_mat += fi.transpose() * fi;
    g += fi.transpose() * bi;
  }

  // Q = V diag(mu1, mu2) V^T, g~ = V^T g. |(Q - lambda I)^-1 g| = 1 is
  // (mu1 - l)^2 (mu2 - l)^2 - g1^2 (mu2 - l)^2 - g2^2 (mu1 - l)^2 = 0.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(q_mat);
  const double mu1 = eig.eigenvalues()(0), mu2 = eig.eigenvalues()(1);
  const Eigen::Vector2d gt = eig.eigenvectors().transpose() * g;
  const double p1 = gt(0) * gt(0), p2 = gt(1) * gt(1);
  const double sum = mu1 + mu2, prod = mu1 * mu2;
  const double c3 = -2.0 * sum;
  const double c2 = sum * sum + 2.0 * prod - p1 - p2;
  const double c1 = -2.0 * prod * sum + 2.0 * p1 * mu2 + 2.0 * p2 * mu1;
  const double c0 = prod * prod - p1 * mu2 * mu2 - p2 * mu1 * mu1;
  // A double root (the hard case below) comes out of the companion matrix as a pair with
  // an imaginary part of order sqrt(machine epsilon): keep those; every candidate is
  // judged by the index anyway, so an extra one can only cost time.
  constexpr double kImaginaryTolerance = 1e-5;
  double roots[4];
  const int count = RealQuarticRoots(c3, c2, c1, c0, roots, kImaginaryTolerance);

  // The index does not see a line's representation: with two lines, the heading turned
  // by pi (every detected line flipped) fits exactly as well. The pairs were aligned to
  // `reference`, so a heading within pi/2 of it wins over any other; then the index.
  const Eigen::Vector2d q_reference(std::cos(reference), std::sin(reference));
  double best_cost = std::numeric_limits<double>::infinity();
  bool best_consistent = false;
  Eigen::Vector2d best_q = Eigen::Vector2d::Zero();
  auto consider = [&](const Eigen::Vector2d& q_in) {
    const double norm = q_in.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return;
    const Eigen::Vector2d q = q_in / norm;  // on the circle up to the root's rounding
    const double cost = q.dot(q_mat * q) - 2.0 * g.dot(q);
    const bool consistent = !prefer_reference_heading || q.dot(q_reference) >= 0.0;
    if ((consistent && !best_consistent) || (consistent == best_consistent && cost < best_cost)) {
      best_consistent = consistent;
      best_cost = cost;
      best_q = q;
    }
  };
  // A root this close to an eigenvalue is taken for it (a double root is only known to
  // about sqrt(machine epsilon)).
  const double singular = 1e-6 * std::max(1.0, std::abs(mu2));
  const Eigen::Vector2d v1 = eig.eigenvectors().col(0), v2 = eig.eigenvectors().col(1);
  for (int k = 0; k < count; ++k) {
    const double d1 = mu1 - roots[k], d2 = mu2 - roots[k];
    const bool hard1 = std::abs(d1) < singular, hard2 = std::abs(d2) < singular;
    if (std::abs(d1) > 0.0 && std::abs(d2) > 0.0) consider(v1 * (gt(0) / d1) + v2 * (gt(1) / d2));
    if (!hard1 && !hard2) continue;
    // The "hard case": lambda is an eigenvalue of Q (g has no component along that
    // eigenvector, as with noiseless lines and a singular Q); the free component along
    // it is whatever puts q on the circle, with either sign.
    if (hard1 && hard2) {
      consider(v1);
      consider(-v1);
      consider(v2);
      consider(-v2);
      continue;
    }
    const Eigen::Vector2d fixed = hard1 ? v2 * (gt(1) / d2) : v1 * (gt(0) / d1);
    const Eigen::Vector2d free = hard1 ? v1 : v2;
    const double alpha = std::sqrt(std::max(0.0, 1.0 - fixed.squaredNorm()));
    consider(fixed + alpha * free);
    consider(fixed - alpha * free);
  }
  if (!std::isfinite(best_cost)) return std::nullopt;
  // Polish on the circle: Newton steps on J(h), q = (cos h, sin h), since the root (a
  // double one in the hard case) carries only part of the digits.
  double h = std::atan2(best_q.y(), best_q.x());
  for (int iteration = 0; iteration < 3; ++iteration) {
    const Eigen::Vector2d q(std::cos(h), std::sin(h)), dq(-q.y(), q.x());
    const Eigen::Vector2d gradient = q_mat * q - g;
    const double first = 2.0 * gradient.dot(dq);
    const double second = 2.0 * dq.dot(q_mat * dq) - 2.0 * gradient.dot(q);
    if (!(second > 0.0)) break;  // not at a minimum: keep the root's answer
    h -= first / second;
  }
  best_q = {std::cos(h), std::sin(h)};
  const Eigen::Vector2d t = t0 + t_q * best_q;
  return Pose2D(t.x(), t.y(), std::atan2(best_q.y(), best_q.x()));
}

}  // namespace mrslam
