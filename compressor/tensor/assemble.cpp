#include "compressor/tensor/assemble.h"

namespace brt {
namespace {

TuckerCluster stored_cluster(const TuckerModel& tucker, int mode) {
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

}  // namespace

ClusteredTucker assemble_model(TensorMethod method, const std::vector<std::size_t>& shape, int mode,
                               const std::vector<TuckerModel>& clusters,
                               const std::vector<std::vector<SliceTerm>>& terms) {
  ClusteredTucker model;
  model.method = method;
  model.shape = shape;
  model.mode = mode;
  for (const TuckerModel& c : clusters) model.clusters.push_back(stored_cluster(c, mode));
  for (const std::vector<SliceTerm>& slice : terms) {
    model.term_begin.push_back(static_cast<std::uint32_t>(model.term_cluster.size()));
    for (const SliceTerm& t : slice) {
      model.term_cluster.push_back(static_cast<std::uint32_t>(t.cluster));
      model.term_offset.push_back(static_cast<std::uint32_t>(model.coefficients.size()));
      for (Eigen::Index r = 0; r < t.coefficients.size(); ++r)
        model.coefficients.push_back(static_cast<float>(t.coefficients[r]));
    }
  }
  model.term_begin.push_back(static_cast<std::uint32_t>(model.term_cluster.size()));
  return model;
}

}  // namespace brt
