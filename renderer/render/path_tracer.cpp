#include "renderer/render/path_tracer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/trace/ray_offset.h"
#include "renderer/render/surface_scattering.h"

namespace brt {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kMaxLayers = 4;  // partly covering plugin surfaces a camera ray blends before taking one as opaque

double power_heuristic(double a, double b) { return a * a / (a * a + b * b); }

// The plugin of a hit's material when it shades the surface itself (it does its own
// lighting: the path ends there), else null.
const PluginInstance* self_shading(const RenderScene& geometry, const SurfaceHit& hit) {
  const PluginInstance* plugin =
      hit.material->kind == Material::Kind::plugin ? geometry.plugin_of(hit.material_index) : nullptr;
  return plugin && !plugin->surface_model() ? plugin : nullptr;
}

// The surface model of a hit's plugin material (ABI 1.2), or null for the host's BSDF.
const PluginInstance* surface_model(const RenderScene& geometry, const SurfaceHit& hit) {
  const PluginInstance* plugin =
      hit.material->kind == Material::Kind::plugin ? geometry.plugin_of(hit.material_index) : nullptr;
  return plugin && plugin->surface_model() ? plugin : nullptr;
}

// What a hit emits towards a ray along `direction` (front side only).
Rgb emitted(const SurfaceHit& hit, Vec3 direction) {
  const Rgb& e = hit.material->emission;
  return max_component(e) > 0 && dot(hit.geometric_normal, direction) < 0 ? e : Rgb{};
}

// A plugin surface's own radiance towards the ray, and in `alpha` the fraction of its pixel
// it covers (ABI 1.3): below 1 only for a camera ray that may still blend layers.
Rgb plugin_radiance(const RenderScene& geometry, const PluginInstance& plugin, const SurfaceHit& hit, Vec3 direction,
                    brt_ray_kind kind, double travelled, bool may_blend, double& alpha) {
  const brt_hit h = geometry.plugin_hit(hit, direction, kind, travelled);
  const float view[3] = {-h.ray_direction[0], -h.ray_direction[1], -h.ray_direction[2]};
  float out[3] = {0, 0, 0};
  plugin.shade(h, view, out);
  alpha = kind == BRT_RAY_CAMERA && may_blend ? plugin.coverage(h) : 1.0;
  return {out[0], out[1], out[2]};
}

// A path being traced: where its next ray starts and what it has gathered.
struct Path {
  Vec3 origin, direction;
  Rgb radiance{}, throughput{1, 1, 1};
  double previous_bsdf_pdf = 0;
  bool primary = true;
  brt_ray_kind kind = BRT_RAY_CAMERA;
  double travelled = 0;  // a camera ray's length before `origin`, behind layers (the footprint grows with it)
};

// The surface the path's ray scatters at next, or null when the path ends on this ray (it
// leaves the scene, or ends on a surface that shades itself). A camera ray goes on behind
// partly covering surfaces that shade themselves (ABI 1.3), at most kMaxLayers of them:
// each adds its covered part of its radiance and passes the rest of the throughput on, as
// an intersection skipped rather than a path vertex.
const SurfaceHit* next_surface(const PathContext& c, Path& path, const PrimaryHit*& primary_hit, SurfaceHit& traced,
                               std::uint64_t& rays) {
  path.travelled = 0;
  for (int layers = 0;; ++layers) {
    ++rays;
    const SurfaceHit* found = nullptr;
    if (primary_hit) {
      found = primary_hit->hit;
      if (found && found->partial) {  // the path goes on from it: every field
        traced = *found;
        c.geometry.complete(traced);
        found = &traced;
      }
      primary_hit = nullptr;
    } else if (c.geometry.intersect(path.origin, path.direction, kInfinity, path.kind, traced, path.travelled)) {
      found = &traced;
    }
    if (!found) {
      if (!c.environment.black()) {
        double pdf;
        const Rgb le = c.environment.evaluate(path.direction, pdf);
        const double w =
            path.primary ? 1.0 : power_heuristic(path.previous_bsdf_pdf, pdf * c.lights.environment_choice());
        path.radiance += w * (path.throughput * le);
      }
      return nullptr;
    }
    const PluginInstance* plugin = self_shading(c.geometry, *found);
    if (!plugin) return found;
    double alpha;
    const Rgb own = plugin_radiance(c.geometry, *plugin, *found, path.direction, path.kind, path.travelled,
                                    layers < kMaxLayers, alpha);
    path.radiance += alpha * (path.throughput * own);
    if (alpha >= 1) return nullptr;
    path.throughput = (1 - alpha) * path.throughput;
    const Vec3 ng = found->geometric_normal;
    path.origin = offset_ray_origin(found->position, dot(ng, path.direction) > 0 ? ng : -1.0 * ng, c.geometry.scale());
    path.travelled += found->distance;
  }
}

// Next-event estimation at a vertex: one light sample, weighted against BSDF sampling.
void sample_light(const PathContext& c, const SurfaceHit& hit, const SurfaceScattering& scattering, Sampler& sampler,
                  Path& path, std::uint64_t& rays) {
  const double u[3] = {sampler.next(), sampler.next(), sampler.next()};
  const LightSample ls = c.lights.sample(hit.position, u);
  Vec3 from;
  if (!(ls.pdf > 0 && max_component(ls.value) > 0 && scattering.reaches(ls.direction, from))) return;
  const Rgb f = scattering.eval(ls.direction);
  if (!(max_component(f) > 0)) return;
  ++rays;
  const double t_max = std::isinf(ls.distance) ? kInfinity : ls.distance * (1 - 1e-4);
  if (c.geometry.occluded(from, ls.direction, t_max)) return;
  const double w = ls.delta ? 1.0 : power_heuristic(ls.pdf, scattering.pdf(ls.direction));
  path.radiance += (w / ls.pdf) * (path.throughput * f * ls.value);
}

}  // namespace

