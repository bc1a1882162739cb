#include "core/asset/tensor_asset.h"

#include <fmt/format.h>

#include <cmath>

#include "core/asset/flatbuffer_access.h"
#include "core/util/error.h"

namespace brt {
namespace {

fb::TensorMethod to_fb(TensorMethod m) {
  return m == TensorMethod::Nsvd  ? fb::TensorMethod::Nsvd
         : m == TensorMethod::Cta ? fb::TensorMethod::Cta
                                  : fb::TensorMethod::Kcta;
}

TensorMethod from_fb(fb::TensorMethod m) {
  return m == fb::TensorMethod::Nsvd  ? TensorMethod::Nsvd
         : m == fb::TensorMethod::Cta ? TensorMethod::Cta
                                      : TensorMethod::Kcta;
}

TuckerCluster read_cluster(const fb::TuckerCluster& in, std::size_t index, const std::string& path) {
  std::vector<std::size_t> shape(in.core_shape()->begin(), in.core_shape()->end());
  std::size_t count = shape.empty() ? 0 : 1;
  for (const std::size_t d : shape) count *= d;
  if (shape.empty() || count != in.core()->size())
    throw Error(fmt::format("{}: clusters[{}].core has {} values, core_shape {} needs {}", path, index,
                            in.core()->size(), shape_text(shape), count));
  TuckerCluster cluster{Tensor(shape), {}};
  std::copy(in.core()->begin(), in.core()->end(), cluster.core.data());
  asset_detail::check_stored_values(cluster.core.data(), cluster.core.size(),
                                    fmt::format("{}: clusters[{}].core", path, index));
  for (const fb::Factor* f : *in.factors()) {
    Factor factor{f->rows(), f->cols(), std::vector<float>(f->values()->begin(), f->values()->end())};
    asset_detail::check_stored_values(factor.values.data(), factor.values.size(),
                                      fmt::format("{}: clusters[{}].factors[{}]", path, index, cluster.factors.size()));
    cluster.factors.push_back(std::move(factor));
  }
  return cluster;
}

}  // namespace

namespace asset_detail {

flatbuffers::Offset<fb::TensorModel> build_tensor_model(flatbuffers::FlatBufferBuilder& builder,
                                                        const TensorAsset& asset) {
  const ClusteredTucker& m = asset.model;
  std::vector<flatbuffers::Offset<fb::TuckerCluster>> clusters;
  for (const TuckerCluster& c : m.clusters) {
    std::vector<flatbuffers::Offset<fb::Factor>> factors;
    for (const Factor& f : c.factors)
      factors.push_back(fb::CreateFactorDirect(builder, static_cast<std::uint32_t>(f.rows),
                                               static_cast<std::uint32_t>(f.cols), &f.values));
    std::vector<std::uint32_t> core_shape(c.core.shape().begin(), c.core.shape().end());
    const std::vector<float> core(c.core.data(), c.core.data() + c.core.size());
    clusters.push_back(fb::CreateTuckerClusterDirect(builder, &core_shape, &core, &factors));
  }
  const std::vector<std::uint64_t> shape(m.shape.begin(), m.shape.end());
  return fb::CreateTensorModelDirect(builder, to_fb(m.method), &shape, m.mode, &clusters, &m.term_begin,
                                     &m.term_cluster, &m.term_offset, &m.coefficients, asset.relative_error,
                                     asset.psnr_db, asset.max_terms, asset.threshold);
}

TensorAsset read_tensor_model(const fb::TensorModel& model, const std::string& path, const std::string& field) {
  const fb::TensorModel* in = &model;
  const std::string where = field.empty() ? path : path + ": " + field;
  TensorAsset out;
  ClusteredTucker& m = out.model;
  m.method = from_fb(in->method());
  m.shape.assign(in->shape()->begin(), in->shape()->end());
  m.mode = in->cluster_mode();
  for (const fb::TuckerCluster* c : *in->clusters()) m.clusters.push_back(read_cluster(*c, m.clusters.size(), where));
  m.term_begin.assign(in->term_begin()->begin(), in->term_begin()->end());
  m.term_cluster.assign(in->term_cluster()->begin(), in->term_cluster()->end());
  m.term_offset.assign(in->term_offset()->begin(), in->term_offset()->end());
  m.coefficients.assign(in->coefficients()->begin(), in->coefficients()->end());
  check_stored_values(m.coefficients.data(), m.coefficients.size(), where + ": coefficients");
  check_model(m, where);
  out.relative_error = in->relative_error();
  out.psnr_db = in->psnr_db();
  check_stored_number(out.relative_error, where + ": relative_error", 0);
  check_stored_number(out.psnr_db, where + ": psnr_db", -kMaxStoredMagnitude, HUGE_VAL);  // inf: exact
  out.max_terms = in->max_terms();
  out.threshold = in->threshold();
  return out;
}

}  // namespace asset_detail

void write_tensor_asset(const std::string& path, const TensorAsset& asset, const Provenance& provenance) {
  flatbuffers::FlatBufferBuilder builder;
  const auto payload = asset_detail::build_tensor_model(builder, asset);
  asset_detail::finish_and_write(builder, path, provenance, fb::Payload::TensorModel, payload.Union());
}

TensorAsset read_tensor_asset(const std::string& path, Provenance* provenance) {
  const std::vector<std::uint8_t> bytes = asset_detail::read_verified(path);
  const fb::TensorModel* in = asset_detail::payload_as<fb::TensorModel>(bytes, path, "a tensor model");
  TensorAsset out = asset_detail::read_tensor_model(*in, path, "");
  if (provenance) *provenance = asset_detail::read_provenance(asset_detail::root(bytes)->provenance());
  return out;
}

namespace asset_detail {

std::string describe_tensor(const fb::TensorModel& in) {
  const std::vector<std::size_t> shape(in.shape()->begin(), in.shape()->end());
  std::string out = fmt::format("method: {}\nshape: {}, clustered along mode {}\n", method_name(from_fb(in.method())),
                                shape_text(shape), in.cluster_mode());
  out += fmt::format("clusters: {}, at most {} terms per slice\n", in.clusters()->size(), in.max_terms());
  for (std::size_t c = 0; c < in.clusters()->size() && c < 8; ++c) {
    const auto* core = in.clusters()->Get(static_cast<flatbuffers::uoffset_t>(c))->core_shape();
    out += fmt::format("  cluster {} core {}\n", c, shape_text({core->begin(), core->end()}));
  }
  if (in.clusters()->size() > 8) out += fmt::format("  ... {} more clusters\n", in.clusters()->size() - 8);
  out += fmt::format("relative error: {:.6g}, PSNR {:.2f} dB\n", in.relative_error(), in.psnr_db());
  return out;
}

}  // namespace asset_detail
}  // namespace brt
