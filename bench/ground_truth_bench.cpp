// Explicit-geometry ground truth of the bi-scale scenes (spec Table 9.4): triangles, build
// time and memory of the shell mapping, path-tracer rays/s against plain Embree on the same
// geometry (same run, bench/embree_baseline.h), and the samples per pixel (and time) a
// ground truth needs for a relative error below 1 %, estimated from the per-pixel variance
// of a short render: relative error(N) = sqrt(sum variance of the mean / sum mean^2) falls
// as 1/sqrt(N).
//   brt_ground_truth_bench [--spp N] [SCENE.json ...]   (default: the four Table 9.4 scenes;
//   build their assets first: bash scripts/build-scenes.sh --no-brt)
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "bench/embree_baseline.h"
#include "core/util/progress.h"
#include "renderer/bi_scale/ground_truth.h"
#include "renderer/render/render_loop.h"

namespace brt {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Resident and peak resident memory of this process, MiB (/proc/self/status).
double memory_mib(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(field, 0) == 0) return std::stod(line.substr(std::strlen(field))) / 1024;
  return 0;
}

void run(const std::string& path, int spp) {
  const double rss0 = memory_mib("VmRSS:");
  const auto load = std::chrono::steady_clock::now();
  Scene scene = load_scene(path);
  std::size_t triangles = 0;
  double mapping = 0;
  for (const GroundTruthObject& g : expand_ground_truth(scene)) {
    std::printf("  %-12s %zu macro triangles x %zu tile triangles, %.1f tiles across -> %zu triangles, %.2f s\n",
                g.name.c_str(), g.macro_triangles, g.tile_triangles, g.tiles_across, g.triangles, g.seconds);
    triangles += g.triangles;
    mapping += g.seconds;
  }
  const auto bvh = std::chrono::steady_clock::now();
  const RenderScene geometry(scene, {});
  const double bvh_seconds = seconds_since(bvh), build_seconds = seconds_since(load);
  const double rss1 = memory_mib("VmRSS:");
  const EnvironmentLight environment(scene.environment);
  const LightSet lights(scene, environment);
  const PathContext context{geometry, lights, environment, scene.integrator};
  const RenderResult r = render_image(context, scene.camera, {spp, 0, 1});
  const double pt = static_cast<double>(r.rays) / r.seconds;
  const double raw = raw_rays_per_second(geometry, scene.camera, r.rays);
  double variance = 0, signal = 0;
  for (std::size_t i = 0; i < r.mean.rgb.size(); ++i) {
    variance += r.variance.rgb[i];
    signal += double(r.mean.rgb[i]) * r.mean.rgb[i];
  }
  const double error = std::sqrt(variance / signal), needed = spp * (error / 0.01) * (error / 0.01);
  std::printf(
      "%s: %zu ground-truth triangles; shell mapping %.2f s, Embree build %.2f s, load to ready %.2f s; "
      "memory +%.0f MiB (peak %.0f MiB)\n",
      path.c_str(), triangles, mapping, bvh_seconds, build_seconds, rss1 - rss0, memory_mib("VmHWM:"));
  std::printf("  %dx%d at %d spp: %.2f s, path tracer %.2f Mrays/s, raw Embree %.2f Mrays/s, ratio %.2f\n",
              scene.camera.width, scene.camera.height, spp, r.seconds, pt * 1e-6, raw * 1e-6, pt / raw);
  std::printf("  relative error at %d spp %.4f -> %.0f spp for 1 %% (about %.0f s on %d threads)\n", spp, error,
              std::ceil(needed), needed * r.seconds / spp, omp_get_max_threads());
}

}  // namespace
}  // namespace brt

int main(int argc, char** argv) {
  brt::Progress::set_enabled(false);
  int spp = 8;
  std::vector<std::string> scenes;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--spp") == 0 && i + 1 < argc)
      spp = std::atoi(argv[++i]);
    else
      scenes.emplace_back(argv[i]);
  }
  if (scenes.empty())
    for (const char* s : {"bunny_sponge", "bunny_plane", "cloth_wool", "teapot_roughhole"})
      scenes.push_back(std::string(BRT_SOURCE_DIR) + "/scenes/" + s + ".json");
  std::printf("threads: %d\n", omp_get_max_threads());
  try {
    for (const std::string& s : scenes) brt::run(s, std::max(spp, 1));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "brt_ground_truth_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