void shade_camera_packet(const PathContext& c, const Vec3* directions, const SurfaceHit* hits, const bool* found,
                         int lanes, Rgb* L, CameraLane* lane, std::uint64_t& rays) {
  constexpr int kMost = RenderScene::kPacket;
  const PluginInstance* plugin[kMost] = {};
  brt_hit h[kMost];
  float views[3 * kMost], radiance[3 * kMost];
  for (int i = 0; i < lanes && i < kMost; ++i) {
    lane[i] = CameraLane::open;
    if (!found[i] || !(plugin[i] = self_shading(c.geometry, hits[i]))) continue;
    h[i] = c.geometry.plugin_hit(hits[i], directions[i], BRT_RAY_CAMERA, 0);
    if (plugin[i]->coverage(h[i]) < 1) {  // layers to blend: the whole path
      lane[i] = CameraLane::layers;
      plugin[i] = nullptr;
    }
  }
  for (int first = 0; first < lanes && first < kMost; ++first) {
    if (!plugin[first] || lane[first] == CameraLane::shaded) continue;
    const brt_hit* batch[kMost];
    int of[kMost];
    std::uint32_t n = 0;
    for (int i = first; i < lanes && i < kMost; ++i)
      if (plugin[i] == plugin[first] && lane[i] != CameraLane::shaded) {
        batch[n] = &h[i];
        for (int k = 0; k < 3; ++k) views[3 * n + k] = -h[i].ray_direction[k];
        of[n++] = i;
      }
    plugin[first]->shade(batch, n, views, radiance);
    for (std::uint32_t j = 0; j < n; ++j) {
      L[of[j]] = {radiance[3 * j], radiance[3 * j + 1], radiance[3 * j + 2]};
      lane[of[j]] = CameraLane::shaded;
      ++rays;
    }
  }
}

bool trace_camera_path_end(const PathContext& c, Vec3 direction, const SurfaceHit* hit, std::uint64_t& rays,
                           Rgb& radiance) {
  if (!hit) {
    radiance = c.environment.black() ? Rgb{} : c.environment.radiance(direction);
  } else if (const PluginInstance* plugin = self_shading(c.geometry, *hit)) {
    double alpha;
    radiance = plugin_radiance(c.geometry, *plugin, *hit, direction, BRT_RAY_CAMERA, 0, true, alpha);
    if (alpha < 1) return false;  // layers to blend: the whole path
  } else {
    if (c.integrator.max_depth > 1) return false;
    radiance = emitted(*hit, direction);  // a path of one vertex
  }
  ++rays;
  return true;
}

Rgb trace_path(const PathContext& c, Vec3 origin, Vec3 direction, Sampler& sampler, std::uint64_t& rays,
               const PrimaryHit* primary_hit) {
  // The last segment of a path only gathers light a ray can find (emitters, the
  // environment, plugin surfaces, which shade themselves): with delta lights alone it would
  // be a wasted ray per path.
  const bool last_segment_finds_light = c.lights.reachable_by_rays() || c.geometry.has_plugins();
  Path path{origin, direction};
  // One hit record per thread, filled by every traced ray: zeroing a fresh one per path
  // (a 128-byte `rep stos`) was a sixth of a camera-ray frame, whose hits come from packets.
  thread_local SurfaceHit traced;
  for (int vertex = 1;; ++vertex) {
    const SurfaceHit* found = next_surface(c, path, primary_hit, traced, rays);
    if (!found) break;
    const SurfaceHit& hit = *found;
    const Rgb emission = emitted(hit, path.direction);
    if (max_component(emission) > 0) {
      const double w =
          path.primary ? 1.0 : power_heuristic(path.previous_bsdf_pdf, c.lights.emitter_pdf(hit, path.origin));
      path.radiance += w * (path.throughput * emission);
    }
    if (vertex >= c.integrator.max_depth || hit.material->kind == Material::Kind::emitter) break;

    const SurfaceScattering scattering(c.geometry, hit, surface_model(c.geometry, hit), path.direction, path.kind,
                                       path.travelled);
    if (!c.lights.empty()) sample_light(c, hit, scattering, sampler, path, rays);
    if (vertex + 1 >= c.integrator.max_depth && !last_segment_finds_light) break;
    const double u[3] = {sampler.next(), sampler.next(), sampler.next()};
    Rgb weight;
    if (!scattering.sample(u, path.direction, weight, path.previous_bsdf_pdf)) break;
    if (!scattering.reaches(path.direction, path.origin)) break;
    path.throughput = path.throughput * weight;
    path.primary = false;
    path.kind = BRT_RAY_INDIRECT;
    if (vertex >= c.integrator.rr_depth) {
      const double keep = std::min(0.95, max_component(path.throughput));
      if (sampler.next() >= keep) break;
      path.throughput = (1.0 / keep) * path.throughput;
    }
  }
  return path.radiance;
}

}  // namespace brt
