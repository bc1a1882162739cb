#include "tests/support/synthetic_tensor.h"

#include <Eigen/QR>
#include <cmath>
#include <random>

#include "core/tensor/tensor_ops.h"

namespace brt::test {

Tensor random_tucker(const std::vector<std::size_t>& shape, const std::vector<std::size_t>& ranks, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Tensor x(ranks);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(normal(rng));
  for (std::size_t m = 0; m < shape.size(); ++m) {
    Eigen::MatrixXd a(shape[m], ranks[m]);
    for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = normal(rng);
    const Eigen::MatrixXd q =
        Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ() * Eigen::MatrixXd::Identity(shape[m], ranks[m]);
    x = mode_product(x, q, static_cast<int>(m));
  }
  return x;
}

Tensor clustered_tucker_tensor(int clusters, std::size_t slices_per_cluster,
                               const std::vector<std::size_t>& other_shape, const std::vector<std::size_t>& ranks,
                               std::uint64_t seed) {
  std::vector<std::size_t> part_shape = {slices_per_cluster};
  part_shape.insert(part_shape.end(), other_shape.begin(), other_shape.end());
  std::vector<std::size_t> shape = part_shape;
  shape[0] = clusters * slices_per_cluster;
  Tensor x(shape);
  const std::size_t part_size = x.size() / clusters;
  for (int c = 0; c < clusters; ++c) {
    const Tensor part = random_tucker(part_shape, ranks, seed + 1000 * c);
    std::copy_n(part.data(), part_size, x.data() + c * part_size);
  }
  return x;
}

double relative_error(const Tensor& x, const Tensor& y) {
  double d = 0, n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    d += (double(x[i]) - y[i]) * (double(x[i]) - y[i]);
    n += double(x[i]) * x[i];
  }
  return n > 0 ? std::sqrt(d / n) : std::sqrt(d);
}

ClusteredTucker small_cta_model() {
  ClusteredTucker m;
  m.method = TensorMethod::Cta;
  m.shape = {2, 3};
  m.mode = 0;
  TuckerCluster cluster{Tensor({1, 2}), std::vector<Factor>(2)};
  cluster.core[0] = 1;
  cluster.core[1] = 2;
  cluster.factors[1] = {3, 2, {1, 0, 0, 1, 1, 1}};
  m.clusters = {cluster};
  m.term_begin = {0, 1, 2};
  m.term_cluster = {0, 0};
  m.term_offset = {0, 1};
  m.coefficients = {1, -1};
  return m;
}

}  // namespace brt::test
