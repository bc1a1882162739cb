#include "bench/embree_baseline.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/math/constants.h"
#include "core/trace/sampler.h"

namespace brt {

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
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (hits == 0) std::printf("    warning: no baseline ray hit anything\n");
  return static_cast<double>(rays) / t;
}

}  // namespace brt
