#include "core/math/eigen_pairs.h"

#include <Eigen/Eigenvalues>

namespace brt {

void sign_by_largest_entry(Eigen::MatrixXd& vectors) {
  for (Eigen::Index c = 0; c < vectors.cols(); ++c) {
    Eigen::Index largest = 0;
    vectors.col(c).cwiseAbs().maxCoeff(&largest);
    if (vectors(largest, c) < 0) vectors.col(c) = -vectors.col(c);
  }
}

EigenPairs leading_eigenpairs(const Eigen::MatrixXd& symmetric, Eigen::Index count) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(symmetric);
  const Eigen::Index n = symmetric.rows();
  EigenPairs out{Eigen::MatrixXd(n, count), Eigen::VectorXd(count)};
  for (Eigen::Index k = 0; k < count; ++k) {  // the solver's order ascends
    out.vectors.col(k) = solver.eigenvectors().col(n - 1 - k);
    out.values[k] = solver.eigenvalues()[n - 1 - k];
  }
  sign_by_largest_entry(out.vectors);
  return out;
}

}  // namespace brt
