#include "compressor/transfer/bounce_transfer.h"

#include <cmath>

#include "core/math/constants.h"

namespace brt {
namespace {

using Index = Eigen::Index;
using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The light of the previous order arriving along one direction, in the lobe coordinates
// of the object it comes from (`source`): per channel a row over its lobes (the first
// `channels`: 1 in a grey scene, where the others equal it).
bool arriving(const TransferScene& scene, const TransferOrder& previous, Vec3 origin, Vec3 direction, int channels,
              std::vector<float>& weights, EvaluationScratch& scratch, Eigen::VectorXf out[3], std::size_t& source,
              std::uint64_t& multiply_adds) {
  TransferScene::Hit hit;
  if (!scene.first_hit(origin, direction, hit)) return false;
  const TransferObject& q = scene.objects()[hit.object];
  // q's back side sends nothing, unless its material is tabulated from below.
  if (!(dot(q.normal(hit.triangle, hit.b1, hit.b2), direction) < 0) && !q.seen_from_below()) return false;
  source = hit.object;
  const std::size_t rows = q.light_basis_size();
  weights.resize(3 * rows);
  q.light_weights(hit.triangle, hit.b1, hit.b2, -1.0 * direction, weights.data(), scratch);
  const std::uint32_t* corner = &q.object->mesh.indices[3 * hit.triangle];
  const double b[3] = {1 - hit.b1 - hit.b2, hit.b1, hit.b2};
  for (int ch = 0; ch < channels; ++ch) {
    // A texel uses only its own clusters' light basis rows: the weights are zero outside
    // one range (one cluster for CTA), and only that range of rows is read.
    const float* k = &weights[ch * rows];
    Index first = 0, last = static_cast<Index>(rows);
    while (first < last && k[first] == 0) ++first;
    while (last > first && k[last - 1] == 0) --last;
    const int from = previous.grey ? 0 : ch;
    const Eigen::MatrixXf* m[3];
    for (int j = 0; j < 3; ++j) m[j] = &previous.objects[hit.object][corner[j]][from];
    const Index lobes = m[0]->rows();
    out[ch].setZero(lobes);
    // The three corners' columns in one pass. As three Eigen matrix-vector products
    // (lobes x (last - first) each: 21 x about 48 at level 2) they had been 14 % of the
    // level-2 bunny's precompute; in one pass its bounces took 29.5 -> 27.4 s and
    // 29.4 -> 27.0 s (two pairs).
    float* sum = out[ch].data();
    for (Index r = first; r < last; ++r) {
      const float w0 = static_cast<float>(b[0]) * k[r], w1 = static_cast<float>(b[1]) * k[r],
                  w2 = static_cast<float>(b[2]) * k[r];
      const float *c0 = m[0]->col(r).data(), *c1 = m[1]->col(r).data(), *c2 = m[2]->col(r).data();
      for (Index i = 0; i < lobes; ++i) sum[i] += w0 * c0[i] + w1 * c1[i] + w2 * c2[i];
    }
    multiply_adds += std::uint64_t(3 * (last - first) * lobes);
  }
  return true;
}

// What one source object's light sums to at the receiver, per channel, before the change
// into the receiver's lobe basis: with a light table (LightBasis::lookup) per tabulated
// light direction, the lookup's weights times each hit's row; for a Lambert receiver one
// row per hit beside the basis there.
struct Gathered {
  RowMatrix per_light[3];
  std::vector<float> basis;  // Lambert: rows per hit
  std::vector<Eigen::VectorXf> per_hit[3];
  bool empty = true;
};

}  // namespace

void bounce_vertex(const TransferScene& scene, const TransferOrder& previous, std::size_t object, std::size_t v,
                   const std::vector<Vec3>& dirs, float* out, std::uint64_t& rays, std::uint64_t* multiply_adds) {
  const TransferObject& t = scene.objects()[object];
  const TransferObject::VertexFrame frame = t.vertex_frame(v, scene.scale());
  const std::size_t rows = t.light_basis_size();
  const LightBasis* table = t.light_table();
  const int channels = scene.grey() ? 1 : 3;
  std::vector<Gathered> sources(previous.objects.size());
  std::vector<float> basis(rows), weights;
  EvaluationScratch scratch;
  Eigen::VectorXf light[3];
  std::uint64_t products = 0;
  for (const Vec3& d : dirs) {
    const bool above = dot(d, frame.normal) > 0;
    if (!above && !scene.gathers_below(object)) continue;
    ++rays;
    std::size_t q = 0;
    if (!arriving(scene, previous, above ? frame.origin : frame.origin_below, d, channels, weights, scratch, light, q,
                  products))
      continue;
    Gathered& g = sources[q];
    if (table) {
      if (g.empty)
        for (int ch = 0; ch < channels; ++ch) g.per_light[ch] = RowMatrix::Zero(t.light_rows.cols(), light[0].size());
      const LightBasis::Lookup l = table->lookup(frame.to_tile(d));
      for (int k = 0; k < 3; ++k)
        if (l.weight[k] > 0)
          for (int ch = 0; ch < channels; ++ch) {
            g.per_light[ch].row(l.index[k]) += static_cast<float>(l.weight[k]) * light[ch].transpose();
            products += std::uint64_t(light[ch].size());
          }
    } else {
      t.light_basis(frame.to_tile(d), basis.data());
      g.basis.insert(g.basis.end(), basis.begin(), basis.end());
      for (int ch = 0; ch < channels; ++ch) g.per_hit[ch].push_back(light[ch]);
    }
    g.empty = false;
  }
  const Index lobes = previous.objects[object][0][0].rows();
  const float solid_angle = static_cast<float>(4 * kPi / dirs.size());
  std::array<Eigen::Map<Eigen::MatrixXf>, 3> sum{{{out, Index(rows), lobes},
                                                  {out + rows * lobes, Index(rows), lobes},
                                                  {out + 2 * rows * lobes, Index(rows), lobes}}};
  for (int ch = 0; ch < channels; ++ch) sum[ch].setZero();
  Eigen::MatrixXf in_source;  // rows x the source's lobes
  for (std::size_t q = 0; q < sources.size(); ++q) {
    const Gathered& g = sources[q];
    if (g.empty) continue;
    // An object's own light needs no change of basis (W^T Gram W = I): its product goes
    // straight into the sum, the solid angle as the product's factor.
    const bool own = previous.change.empty() || q == object;
    for (int ch = 0; ch < channels; ++ch) {
      if (table && own) {
        sum[ch].noalias() += solid_angle * (t.light_rows * g.per_light[ch]);
        products += std::uint64_t(sum[ch].size()) * std::uint64_t(t.light_rows.cols());
        continue;
      }
      if (table) {
        in_source.noalias() = t.light_rows * g.per_light[ch];
      } else {
        const Index hits = static_cast<Index>(g.per_hit[ch].size());
        Eigen::MatrixXf per_hit(hits, g.per_hit[ch].front().size());
        for (Index h = 0; h < hits; ++h) per_hit.row(h) = g.per_hit[ch][static_cast<std::size_t>(h)].transpose();
        in_source.noalias() = Eigen::Map<const Eigen::MatrixXf>(g.basis.data(), static_cast<Index>(rows), hits) * per_hit;
      }
      products += std::uint64_t(in_source.size()) * std::uint64_t(table ? t.light_rows.cols() : g.per_hit[ch].size());
      if (own) {
        sum[ch] += solid_angle * in_source;
        continue;
      }
      // Into the receiver's basis, once per source (W_q^T Gram W_p).
      const Eigen::MatrixXf& change = previous.change[q][object];
      sum[ch].noalias() += solid_angle * (in_source * change);
      products += std::uint64_t(in_source.rows()) * std::uint64_t(change.size());
    }
  }
  if (multiply_adds) *multiply_adds += products;
  for (int ch = channels; ch < 3; ++ch) sum[ch] = sum[0];
}

}  // namespace brt
