#pragma once
// Least-squares projection of spherical functions onto the uniform SRBF set, for transfer
// rows (docs/design.md, "The transfer"): functions are sampled on a fixed world direction
// set (a spherical Fibonacci lattice of N points, each of solid angle 4 pi / N), so the
// kernel values are computed once and kept sparse (a lobe's value below 1e-6 of its peak
// is dropped); the normal equations use the analytic Gram matrix of the lobes.
//   coefficients = (F S) Gram^-1,  S[n][k] = G_k(w_n) 4 pi / N
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

#include "core/math/vec3.h"

namespace brt {

class SrbfProjector {
 public:
  // `lobes`: an icosphere size (12 ... 10242); `directions`: the lattice size.
  SrbfProjector(int lobes, int directions);

  const std::vector<Vec3>& directions() const { return directions_; }
  std::size_t lobe_count() const { return centres_.size(); }
  const std::vector<Vec3>& centres() const { return centres_; }
  double bandwidth() const { return bandwidth_; }
  const Eigen::MatrixXd& gram() const { return gram_; }
  const Eigen::MatrixXd& gram_factor() const { return gram_factor_; }  // L, lower: Gram = L L^T
  // N x K: G_k(w_n), a row per direction (values below 1e-6 of a lobe's peak dropped).
  using Kernel = Eigen::SparseMatrix<float, Eigen::RowMajor>;
  const Kernel& kernel() const { return kernel_; }
  float solid_angle() const;  // of each direction: 4 pi / N

  // f: one function per row, sampled at directions(); returns one row of lobe
  // coefficients per function.
  Eigen::MatrixXf project(const Eigen::MatrixXf& f) const;
  // For functions that are zero except at `active` directions (f has one column per
  // active direction: a hemisphere's unoccluded directions, so the cost follows them) the
  // integrals of f G_k, one row per function: the coefficients are inner * inverse_gram().
  Eigen::MatrixXf inner_active(const Eigen::Ref<const Eigen::MatrixXf>& f, const std::vector<std::uint32_t>& active) const;
  const Eigen::MatrixXf& inverse_gram() const { return inverse_gram_; }
  // A lobe basis W (lobes x r) folded into the kernel: row n is (4 pi / N) sum_k G_k(w_n) W(k, :),
  // so that inner_active(f, active) W is f times the rows at `active`, one dense product
  // (rows x active x r multiply-adds) instead of a sparse scatter over every lobe.
  using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMatrix fold(const Eigen::MatrixXf& basis) const;
  // The kernel's nonzero entries at the `active` directions: inner_active's multiply-adds per row of f.
  std::uint64_t kernel_entries(const std::vector<std::uint32_t>& active) const;
  // Σ_k coefficients(:, k) G_k at the `active` directions: one column per active direction.
  Eigen::MatrixXf evaluate_active(const Eigen::MatrixXf& coefficients, const std::vector<std::uint32_t>& active) const;
  // The projection's relative L2 error over the sphere (direction quadrature): |f - fit| / |f|.
  double relative_error(const Eigen::MatrixXf& f, const Eigen::MatrixXf& coefficients) const;

 private:
  std::vector<Vec3> directions_, centres_;
  double bandwidth_ = 0;
  Kernel kernel_;
  Eigen::MatrixXd gram_, gram_factor_;                  // K x K
  Eigen::MatrixXf inverse_gram_;                        // K x K
};

}  // namespace brt
