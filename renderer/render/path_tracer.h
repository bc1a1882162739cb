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

// How a camera ray's path ends, as far as shade_camera_packet decided it.
enum class CameraLane : std::uint8_t {
  open,    // not on a plugin surface that shades itself: trace_camera_path_end decides
  shaded,  // its radiance is given
  layers,  // on such a surface covering part of its pixel: the whole path (trace_path)
};
// The camera rays of a packet whose paths end on a plugin surface that shades itself and
// covers its whole pixel: shaded together per plugin instance (ABI 1.7 shade_hits, so the
// plugin's shadow rays go to the host as one batch), their radiance in L[i], as
// trace_camera_path_end would give them one by one. lane[i] says what was decided.
void shade_camera_packet(const PathContext& context, const Vec3* directions, const SurfaceHit* hits,
                         const bool* found, int lanes, Rgb* L, CameraLane* lane, std::uint64_t& rays);

// A camera ray's radiance when its path ends at the primary hit (`hit`, null for a miss):
// the environment, a plugin surface that shades itself and covers its whole pixel, or
// with max_depth 1 what any hit emits — what trace_path gives there, bit for bit, without
// its per-path setup (most pixels of a BRT frame, every pixel of camera rays alone).
// False, and nothing counted, when the path goes on: call trace_path.
bool trace_camera_path_end(const PathContext& context, Vec3 direction, const SurfaceHit* hit, std::uint64_t& rays,
                           Rgb& radiance);

// Radiance arriving at `origin` from `direction`; `rays` counts every ray cast (a given
// primary hit's ray too).
Rgb trace_path(const PathContext& context, Vec3 origin, Vec3 direction, Sampler& sampler, std::uint64_t& rays,
               const PrimaryHit* primary_hit = nullptr);

}  // namespace brt
