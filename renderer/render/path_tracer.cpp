#include "renderer/render/path_tracer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/trace/frame.h"
#include "core/trace/ray_offset.h"

namespace brt {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kMaxLayers = 4;  // partly covering layers a camera ray blends before taking one as opaque

double power_heuristic(double a, double b) { return a * a / (a * a + b * b); }

// A plugin surface's own radiance towards the ray (the plugin does its own lighting), and in
// `alpha` the fraction of its pixel it covers (ABI 1.3): below 1 only for a camera ray that
// may still blend layers.
Rgb plugin_radiance(const PathContext& c, const PluginInstance& plugin, const SurfaceHit& hit, Vec3 direction,
                    brt_ray_kind kind, double travelled, bool may_blend, double& alpha) {
  const brt_hit h = c.geometry.plugin_hit(hit, direction, kind, travelled);
  const float view[3] = {-h.ray_direction[0], -h.ray_direction[1], -h.ray_direction[2]};
  float out[3] = {0, 0, 0};
  plugin.shade(h, view, out);
  alpha = kind == BRT_RAY_CAMERA && may_blend ? plugin.coverage(h) : 1.0;
  return {out[0], out[1], out[2]};
}

}  // namespace

bool trace_camera_path_end(const PathContext& c, Vec3 direction, const SurfaceHit* hit, std::uint64_t& rays,
                           Rgb& radiance) {
  if (!hit) {
    radiance = c.environment.black() ? Rgb{} : c.environment.radiance(direction);
  } else {
    const Material& material = *hit->material;
    const PluginInstance* plugin =
        material.kind == Material::Kind::plugin ? c.geometry.plugin_of(hit->material_index) : nullptr;
    if (!plugin || plugin->surface_model()) {
      if (c.integrator.max_depth > 1) return false;
      // A path of one vertex: what the hit emits towards the camera (front side only).
      const bool emits = max_component(material.emission) > 0 && dot(hit->geometric_normal, direction) < 0;
      radiance = emits ? material.emission : Rgb{};
      ++rays;
      return true;
    }
    double alpha;
    radiance = plugin_radiance(c, *plugin, *hit, direction, BRT_RAY_CAMERA, 0, true, alpha);
    if (alpha < 1) return false;  // layers to blend: the whole path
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
  Rgb radiance{}, throughput{1, 1, 1};
  double previous_bsdf_pdf = 0;
  bool primary = true;
  brt_ray_kind kind = BRT_RAY_CAMERA;
  int layers = 0;        // partly covering plugin surfaces the camera ray went on behind
  double travelled = 0;  // the camera ray's length before those layers (the footprint grows with it)
  // One hit record per thread, filled by every traced ray: zeroing a fresh one per path
  // (a 128-byte `rep stos`) was a sixth of a camera-ray frame, whose hits come from packets.
  thread_local SurfaceHit traced;
  for (int vertex = 1;; ++vertex) {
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
    } else if (c.geometry.intersect(origin, direction, kInfinity, kind, traced, travelled))
      found = &traced;
    if (!found) {
      if (!c.environment.black()) {
        double pdf;
        const Rgb le = c.environment.evaluate(direction, pdf);
        const double w = primary ? 1.0 : power_heuristic(previous_bsdf_pdf, pdf * c.lights.environment_choice());
        radiance += w * (throughput * le);
      }
      break;
    }
    const SurfaceHit& hit = *found;
    const Material& material = *hit.material;
    const PluginInstance* plugin =
        material.kind == Material::Kind::plugin ? c.geometry.plugin_of(hit.material_index) : nullptr;
    if (plugin && !plugin->surface_model()) {  // the plugin does its own lighting
      // Visibility anti-aliasing (ABI 1.3): a camera hit covering part of its pixel adds
      // that part; the rest of the pixel sees what lies behind, through the same vertex.
      double alpha;
      const Rgb own = plugin_radiance(c, *plugin, hit, direction, kind, travelled, layers < kMaxLayers, alpha);
      radiance += alpha * (throughput * own);
      if (alpha >= 1) break;
      throughput = (1 - alpha) * throughput;
      const Vec3 far_side =
          dot(hit.geometric_normal, direction) > 0 ? hit.geometric_normal : -1.0 * hit.geometric_normal;
      origin = offset_ray_origin(hit.position, far_side, c.geometry.scale());
      travelled += hit.distance;
      ++layers;
      --vertex;
      continue;
    }
    if (max_component(material.emission) > 0 && dot(hit.geometric_normal, direction) < 0) {  // front side only
      const double w = primary ? 1.0 : power_heuristic(previous_bsdf_pdf, c.lights.emitter_pdf(hit, origin));
      radiance += w * (throughput * material.emission);
    }
    if (vertex >= c.integrator.max_depth || material.kind == Material::Kind::emitter) break;

    // Shade on the side the ray came from.
    const SurfaceSide side = surface_side(hit.geometric_normal, hit.shading_normal, -direction);
    const Vec3 ng = side.geometric_normal;
    const Frame& frame = side.frame;
    const Vec3 wo = frame.to_local(-direction);
    const Vec3 from = offset_ray_origin(hit.position, ng, c.geometry.scale());  // on the side the ray leaves to
    // A plugin's surface model may pass light through the surface (its eval on the far
    // side). Below the true surface but above the shading normal is neither side: a
    // shading-normal artefact, no light.
    const Vec3 through = offset_ray_origin(hit.position, -1.0 * ng, c.geometry.scale());
    auto passes_through = [&](Vec3 wi) { return plugin && dot(wi, ng) <= 0 && dot(wi, frame.n) <= 0; };
    // What scatters here: the material's BSDF in the shading frame, or a plugin's surface
    // model (ABI 1.2) with world directions.
    const brt_hit ph = plugin ? c.geometry.plugin_hit(hit, direction, kind, travelled) : brt_hit{};
    auto eval = [&](Vec3 wi) {
      return plugin ? plugin->eval(ph, -direction, wi) : bsdf_eval(material.bsdf, wo, frame.to_local(wi));
    };
    auto pdf = [&](Vec3 wi) {
      return plugin ? plugin->pdf(ph, -direction, wi) : bsdf_pdf(material.bsdf, wo, frame.to_local(wi));
    };

    if (!c.lights.empty()) {
      const double u[3] = {sampler.next(), sampler.next(), sampler.next()};
      const LightSample ls = c.lights.sample(hit.position, u);
      const bool near = dot(ls.direction, ng) > 0;
      if (ls.pdf > 0 && max_component(ls.value) > 0 && (near || passes_through(ls.direction))) {
        const Rgb f = eval(ls.direction);
        if (max_component(f) > 0) {
          ++rays;
          const double t_max = std::isinf(ls.distance) ? kInfinity : ls.distance * (1 - 1e-4);
          if (!c.geometry.occluded(near ? from : through, ls.direction, t_max)) {
            const double w = ls.delta ? 1.0 : power_heuristic(ls.pdf, pdf(ls.direction));
            radiance += (w / ls.pdf) * (throughput * f * ls.value);
          }
        }
      }
    }

    if (vertex + 1 >= c.integrator.max_depth && !last_segment_finds_light) break;
    const double u[3] = {sampler.next(), sampler.next(), sampler.next()};
    Rgb weight;
    if (plugin) {
      Vec3 wi;
      double p = 0;
      if (!plugin->sample(ph, -direction, u[0], u[1], wi, p)) break;
      weight = (1 / p) * eval(wi);
      previous_bsdf_pdf = p;
      direction = wi;
    } else {
      const BsdfSample bs = bsdf_sample(material.bsdf, wo, u);
      if (!bs.valid) break;
      weight = bs.weight;
      previous_bsdf_pdf = bs.pdf;
      direction = frame.to_world(bs.wi);
    }
    const bool near = dot(direction, ng) > 0;
    if (!near && !passes_through(direction)) break;
    throughput = throughput * weight;
    origin = near ? from : through;
    primary = false;
    kind = BRT_RAY_INDIRECT;
    travelled = 0;
    if (vertex >= c.integrator.rr_depth) {
      const double keep = std::min(0.95, max_component(throughput));
      if (sampler.next() >= keep) break;
      throughput = (1.0 / keep) * throughput;
    }
  }
  return radiance;
}

}  // namespace brt
