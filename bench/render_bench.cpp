// Path-tracer throughput against plain Embree ray casting on the same scene, same run,
// same threads. The baseline casts incoherent rays (origins uniform in the scene's bounding
// box clipped to a cube around the camera's look-at point with half-size |eye - look_at|,
// directions uniform on the sphere) with rtcIntersect1 and no shading; the path tracer's rays include camera, bounce
// and shadow rays with all shading, sampling and accumulation. Target: ratio >= 0.5.
//   brt_render_bench [SCENE.json ...]   (default: scenes/cornell_box.json, scenes/bunny_sky.json)
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/math/constants.h"
#include "core/trace/sampler.h"
#include "core/util/progress.h"
#include "renderer/render/render_loop.h"

namespace brt {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

double raw_rays_per_second(const RenderScene& geometry, const Camera& camera, std::uint64_t rays) {
  const double half = length(camera.eye - camera.look_at);
  Bounds box;
  for (const SceneObject& o : geometry.scene().objects) {
    const Bounds b = bounds_of(o.mesh);
    box.lo = {std::min(box.lo.x, b.lo.x), std::min(box.lo.y, b.lo.y), std::min(box.lo.z, b.lo.z)};
    box.hi = {std::max(box.hi.x, b.hi.x), std::max(box.hi.y, b.hi.y), std::max(box.hi.z, b.hi.z)};
  }
  const Vec3 c = camera.look_at;
  const Vec3 lo{std::max(box.lo.x, c.x - half), std::max(box.lo.y, c.y - half), std::max(box.lo.z, c.z - half)};
  const Vec3 hi{std::min(box.hi.x, c.x + half), std::min(box.hi.y, c.y + half), std::min(box.hi.z, c.z + half)};
  const RTCScene scene = geometry.embree_scene();
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t hits = 0;
#pragma omp parallel for schedule(static) reduction(+ : hits)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(rays); ++i) {
    Sampler s(99, static_cast<std::uint64_t>(i), 0);
    const double z = 1 - 2 * s.next(), r = std::sqrt(std::max(0.0, 1 - z * z)), phi = kTwoPi * s.next();
    RTCRayHit rh{};
    rh.ray.org_x = static_cast<float>(lo.x + (hi.x - lo.x) * s.next());
    rh.ray.org_y = static_cast<float>(lo.y + (hi.y - lo.y) * s.next());
    rh.ray.org_z = static_cast<float>(lo.z + (hi.z - lo.z) * s.next());
    rh.ray.dir_x = static_cast<float>(r * std::cos(phi));
    rh.ray.dir_y = static_cast<float>(z);
    rh.ray.dir_z = static_cast<float>(r * std::sin(phi));
    rh.ray.tfar = INFINITY;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(scene, &context, &rh);
    hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  }
  const double t = seconds_since(start);
  if (hits == 0) std::printf("    warning: no baseline ray hit anything\n");
  return static_cast<double>(rays) / t;
}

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
