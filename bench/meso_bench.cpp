// Meso-structure pipeline at full size: simulate the procedural sponge at 81 x 81
// directions (bonn81), 64^2 texels, 16 spp, 3 bounces; then compress its BTF with N-SVD,
// CTA (16 view clusters) and K-CTA (K = 2). Baselines timed in the same run: for the
// simulation, casting one unshaded ray per texel sample (the rays a simulation must at least
// trace); for compression, one pass over the data (the Gram matrix of the view mode).
//   brt_meso_bench [--small]   (--small: icosa:1 directions, 32^2 texels, 4 spp)
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "compressor/dataset/dataset.h"
#include "compressor/meso/periodic_tracer.h"
#include "compressor/meso/simulate.h"
#include "compressor/tensor/compress.h"
#include "compressor/tensor/model_error.h"
#include "core/tensor/clustered_tucker.h"
#include "core/tensor/tensor_ops.h"
#include "core/trace/sampler.h"
#include "core/util/progress.h"

namespace brt {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The view rays of the whole simulation, traced once each without shading.
double primary_rays_seconds(const MesoTile& tile, const SimulationOptions& o) {
  const PeriodicTracer tracer(tile.mesh);
  const auto start = std::chrono::steady_clock::now();
  const long long per_view = static_cast<long long>(o.resolution) * o.resolution * o.spp * o.lights.size();
  long long hits = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : hits)
  for (long long k = 0; k < static_cast<long long>(o.views.size()) * per_view; ++k) {
    Sampler s(3, static_cast<std::uint64_t>(k), 0);
    TileHit hit;
    hits += tracer.intersect({s.next(), tracer.top(), s.next()}, -o.views[k / per_view].vector, hit);
  }
  const double seconds = seconds_since(start);
  std::printf("baseline: %.0f %% of the view rays hit the structure\n",
              100.0 * static_cast<double>(hits) / (static_cast<double>(o.views.size()) * per_view));
  return seconds;
}

}  // namespace
}  // namespace brt

int main(int argc, char** argv) {
  using namespace brt;
  const bool small = argc > 1 && std::strcmp(argv[1], "--small") == 0;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // lines appear as they are measured, even into a file
  Progress::set_enabled(false);
  SimulationOptions o;
  o.lights = direction_set(small ? "icosa:1" : "bonn81", "--lights");
  o.views = direction_set(small ? "icosa:1" : "bonn81", "--views");
  o.resolution = small ? 32 : 64;
  o.spp = small ? 4 : 16;
  o.bounces = 3;
  MesoTile tile;
  auto t0 = std::chrono::steady_clock::now();
  tile.mesh = procedural_tile("sponge", {});
  const double mesh_s = seconds_since(t0);
  std::printf("threads %d; sponge tile: %zu triangles, meshed in %.2f s\n", omp_get_max_threads(),
              tile.mesh.triangle_count(), mesh_s);
  const double baseline = primary_rays_seconds(tile, o);
  t0 = std::chrono::steady_clock::now();
  const MesoDataset d = simulate(tile, o);
  const double sim_s = seconds_since(t0);
  const double paths = double(o.views.size()) * o.lights.size() * o.resolution * o.resolution * o.spp;
  std::printf(
      "simulation %zu x %zu directions, %d^2 texels, %d spp, %d bounces: %.1f s (%.2f M paths/s), "
      "%.1fx the unshaded view rays (%.1f s)\n",
      o.lights.size(), o.views.size(), o.resolution, o.spp, o.bounces, sim_s, paths / sim_s * 1e-6, sim_s / baseline,
      baseline);
  const Tensor x = btf_tensor(d);
  t0 = std::chrono::steady_clock::now();
  const Eigen::MatrixXd gram = mode_gram(x, 1);
  const double pass_s = seconds_since(t0);
  std::printf("BTF tensor %zux%zux%zux%zux3 (%.0f MB); one data pass %.2f s (trace %.3g)\n", x.shape()[0], x.shape()[1],
              x.shape()[2], x.shape()[3], x.size() * 4e-6, pass_s, gram.trace());
  std::printf("| method | ranks | fit s | / data pass | rel. error | ratio |\n|---|---|---|---|---|---|\n");
  TuckerOptions tucker;
  tucker.ranks = {16, 16, 16, 16, 3};
  tucker.max_iterations = 20;
  for (const char* method : {"nsvd", "cta", "kcta"}) {
    t0 = std::chrono::steady_clock::now();
    CompressionSettings settings;
    settings.method = method;
    settings.tucker = tucker;
    settings.mode = 1;
    settings.clusters = 16;
    const ClusteredTucker m = compress_tensor(x, settings).model;
    const double fit_s = seconds_since(t0);
    std::printf("| %s | 16,16,16,16,3 | %.1f | %.1fx | %.4f | %.1f:1 |\n", method, fit_s, fit_s / pass_s,
                model_error(x, m).relative, double(x.size() * 4) / model_bytes(m));
  }
  return 0;
}
