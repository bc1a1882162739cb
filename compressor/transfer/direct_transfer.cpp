#include "compressor/transfer/direct_transfer.h"

#include <cmath>

namespace brt {

constexpr std::size_t kErrorEvery = 16;

// Vertex v's sampled function: one column per lattice direction above its tangent plane
// (over the whole sphere for a material lit from below) that escapes.
DirectVertex direct_vertex(const TransferScene& scene, std::size_t object, std::size_t v,
                           const SrbfProjector& projector) {
  const TransferObject& t = scene.objects()[object];
  const TransferObject::VertexFrame frame = t.vertex_frame(v, scene.scale());
  const std::size_t rows = t.light_basis_size();
  std::vector<std::uint32_t> active;
  std::vector<float> columns;
  std::vector<float> basis(rows);
  DirectVertex r;
  const std::vector<Vec3>& dirs = projector.directions();
  for (std::uint32_t k = 0; k < dirs.size(); ++k) {
    const bool above = dot(dirs[k], frame.normal) > 0;
    if (!above && !scene.gathers_below(object)) continue;
    ++r.rays;
    if (!scene.escapes(above ? frame.origin : frame.origin_below, dirs[k])) continue;
    t.light_basis(frame.to_tile(dirs[k]), basis.data());
    active.push_back(k);
    columns.insert(columns.end(), basis.begin(), basis.end());
  }
  const Eigen::Map<const Eigen::MatrixXf> f(columns.data(), static_cast<Eigen::Index>(rows),
                                            static_cast<Eigen::Index>(active.size()));
  r.inner = projector.inner_active(f, active);
  // Residual over the active directions (the fit's small leakage into the others is not
  // counted: the error measures how well each sampled row is represented), on every 16th
  // vertex: solving for and evaluating the fit costs more than the integrals.
  if (v % kErrorEvery != 0) return r;
  const Eigen::MatrixXf fit = projector.evaluate_active(r.inner * projector.inverse_gram(), active);
  r.norm2 = f.squaredNorm();
  r.residual2 = (f - fit).squaredNorm();
  return r;
}

}  // namespace brt
