#include "compressor/transfer/direct_transfer.h"

#include <cmath>

#include "core/util/parallel.h"
#include "core/util/progress.h"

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

DirectTransfer direct_transfer(const TransferScene& scene, std::size_t object, const SrbfProjector& projector) {
  const TransferObject& t = scene.objects()[object];
  const std::size_t n = t.object->mesh.vertex_count();
  DirectTransfer out;
  out.vertices.resize(n);
  std::vector<DirectVertex> results(n);
  Progress progress("direct transfer of '" + t.object->name + "'", n);
  WorkerErrors errors;
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t v = 0; v < n; ++v)
    errors.run(v, [&] {
      results[v] = direct_vertex(scene, object, v, projector);
      progress.advance();
    });
  errors.rethrow();
  progress.finish();
  double norm2 = 0, residual2 = 0;
  for (std::size_t v = 0; v < n; ++v) {  // in vertex order: the same sums at any thread count
    out.vertices[v] = results[v].inner * projector.inverse_gram();
    norm2 += results[v].norm2;
    residual2 += results[v].residual2;
    out.rays += results[v].rays;
  }
  out.projection_error = norm2 > 0 ? std::sqrt(residual2 / norm2) : 0;
  return out;
}

}  // namespace brt
