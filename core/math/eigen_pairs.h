#pragma once
// Eigenpairs of symmetric matrices with a deterministic sign. An eigenvector's sign is
// arbitrary (Eigen's solver gives either, depending on rounding); factors, bases and the
// files made of them must not flip between runs or thread counts, so every vector is
// turned to have its largest-magnitude entry positive.
#include <Eigen/Core>

namespace brt {

// The sign rule: each column of `vectors` turned so its largest-magnitude entry is positive.
void sign_by_largest_entry(Eigen::MatrixXd& vectors);

struct EigenPairs {
  Eigen::MatrixXd vectors;  // columns, decreasing eigenvalue, signed by sign_by_largest_entry
  Eigen::VectorXd values;   // decreasing
};
// The `count` eigenpairs of largest eigenvalue of a symmetric matrix: by restarted Lanczos
// when the matrix is large and count small beside it (eigen_pairs.cpp), else the full solver.
EigenPairs leading_eigenpairs(const Eigen::MatrixXd& symmetric, Eigen::Index count);

}  // namespace brt
