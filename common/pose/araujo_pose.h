#ifndef MRSLAM_COMMON_POSE_ARAUJO_POSE_H_
#define MRSLAM_COMMON_POSE_ARAUJO_POSE_H_

// The baseline of PAPER.md 2: pose from line pairs by minimising a Cartesian projection
// index, after Araujo & Aldon 2002 ("Optimal mobile robot pose estimation using
// geometrical maps"), which the article compares LS against (its Table 1).
//
// Our reading (the article only outlines it): each line is represented by its Cartesian
// projection, the foot of the perpendicular from the origin, rho n. At the true pose
// (t, R(h)) a detected line maps onto its map line: n_m = R n_d and rho_m = rho_d +
// t . n_m, so the vector residual
//   e_i = rho_m n_m - rho_d R n_d - n_m n_m^T t
// vanishes. It is linear in (cos h, sin h, t): eliminating t leaves a quadratic form in
// q = (cos h, sin h) to minimise on |q| = 1. The Lagrange condition (Q - lambda I) q = g,
// |q| = 1 is a 4th-order polynomial in lambda with up to four real roots; each real root
// gives a stationary point and the one with the lowest index is kept (the others are
// maxima or saddles on the circle).

#include <cstddef>
#include <optional>
#include <vector>

#include "common/geometry/pose2d.h"
#include "common/pose/pose_from_lines.h"

namespace mrslam {

// map_from_robot, or nullopt when the lines do not fix the position (all parallel) or
// no root is real. Representations are aligned against the prior heading when given
// (only its heading is used), else as in EstimatePoseFromLines. The index cannot tell a
// heading from the one turned by pi when there are only two lines (both fit exactly);
// with `prefer_reference_heading` the root within pi/2 of the aligned heading wins,
// without it the lowest index alone decides (the plain method, which then picks the
// mirror solution about half the time).
std::optional<Pose2D> EstimatePoseAraujo(const LinePair* pairs, size_t n, const PosePrior* prior,
                                         bool prefer_reference_heading = true);

inline std::optional<Pose2D> EstimatePoseAraujo(const std::vector<LinePair>& pairs,
                                                const std::optional<PosePrior>& prior,
                                                bool prefer_reference_heading = true) {
  return EstimatePoseAraujo(pairs.data(), pairs.size(), prior ? &*prior : nullptr,
                            prefer_reference_heading);
}

// Real roots of x^4 + c3 x^3 + c2 x^2 + c1 x + c0: the real parts of the companion
// matrix's eigenvalues whose imaginary part is within `imaginary_tolerance` times the
// largest root's modulus. Writes up to 4 roots; returns how many.
int RealQuarticRoots(double c3, double c2, double c1, double c0, double roots[4],
                     double imaginary_tolerance = 1e-7);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_POSE_ARAUJO_POSE_H_
