#include "core/tensor/tensor_ops.h"

#include <algorithm>
#include <vector>

#include "core/util/error.h"
#include "core/util/parallel.h"

namespace brt {
namespace {

using RowMajorFloat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
constexpr std::size_t kColumnBlock = 4096;  // columns converted to double at a time

// The tensor as `outer` row-major (dim, inner) matrices, cut into column blocks: the unit of
// parallel work.
struct Blocks {
  std::size_t outer, dim, inner, per_slab;
  std::size_t count() const { return outer * per_slab; }
  std::size_t slab(std::size_t b) const { return b / per_slab; }
  std::size_t first_column(std::size_t b) const { return (b % per_slab) * kColumnBlock; }
  std::size_t width(std::size_t b) const { return std::min(kColumnBlock, inner - first_column(b)); }
};

Blocks blocks_of(const Tensor& x, int mode) {
  const std::size_t inner = x.inner(mode);
  return {x.outer(mode), x.dim(mode), inner, (inner + kColumnBlock - 1) / kColumnBlock};
}

Eigen::Map<const RowMajorFloat> slab_of(const Tensor& x, const Blocks& b, std::size_t slab) {
  return {x.data() + slab * b.dim * b.inner, static_cast<Eigen::Index>(b.dim), static_cast<Eigen::Index>(b.inner)};
}

void check_mode(const Tensor& x, int mode) {
  if (mode < 0 || mode >= x.order())
    throw Error("mode " + std::to_string(mode) + " of a tensor of order " + std::to_string(x.order()));
}

}  // namespace

Eigen::MatrixXd unfold(const Tensor& x, int mode) {
  check_mode(x, mode);
  const std::size_t outer = x.outer(mode), dim = x.dim(mode), inner = x.inner(mode);
  Eigen::MatrixXd out(dim, outer * inner);
  for (std::size_t o = 0; o < outer; ++o)
    for (std::size_t i = 0; i < dim; ++i)
      for (std::size_t r = 0; r < inner; ++r) out(i, o * inner + r) = x[(o * dim + i) * inner + r];
  return out;
}

Tensor fold(const Eigen::MatrixXd& unfolded, int mode, const std::vector<std::size_t>& shape) {
  Tensor x(shape);
  check_mode(x, mode);
  const std::size_t outer = x.outer(mode), dim = x.dim(mode), inner = x.inner(mode);
  if (static_cast<std::size_t>(unfolded.rows()) != dim || static_cast<std::size_t>(unfolded.cols()) != outer * inner)
    throw Error("fold: matrix size does not match shape " + shape_text(shape));
  for (std::size_t o = 0; o < outer; ++o)
    for (std::size_t i = 0; i < dim; ++i)
      for (std::size_t r = 0; r < inner; ++r)
        x[(o * dim + i) * inner + r] = static_cast<float>(unfolded(i, o * inner + r));
  return x;
}

Tensor mode_product(const Tensor& x, const Eigen::MatrixXd& m, int mode) {
  check_mode(x, mode);
  if (static_cast<std::size_t>(m.cols()) != x.dim(mode))
    throw Error("mode product: matrix has " + std::to_string(m.cols()) + " columns, mode " + std::to_string(mode) +
                " of " + shape_text(x.shape()) + " has " + std::to_string(x.dim(mode)));
  std::vector<std::size_t> shape = x.shape();
  shape[mode] = static_cast<std::size_t>(m.rows());
  Tensor y(shape);
  const Blocks b = blocks_of(x, mode);
  const std::size_t rows = shape[mode];
  WorkerErrors errors;
#pragma omp parallel for schedule(dynamic) if (worth_parallel(rows * x.size()))
  for (std::size_t k = 0; k < b.count(); ++k)
    errors.run(k, [&] {
      const std::size_t slab = b.slab(k), c0 = b.first_column(k), w = b.width(k);
      const Eigen::MatrixXd in = slab_of(x, b, slab).middleCols(c0, w).cast<double>();
      const Eigen::MatrixXd product = m * in;
      Eigen::Map<RowMajorFloat> out(y.data() + slab * rows * b.inner, rows, b.inner);
      out.middleCols(c0, w) = product.cast<float>();
    });
  errors.rethrow();
  return y;
}

Eigen::MatrixXd mode_gram(const Tensor& x, int mode) {
  check_mode(x, mode);
  const Blocks b = blocks_of(x, mode);
  // A fixed number of partial sums, each over a fixed run of blocks, added in order: the
  // same rounding whatever the thread count.
  constexpr std::size_t kGroups = 16;
  std::vector<Eigen::MatrixXd> partial(kGroups, Eigen::MatrixXd::Zero(b.dim, b.dim));
  WorkerErrors errors;
#pragma omp parallel for schedule(dynamic) if (worth_parallel(b.dim * x.size()))
  for (std::size_t g = 0; g < kGroups; ++g)
    errors.run(g, [&] {
      for (std::size_t k = g; k < b.count(); k += kGroups) {
        const Eigen::MatrixXd in = slab_of(x, b, b.slab(k)).middleCols(b.first_column(k), b.width(k)).cast<double>();
        partial[g].noalias() += in * in.transpose();
      }
    });
  errors.rethrow();
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(b.dim, b.dim);
  for (const Eigen::MatrixXd& p : partial) gram += p;
  return gram;
}

}  // namespace brt
