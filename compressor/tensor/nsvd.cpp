#include "compressor/tensor/nsvd.h"

namespace brt {

TuckerCluster cluster_from_tucker(const TuckerModel& tucker, int mode) {
  TuckerCluster cluster{tucker.core, std::vector<Factor>(tucker.factors.size())};
  for (std::size_t m = 0; m < tucker.factors.size(); ++m) {
    if (static_cast<int>(m) == mode) continue;
    const Eigen::MatrixXd& u = tucker.factors[m];
    Factor& f = cluster.factors[m];
    f.rows = static_cast<std::size_t>(u.rows());
    f.cols = static_cast<std::size_t>(u.cols());
    f.values.resize(f.rows * f.cols);
    for (std::size_t i = 0; i < f.rows; ++i)
      for (std::size_t r = 0; r < f.cols; ++r) f.values[i * f.cols + r] = static_cast<float>(u(i, r));
  }
  return cluster;
}

ClusteredTucker fit_nsvd(const Tensor& x, const TuckerOptions& options, int mode, TuckerModel* fit) {
  TuckerModel tucker = fit_tucker(x, options);
  ClusteredTucker model;
  model.method = TensorMethod::Nsvd;
  model.shape = x.shape();
  model.mode = mode;
  model.clusters.push_back(cluster_from_tucker(tucker, mode));
  const Eigen::MatrixXd& u = tucker.factors[mode];
  for (Eigen::Index s = 0; s < u.rows(); ++s) {
    model.term_begin.push_back(static_cast<std::uint32_t>(s));
    model.term_cluster.push_back(0);
    model.term_offset.push_back(static_cast<std::uint32_t>(model.coefficients.size()));
    for (Eigen::Index r = 0; r < u.cols(); ++r) model.coefficients.push_back(static_cast<float>(u(s, r)));
  }
  model.term_begin.push_back(static_cast<std::uint32_t>(u.rows()));
  if (fit) *fit = std::move(tucker);
  return model;
}

}  // namespace brt
