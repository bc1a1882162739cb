#pragma once
// The baseline the renderer benchmarks measure against, in the same run: plain Embree ray
// casting over the render scene's own geometry, no shading. Incoherent rays: origins
// uniform in the scene's bounding box clipped to a cube of half-size |eye - look_at|
// around look_at, directions uniform on the sphere, rtcIntersect1.
#include <cstdint>

#include "renderer/render/render_scene.h"

namespace brt {

double raw_rays_per_second(const RenderScene& geometry, const Camera& camera, std::uint64_t rays);

}  // namespace brt
