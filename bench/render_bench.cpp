// Path-tracer throughput against plain Embree ray casting on the same scene, same run,
// same threads (bench/embree_baseline.h); the path tracer's rays include camera, bounce
// and shadow rays with all shading, sampling and accumulation. Target: ratio >= 0.5.
//   brt_render_bench [SCENE.json ...]   (default: scenes/cornell_box.json, scenes/bunny_sky.json)
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/embree_baseline.h"
#include "core/math/constants.h"
#include "core/trace/sampler.h"
#include "core/util/progress.h"
#include "renderer/render/render_loop.h"

namespace brt {
namespace {

void run(const std::string& path) {
  const Scene scene = load_scene(path);
  const RenderScene geometry(scene, {});
  const EnvironmentLight environment(scene.environment);
  const LightSet lights(scene, environment);
  const PathContext context{geometry, lights, environment, scene.integrator};
  render_image(context, scene.camera, {2, 0, 1});  // warm-up: caches, page faults
  // Best of three for both, alternating, so that a busy moment of the machine hits neither.
  RenderResult r;
  double pt = 0, raw = 0;
  for (int repeat = 0; repeat < 3; ++repeat) {
    RenderResult run = render_image(context, scene.camera, {32, 0, 1});
    if (static_cast<double>(run.rays) / run.seconds > pt) {
      pt = static_cast<double>(run.rays) / run.seconds;
      r = std::move(run);
    }
    raw = std::max(raw, raw_rays_per_second(geometry, scene.camera, r.rays));
  }
  std::printf(
      "%-28s %dx%d 32 spp: path tracer %.2f Mrays/s (%.2f s), raw Embree %.2f Mrays/s, ratio %.2f (best of 3)\n",
      path.c_str(), scene.camera.width, scene.camera.height, pt * 1e-6, r.seconds, raw * 1e-6, pt / raw);
}

}  // namespace
}  // namespace brt

int main(int argc, char** argv) {
  brt::Progress::set_enabled(false);
  std::vector<std::string> scenes(argv + 1, argv + argc);
  if (scenes.empty()) scenes = {BRT_SOURCE_DIR "/scenes/cornell_box.json", BRT_SOURCE_DIR "/scenes/bunny_sky.json"};
  std::printf("threads: %d\n", omp_get_max_threads());
  try {
    for (const std::string& s : scenes) brt::run(s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "brt_render_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
