#include "compressor/transfer/srbf_projection.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "core/math/constants.h"
#include "core/sphere/fibonacci.h"
#include "core/sphere/icosphere.h"
#include "core/srbf/gaussian.h"
#include "core/util/error.h"

namespace brt {

SrbfProjector::SrbfProjector(int lobes, int directions) {
  const int level = icosphere_level_for_size(lobes);
  if (level < 0) throw Error("--srbf " + std::to_string(lobes) + ": expected 12, 42, 162, 642, 2562 or 10242");
  centres_ = icosphere_directions(level);
  bandwidth_ = icosphere_bandwidth(level);
  directions_ = fibonacci_sphere(directions);
  const std::size_t k = centres_.size();
  std::vector<Eigen::Triplet<float>> entries;
  const double cutoff = 1e-6;
  for (std::size_t n = 0; n < directions_.size(); ++n)
    for (std::size_t j = 0; j < k; ++j) {
      const double g = gaussian_srbf(directions_[n], centres_[j], bandwidth_);
      if (g > cutoff) entries.emplace_back(static_cast<int>(n), static_cast<int>(j), static_cast<float>(g));
    }
  kernel_.resize(static_cast<int>(directions_.size()), static_cast<int>(k));
  kernel_.setFromTriplets(entries.begin(), entries.end());
  gram_.resize(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k));
  for (std::size_t a = 0; a < k; ++a)
    for (std::size_t b = 0; b < k; ++b)
      gram_(a, b) = gaussian_srbf_product_integral(centres_[a], bandwidth_, centres_[b], bandwidth_);
  const Eigen::LLT<Eigen::MatrixXd> llt(gram_);
  if (llt.info() != Eigen::Success) throw Error("the SRBF Gram matrix is not positive definite");
  gram_factor_ = llt.matrixL();
  inverse_gram_ = llt.solve(Eigen::MatrixXd::Identity(gram_.rows(), gram_.cols())).cast<float>();
}

float SrbfProjector::solid_angle() const { return static_cast<float>(4 * kPi / directions_.size()); }

Eigen::MatrixXf SrbfProjector::project(const Eigen::MatrixXf& f) const {
  const Eigen::MatrixXf inner = (f * kernel_) * solid_angle();  // rows x K: integral of f G_k
  return inner * inverse_gram_;
}

namespace {

using Kernel = SrbfProjector::Kernel;

// Rows r0 .. r0 + n (n <= B) of inner_active: a lobes x B block of the result, row-major,
// stays in L1 cache while every active direction's kernel entries are added into it.
template <int B>
void add_row_block(const Eigen::Ref<const Eigen::MatrixXf>& f, Eigen::Index r0, Eigen::Index n, const std::vector<std::uint32_t>& active,
                   const Kernel& kernel, float solid_angle, Eigen::MatrixXf& inner) {
  using Block = Eigen::Matrix<float, Eigen::Dynamic, B, B == 1 ? Eigen::ColMajor : Eigen::RowMajor>;
  Block block = Block::Zero(inner.cols(), B);
  Eigen::Matrix<float, 1, B> column = Eigen::Matrix<float, 1, B>::Zero();
  for (std::size_t a = 0; a < active.size(); ++a) {
    // Element by element: n <= B, and a dynamic-length head() of a 1 x B matrix makes GCC
    // compile (and warn of) a 16-float store that cannot happen.
    for (Eigen::Index i = 0; i < n; ++i) column[i] = f(r0 + i, static_cast<Eigen::Index>(a)) * solid_angle;
    for (Kernel::InnerIterator it(kernel, static_cast<Eigen::Index>(active[a])); it; ++it)
      block.row(it.col()) += it.value() * column;
  }
  inner.middleRows(r0, n) = block.leftCols(n).transpose();
}

}  // namespace

Eigen::MatrixXf SrbfProjector::inner_active(const Eigen::Ref<const Eigen::MatrixXf>& f, const std::vector<std::uint32_t>& active) const {
  const float solid_angle = this->solid_angle();
  Eigen::MatrixXf inner(f.rows(), static_cast<Eigen::Index>(centres_.size()));
  // 16 rows at a time, the last few by 4 or (a Lambert object's single row) 1.
  constexpr Eigen::Index kWide = 16, kNarrow = 4;
  for (Eigen::Index r0 = 0; r0 < f.rows();) {
    const Eigen::Index left = f.rows() - r0;
    if (left > kNarrow) {
      add_row_block<kWide>(f, r0, std::min(kWide, left), active, kernel_, solid_angle, inner);
      r0 += kWide;
    } else if (left > 1) {
      add_row_block<kNarrow>(f, r0, left, active, kernel_, solid_angle, inner);
      r0 += kNarrow;
    } else {
      add_row_block<1>(f, r0, left, active, kernel_, solid_angle, inner);
      r0 += 1;
    }
  }
  return inner;
}

SrbfProjector::RowMatrix SrbfProjector::fold(const Eigen::MatrixXf& basis) const {
  return RowMatrix(kernel_ * basis) * solid_angle();
}

std::uint64_t SrbfProjector::kernel_entries(const std::vector<std::uint32_t>& active) const {
  std::uint64_t n = 0;
  for (const std::uint32_t a : active) n += std::uint64_t(kernel_.outerIndexPtr()[a + 1] - kernel_.outerIndexPtr()[a]);
  return n;
}

Eigen::MatrixXf SrbfProjector::evaluate_active(const Eigen::MatrixXf& coefficients,
                                               const std::vector<std::uint32_t>& active) const {
  Eigen::MatrixXf out = Eigen::MatrixXf::Zero(coefficients.rows(), static_cast<Eigen::Index>(active.size()));
  for (std::size_t a = 0; a < active.size(); ++a)
    for (Eigen::SparseMatrix<float, Eigen::RowMajor>::InnerIterator it(kernel_, static_cast<Eigen::Index>(active[a]));
         it; ++it)
      out.col(static_cast<Eigen::Index>(a)) += it.value() * coefficients.col(it.col());
  return out;
}

double SrbfProjector::relative_error(const Eigen::MatrixXf& f, const Eigen::MatrixXf& coefficients) const {
  const Eigen::MatrixXf fit = coefficients * kernel_.transpose();
  const double norm = f.squaredNorm();
  return norm > 0 ? std::sqrt((f - fit).squaredNorm() / norm) : 0;
}

}  // namespace brt
