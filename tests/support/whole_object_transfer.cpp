#include "tests/support/whole_object_transfer.h"

#include <cmath>

#include "core/sphere/fibonacci.h"
#include "core/util/parallel.h"
#include "core/util/progress.h"

namespace brt {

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

TransferOrder direct_order(const TransferScene& scene, const SrbfProjector& projector, double* projection_error,
                           std::uint64_t* rays) {
  TransferOrder order;
  double norm_weighted = 0, count = 0;
  for (std::size_t o = 0; o < scene.objects().size(); ++o) {
    DirectTransfer d = direct_transfer(scene, o, projector);
    norm_weighted += d.projection_error * static_cast<double>(d.vertices.size());
    count += static_cast<double>(d.vertices.size());
    if (rays) *rays += d.rays;
    std::vector<RgbTransfer> vertices;
    vertices.reserve(d.vertices.size());
    for (const Eigen::MatrixXf& m : d.vertices) {
      const Eigen::MatrixXf stored = m.transpose();  // an order holds lobes x rows
      vertices.push_back({stored, stored, stored});
    }
    order.objects.push_back(std::move(vertices));
  }
  if (projection_error) *projection_error = count > 0 ? norm_weighted / count : 0;
  return order;
}

TransferOrder bounce_order(const TransferScene& scene, const TransferOrder& previous, int directions,
                           std::uint64_t* rays) {
  const std::vector<Vec3> dirs = fibonacci_sphere(directions);
  TransferOrder order;
  for (std::size_t o = 0; o < scene.objects().size(); ++o) {
    const TransferObject& t = scene.objects()[o];
    const std::size_t n = t.object->mesh.vertex_count();
    std::vector<RgbTransfer> vertices(n);
    std::vector<std::uint64_t> counts(n, 0);
    Progress progress("bounce transfer of '" + t.object->name + "'", n);
    WorkerErrors errors;
#pragma omp parallel for schedule(dynamic, 16)
    for (std::size_t v = 0; v < n; ++v)
      errors.run(v, [&] {
        const Eigen::Index rows = Eigen::Index(t.light_basis_size()), lobes = previous.objects[o][0][0].rows();
        std::vector<float> out(3 * std::size_t(rows * lobes));
        bounce_vertex(scene, previous, o, v, dirs, out.data(), counts[v]);
        for (int ch = 0; ch < 3; ++ch)  // an order holds lobes x rows
          vertices[v][ch] = Eigen::Map<const Eigen::MatrixXf>(out.data() + ch * rows * lobes, rows, lobes).transpose();
        progress.advance();
      });
    errors.rethrow();
    progress.finish();
    if (rays)
      for (std::uint64_t c : counts) *rays += c;
    order.objects.push_back(std::move(vertices));
  }
  order.change = previous.change;
  return order;
}

}  // namespace brt
