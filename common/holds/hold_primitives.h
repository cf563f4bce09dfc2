#ifndef MRSLAM_COMMON_HOLDS_HOLD_PRIMITIVES_H_
#define MRSLAM_COMMON_HOLDS_HOLD_PRIMITIVES_H_

// The primitive functions of Table 2 (PAPER.md 3), each written as the polynomial it
// extrapolates with:
//
//   u(t) = sum_k c_k tau^k,   tau = t - t_j in seconds, t_j the newest sample's stamp.
//
// Every primitive is linear in the samples and polynomial in t, so a hold computes the
// coefficients c_k once per new sample and a query is a Horner evaluation (fast enough
// to ask at every prediction step).
//
// Register convention: `tau[l] = t_{j-l} - t_j` (so tau[0] = 0 and tau decreases with l)
// and column l of `values` is u_{j-l}. `degree` m = number of samples - 1; the
// coefficients are written to columns 0..m of `coeffs` (which must have at least m + 1
// columns and as many rows as `values`); the other columns are set to zero.
//
// The readings chosen where the article is ambiguous:
// - Lagrange, order m: the interpolating polynomial through the m + 1 samples, computed by
//   Newton divided differences. Exact for polynomials of degree <= m (any stamps).
// - Taylor, order m: u(t) = sum_l tau^l / l! u^(l)_j. BACKWARD_DIFFERENCES uses
//   u^(l)_j = l! f[t_j, ..., t_{j-l}]: for uniform stamps h this is the article's
//   recurrence u^(l)_j = (u^(l-1)_j - u^(l-1)_{j-1}) / h; for non-uniform stamps the
//   printed denominator (t_j - t_{j-1}) at every level would not even give the second
//   derivative of a parabola, the divided difference does. Exact for degree <= 1 only:
//   a Taylor hold exact for degree m must use the interpolant's derivatives, and then it
//   is the Lagrange polynomial (INTERPOLANT_DERIVATIVES).
//   Hand value: samples 0, 1, 4 at t = 0, 1, 2 (u = t^2): u(3) = 4 + 3 + 1 = 8.
// - Bezier, order m: the printed s = (t - t_j)/(t_j - t_{j-m}) would run the curve from the
//   newest sample back towards the oldest as t grows. We read it with the lost minus sign,
//   s = (t_j - t) / (t_j - t_{j-m}) (s = 0 at the newest sample, s = 1 at the oldest,
//   s < 0 when extrapolating), control points P_l = u_{j-l}:
//   u(t) = sum_l C(m, l) (1 - s)^(m-l) s^l u_{j-l}. The curve spans the register, starts
//   at the newest sample with the slope m (u_j - u_{j-1}) / (t_j - t_{j-m}) (the backward
//   difference for uniform stamps), and order 1 is the FOH.
//   Hand value: samples 0, 1, 4 at t = 0, 1, 2: s(3) = -1/2,
//   u(3) = (3/2)^2 4 + 2 (3/2)(-1/2) 1 + (1/4) 0 = 7.5.
// - Spline, order m: a spline of degree m through the m + 1 samples with continuous
//   derivatives up to order m - 1 at the inner samples; its m - 1 free conditions are fixed
//   by making the oldest piece the straight line through the two oldest samples. Each
//   later piece then is the degree-m polynomial that continues the previous one (value and
//   derivatives 1..m-1) and passes through its next sample; the hold extrapolates the
//   newest piece. Order 1 is the FOH; order 2 is the quadratic spline whose first piece is
//   linear. Hand value: samples 0, 1, 4 at t = 0, 1, 2: first piece u = t, second piece
//   u = 1 + (t - 1) + 2 (t - 1)^2, u(3) = 11.
// - ZOH: c_0 = u_j.

#include <Eigen/Core>

namespace mrslam {

void ZohCoefficients(const Eigen::MatrixXd& values, Eigen::MatrixXd* coeffs);
void LagrangeCoefficients(const double* tau, const Eigen::MatrixXd& values, int degree,
                          Eigen::MatrixXd* coeffs);
void TaylorBackwardDifferenceCoefficients(const double* tau, const Eigen::MatrixXd& values,
                                          int degree, Eigen::MatrixXd* coeffs);
void BezierCoefficients(const double* tau, const Eigen::MatrixXd& values, int degree,
                        Eigen::MatrixXd* coeffs);
void SplineCoefficients(const double* tau, const Eigen::MatrixXd& values, int degree,
                        Eigen::MatrixXd* coeffs);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_HOLDS_HOLD_PRIMITIVES_H_
