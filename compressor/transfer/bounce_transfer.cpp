#include "compressor/transfer/bounce_transfer.h"

#include <cmath>

#include "core/math/constants.h"

namespace brt {
namespace {

// The light of the previous order arriving along one direction: per channel a row over
// the lobes (the first `channels`: 1 in a grey scene, where the others equal it).
bool arriving(const TransferScene& scene, const TransferOrder& previous, std::size_t receiver, Vec3 origin,
              Vec3 direction, int channels, std::vector<float>& weights, EvaluationScratch& scratch,
              Eigen::RowVectorXf out[3]) {
  TransferScene::Hit hit;
  if (!scene.first_hit(origin, direction, hit)) return false;
  const TransferObject& q = scene.objects()[hit.object];
  // q's back side sends nothing, unless its material is tabulated from below.
  if (!(dot(q.normal(hit.triangle, hit.b1, hit.b2), direction) < 0) && !q.seen_from_below()) return false;
  const std::size_t rows = q.light_basis_size();
  weights.resize(3 * rows);
  q.light_weights(hit.triangle, hit.b1, hit.b2, -1.0 * direction, weights.data(), scratch);
  const std::uint32_t* corner = &q.object->mesh.indices[3 * hit.triangle];
  const double b[3] = {1 - hit.b1 - hit.b2, hit.b1, hit.b2};
  for (int ch = 0; ch < channels; ++ch) {
    // A texel uses only its own clusters' light basis rows: the weights are zero outside
    // one range (one cluster for CTA), and only that range of rows is read.
    const float* k = &weights[ch * rows];
    Eigen::Index first = 0, last = static_cast<Eigen::Index>(rows);
    while (first < last && k[first] == 0) ++first;
    while (last > first && k[last - 1] == 0) --last;
    const Eigen::Map<const Eigen::RowVectorXf> used(k + first, last - first);
    const int from = previous.grey ? 0 : ch;
    out[ch].setZero(previous.objects[hit.object][corner[0]][from].cols());
    for (int j = 0; j < 3; ++j)
      out[ch].noalias() += (static_cast<float>(b[j]) * used) *
                           previous.objects[hit.object][corner[j]][from].middleRows(first, last - first);
    if (!previous.change.empty()) out[ch] = out[ch] * previous.change[hit.object][receiver];
  }
  return true;
}

}  // namespace

RgbTransfer bounce_vertex(const TransferScene& scene, const TransferOrder& previous, std::size_t object, std::size_t v,
                          const std::vector<Vec3>& dirs, std::uint64_t& rays) {
  const TransferObject& t = scene.objects()[object];
  const TransferObject::VertexFrame frame = t.vertex_frame(v, scene.scale());
  const std::size_t rows = t.light_basis_size();
  std::vector<float> basis(rows), weights, u;
  EvaluationScratch scratch;
  std::vector<Eigen::RowVectorXf> w[3];
  Eigen::RowVectorXf light[3];
  const int channels = scene.grey() ? 1 : 3;
  for (const Vec3& d : dirs) {
    const bool above = dot(d, frame.normal) > 0;
    if (!above && !scene.gathers_below(object)) continue;
    ++rays;
    if (!arriving(scene, previous, object, above ? frame.origin : frame.origin_below, d, channels, weights, scratch,
                  light))
      continue;
    t.light_basis(frame.to_tile(d), basis.data());
    u.insert(u.end(), basis.begin(), basis.end());
    for (int ch = 0; ch < channels; ++ch) w[ch].push_back(light[ch]);
  }
  const Eigen::Index lobes = previous.objects[object][0][0].cols(), hits = static_cast<Eigen::Index>(w[0].size());
  const Eigen::Map<const Eigen::MatrixXf> basis_matrix(u.data(), static_cast<Eigen::Index>(rows), hits);
  RgbTransfer out;
  const float solid_angle = static_cast<float>(4 * kPi / dirs.size());
  for (int ch = 0; ch < channels; ++ch) {
    Eigen::MatrixXf arriving_light(hits, lobes);
    for (Eigen::Index h = 0; h < hits; ++h) arriving_light.row(h) = w[ch][static_cast<std::size_t>(h)];
    out[ch] = (basis_matrix * arriving_light) * solid_angle;
  }
  for (int ch = channels; ch < 3; ++ch) out[ch] = out[0];
  return out;
}

}  // namespace brt
