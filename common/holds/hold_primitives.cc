#include "common/holds/hold_primitives.h"

#include "common/check/check.h"

namespace mrslam {
namespace {

double Binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

// Rewrites the Taylor coefficients of a polynomial around a as those around a + h:
// p(a + h + z) = sum_k new_k z^k with new_k = sum_{i >= k} C(i, k) h^(i - k) c_i.
void ShiftOrigin(double h, int degree, Eigen::MatrixXd* c) {
  // Repeated synthetic division (Horner's scheme for the shift), O(degree^2).
  for (int k = 0; k < degree; ++k) {
    for (int i = degree - 1; i >= k; --i) c->col(i) += h * c->col(i + 1);
  }
}

void CheckShapes(const Eigen::MatrixXd& values, int degree, const Eigen::MatrixXd& coeffs) {
  MRSLAM_CHECK(degree >= 0);
  MRSLAM_CHECK(values.cols() > degree);
  MRSLAM_CHECK(coeffs.cols() > degree);
  MRSLAM_CHECK(coeffs.rows() == values.rows());
}

}  // namespace

void ZohCoefficients(const Eigen::MatrixXd& values, Eigen::MatrixXd* coeffs) {
  CheckShapes(values, 0, *coeffs);
  coeffs->setZero();
  coeffs->col(0) = values.col(0);
}

void LagrangeCoefficients(const double* tau, const Eigen::MatrixXd& values, int degree,
                          Eigen::MatrixXd* coeffs) {
  CheckShapes(values, degree, *coeffs);
  // Divided differences in place: dd.col(l) ends as f[tau_0, ..., tau_l].
  Eigen::MatrixXd dd = values.leftCols(degree + 1);
  for (int level = 1; level <= degree; ++level) {
    for (int l = degree; l >= level; --l) {
      dd.col(l) = (dd.col(l) - dd.col(l - 1)) / (tau[l] - tau[l - level]);
    }
  }
  // Newton form sum_l dd_l prod_{q < l} (tau - tau_q), expanded into monomials by Horner's
  // scheme from the top: p <- p (tau - tau_l) + dd_l.
  coeffs->setZero();
  coeffs->col(0) = dd.col(degree);
  for (int l = degree - 1, deg = 0; l >= 0; --l, ++deg) {
    for (int k = deg + 1; k >= 1; --k) {
      coeffs->col(k) = coeffs->col(k - 1) - tau[l] * coeffs->col(k);
    }
    coeffs->col(0) = dd.col(l) - tau[l] * coeffs->col(0);
  }
}

void TaylorBackwardDifferenceCoefficients(const double* tau, const Eigen::MatrixXd& values,
                                          int degree, Eigen::MatrixXd* coeffs) {
  CheckShapes(values, degree, *coeffs);
  // tau^l / l! * u^(l)_j with u^(l)_j = l! f[t_j, ..., t_{j-l}]: the coefficient of tau^l is
  // the divided difference itself.
  Eigen::MatrixXd dd = values.leftCols(degree + 1);
  for (int level = 1; level <= degree; ++level) {
    for (int l = degree; l >= level; --l) {
      dd.col(l) = (dd.col(l) - dd.col(l - 1)) / (tau[l] - tau[l - level]);
    }
  }
  coeffs->setZero();
  coeffs->leftCols(degree + 1) = dd;
}

void BezierCoefficients(const double* tau, const Eigen::MatrixXd& values, int degree,
                        Eigen::MatrixXd* coeffs) {
  CheckShapes(values, degree, *coeffs);
  coeffs->setZero();
  if (degree == 0) {
    coeffs->col(0) = values.col(0);
    return;
  }
  // s = (t_j - t) / T = -tau / T with T = t_j - t_{j-m}. In powers of s:
  // sum_l C(m,l) s^l (1-s)^(m-l) u_{j-l} = sum_k s^k sum_{l<=k} C(m,l) C(m-l,k-l)
  // (-1)^(k-l) u_{j-l}; then s^k = (-1/T)^k tau^k.
  const double span = -tau[degree];
  double scale = 1.0;  // (-1/T)^k
  for (int k = 0; k <= degree; ++k) {
    for (int l = 0; l <= k; ++l) {
      const double sign = ((k - l) % 2 == 0) ? 1.0 : -1.0;
      coeffs->col(k) += sign * Binomial(degree, l) * Binomial(degree - l, k - l) * values.col(l);
    }
    coeffs->col(k) *= scale;
    scale *= -1.0 / span;
  }
}

void SplineCoefficients(const double* tau, const Eigen::MatrixXd& values, int degree,
                        Eigen::MatrixXd* coeffs) {
  CheckShapes(values, degree, *coeffs);
  coeffs->setZero();
  Eigen::MatrixXd& c = *coeffs;  // Taylor coefficients of the current piece at its left end
  if (degree == 0) {
    c.col(0) = values.col(0);
    return;
  }
  // Oldest piece: the straight line through the two oldest samples, origin at the oldest.
  const int oldest = degree;
  double h = tau[oldest - 1] - tau[oldest];
  c.col(0) = values.col(oldest);
  c.col(1) = (values.col(oldest - 1) - values.col(oldest)) / h;
  ShiftOrigin(h, degree, &c);
  // Each newer piece keeps value and derivatives 1..m-1 and passes through its sample.
  for (int l = oldest - 2; l >= 0; --l) {
    h = tau[l] - tau[l + 1];
    Eigen::VectorXd lower = c.col(0);
    double power = 1.0;
    for (int k = 1; k < degree; ++k) {
      power *= h;
      lower += power * c.col(k);
    }
    power *= h;
    c.col(degree) = (values.col(l) - lower) / power;
    ShiftOrigin(h, degree, &c);
  }
}

}  // namespace mrslam
