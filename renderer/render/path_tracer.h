#pragma once
// Unidirectional path tracing with next-event estimation and multiple importance sampling
// (power heuristic) between light sampling and BSDF sampling, Russian roulette from
// Integrator::rr_depth, and at most Integrator::max_depth path vertices.
#include <cstdint>

#include "core/trace/sampler.h"
#include "renderer/render/light_set.h"
#include "renderer/render/render_scene.h"

namespace brt {

struct PathContext {
  const RenderScene& geometry;
  const LightSet& lights;
  const EnvironmentLight& environment;
  Integrator integrator;
};

// What the first ray of a path found when it was traced beforehand (in a camera packet).
struct PrimaryHit {
  const SurfaceHit* hit = nullptr;  // null: the ray left the scene
};

// Radiance arriving at `origin` from `direction`; `rays` counts every ray cast (a given
// primary hit's ray too).
Rgb trace_path(const PathContext& context, Vec3 origin, Vec3 direction, Sampler& sampler, std::uint64_t& rays,
               const PrimaryHit* primary_hit = nullptr);

}  // namespace brt
