#include "compressor/transfer/direct_transfer.h"

#include <algorithm>
#include <cmath>

namespace brt {
namespace {

using Index = Eigen::Index;
using RowMatrix = SrbfProjector::RowMatrix;

// The vertices that measure the projection's residual: every 16th, or about 256 per object
// where that is fewer. A residual vertex solves and evaluates its fit over every lobe (at the
// level-2 bunny some 80 M multiply-adds, 60 times a vertex's transfer): at every 16th vertex
// that was half the direct stage.
bool measures_residual(const TransferScene& scene, std::size_t object, std::size_t v) {
  const std::size_t n = scene.objects()[object].object->mesh.vertex_count();
  return v % std::max<std::size_t>(16, n / 256) == 0;
}

// Vertex v's sampled function over the lattice directions above its tangent plane (over the
// whole sphere for a material lit from below) that escape. A bi_scale material's is its
// light table times E, E holding each direction's lookup (up to 3 weights: `lookups`,
// `tabulated`); `columns` holds it evaluated (the light basis at each direction) for a
// Lambert object, and where asked.
struct SampledVertex {
  bool tabulated = false;
  std::vector<std::uint32_t> active;
  std::vector<LightBasis::Lookup> lookups;
  std::vector<float> columns;
  std::size_t rows = 0;
  std::uint64_t rays = 0;
  Eigen::Map<const Eigen::MatrixXf> f() const {
    return {columns.data(), static_cast<Index>(rows), static_cast<Index>(active.size())};
  }
};

SampledVertex sample_vertex(const TransferScene& scene, std::size_t object, std::size_t v,
                            const std::vector<Vec3>& dirs, bool tabulated, bool columns) {
  const TransferObject& t = scene.objects()[object];
  const TransferObject::VertexFrame frame = t.vertex_frame(v, scene.scale());
  const LightBasis* table = tabulated ? t.light_table() : nullptr;
  SampledVertex s;
  s.tabulated = table != nullptr;
  s.rows = t.light_basis_size();
  std::vector<float> basis(s.rows);
  for (std::uint32_t k = 0; k < dirs.size(); ++k) {
    const bool above = dot(dirs[k], frame.normal) > 0;
    if (!above && !scene.gathers_below(object)) continue;
    ++s.rays;
    if (!scene.escapes(above ? frame.origin : frame.origin_below, dirs[k])) continue;
    s.active.push_back(k);
    const Vec3 light = frame.to_tile(dirs[k]);
    if (table) s.lookups.push_back(table->lookup(light));
    if (table && !columns) continue;
    t.light_basis(light, basis.data());
    s.columns.insert(s.columns.end(), basis.begin(), basis.end());
  }
  return s;
}

// E times a lattice-indexed matrix: for every active direction a and each of its lookup's
// weights, add(light, a, weight) adds weight times a's row into the row of that tabulated
// light. Returns E's nonzeros.
template <typename Add>
std::uint64_t add_lookups(const SampledVertex& s, Add add) {
  std::uint64_t nonzeros = 0;
  for (std::size_t a = 0; a < s.active.size(); ++a)
    for (int k = 0; k < 3; ++k)
      if (s.lookups[a].weight[k] > 0) {
        add(static_cast<Index>(s.lookups[a].index[k]), a, static_cast<float>(s.lookups[a].weight[k]));
        ++nonzeros;
      }
  return nonzeros;
}

// Every lobe's integral: f K (4 pi / N) at the active directions.
DirectVertex integrals(const SampledVertex& s, const TransferObject& t, const SrbfProjector& projector) {
  DirectVertex r;
  r.rays = s.rays;
  if (!s.tabulated) {
    r.inner = projector.inner_active(s.f(), s.active);
    r.multiply_adds = s.rows * projector.kernel_entries(s.active);
    return r;
  }
  // f K = table (E K): the lookups' few weights meet the kernel, then one product with the table.
  const Eigen::MatrixXf& table = t.light_rows;
  RowMatrix ek = RowMatrix::Zero(table.cols(), static_cast<Index>(projector.lobe_count()));
  const SrbfProjector::Kernel& kernel = projector.kernel();
  const float solid_angle = projector.solid_angle();
  std::uint64_t scatter = 0;
  add_lookups(s, [&](Index light, std::size_t a, float weight) {
    for (SrbfProjector::Kernel::InnerIterator it(kernel, static_cast<Index>(s.active[a])); it; ++it, ++scatter)
      ek(light, it.col()) += weight * solid_angle * it.value();
  });
  r.inner.noalias() = table * ek;
  r.multiply_adds = scatter + std::uint64_t(r.inner.size()) * std::uint64_t(table.cols());
  return r;
}

// The projection's residual over the active directions (the fit's small leakage into the
// others is not counted: the error measures how well each sampled row is represented).
void measure_residual(const SampledVertex& s, const SrbfProjector& projector, const Eigen::MatrixXf& inner,
                      DirectVertex& r) {
  const Eigen::MatrixXf fit = projector.evaluate_active(inner * projector.inverse_gram(), s.active);
  r.norm2 = s.f().squaredNorm();
  r.residual2 = (s.f() - fit).squaredNorm();
}

}  // namespace

DirectVertex direct_vertex(const TransferScene& scene, std::size_t object, std::size_t v,
                           const SrbfProjector& projector, DirectPath path) {
  const bool residual = measures_residual(scene, object, v);
  const SampledVertex s =
      sample_vertex(scene, object, v, projector.directions(), path == DirectPath::tabulated, residual);
  DirectVertex r = integrals(s, scene.objects()[object], projector);
  if (residual) measure_residual(s, projector, r.inner, r);
  return r;
}

DirectVertex direct_vertex(const TransferScene& scene, std::size_t object, std::size_t v,
                           const SrbfProjector& projector, const FoldedBasis& basis) {
  if (measures_residual(scene, object, v)) {  // through every lobe, for the residual
    DirectVertex r = direct_vertex(scene, object, v, projector);
    r.inner = r.inner * basis.basis;
    r.multiply_adds += std::uint64_t(r.inner.size()) * std::uint64_t(basis.basis.rows());
    return r;
  }
  const TransferObject& t = scene.objects()[object];
  const SampledVertex s = sample_vertex(scene, object, v, projector.directions(), true, false);
  const Index rank = basis.kernel.cols();
  DirectVertex r;
  r.rays = s.rays;
  if (s.tabulated) {  // table (E (K W)): one rank-wide row per lookup weight, then the table
    const Eigen::MatrixXf& table = t.light_rows;
    RowMatrix ekw = RowMatrix::Zero(table.cols(), rank);
    const std::uint64_t nonzeros = add_lookups(s, [&](Index light, std::size_t a, float weight) {
      ekw.row(light) += weight * basis.kernel.row(static_cast<Index>(s.active[a]));
    });
    r.inner.noalias() = table * ekw;
    r.multiply_adds = nonzeros * std::uint64_t(rank) + std::uint64_t(r.inner.size()) * std::uint64_t(table.cols());
    return r;
  }
  RowMatrix rows(static_cast<Index>(s.active.size()), rank);
  for (std::size_t a = 0; a < s.active.size(); ++a)
    rows.row(static_cast<Index>(a)) = basis.kernel.row(static_cast<Index>(s.active[a]));
  r.inner.noalias() = s.f() * rows;
  r.multiply_adds = std::uint64_t(r.inner.size()) * s.active.size();
  return r;
}

}  // namespace brt
