#pragma once
// Non-negative least squares in normal-equation form: minimise 1/2 x'Ax - b'x subject to
// x >= 0, for a symmetric positive (semi-)definite A. Solved by block principal pivoting
// (Kim & Park 2011), which exchanges whole sets of variables per step and so needs few
// factorisations even for hundreds of unknowns; it ends when the KKT conditions hold:
// x >= 0, gradient Ax - b >= 0 where x = 0 and = 0 where x > 0 (to rounding).
#include <Eigen/Core>

namespace brt {

struct NnlsResult {
  Eigen::VectorXd x;
  int iterations = 0;
  bool converged = false;
};

// `start`, when given, is a guess of the solution: its positive entries start as the
// passive set (a near guess ends in one or two factorisations instead of many).
NnlsResult solve_nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd* start = nullptr);

// The same problem with the equality g'x = total (g > 0, total >= 0), which is how lighting
// fits keep the map's energy. Solved through its Lagrange multiplier mu: x(mu), the
// solution for b + mu g, has g'x(mu) non-decreasing and piecewise linear in mu, so mu is
// found by Newton steps on the current linear piece (kept inside a bracket) to a relative
// 1e-9 of total; each solve is warm-started from the previous one, and `start` seeds the first.
NnlsResult solve_nnls_with_sum(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& g,
                               double total, const Eigen::VectorXd* start = nullptr);

}  // namespace brt
