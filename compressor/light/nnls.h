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

NnlsResult solve_nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

}  // namespace brt
