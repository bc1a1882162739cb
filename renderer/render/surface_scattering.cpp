#include "renderer/render/surface_scattering.h"

#include "core/trace/ray_offset.h"

namespace brt {

SurfaceScattering::SurfaceScattering(const RenderScene& geometry, const SurfaceHit& hit, const PluginInstance* plugin,
                                     Vec3 direction, brt_ray_kind kind, double travelled)
    : plugin_(plugin),
      bsdf_(&hit.material->bsdf),
      side_(surface_side(hit.geometric_normal, hit.shading_normal, -direction)),
      wo_world_(-direction),
      wo_(side_.frame.to_local(-direction)),
      from_(offset_ray_origin(hit.position, side_.geometric_normal, geometry.scale())),
      through_(offset_ray_origin(hit.position, -side_.geometric_normal, geometry.scale())) {
  if (plugin_) plugin_hit_ = geometry.plugin_hit(hit, direction, kind, travelled);
}

Rgb SurfaceScattering::eval(Vec3 wi) const {
  return plugin_ ? plugin_->eval(plugin_hit_, wo_world_, wi) : bsdf_eval(*bsdf_, wo_, side_.frame.to_local(wi));
}

double SurfaceScattering::pdf(Vec3 wi) const {
  return plugin_ ? plugin_->pdf(plugin_hit_, wo_world_, wi) : bsdf_pdf(*bsdf_, wo_, side_.frame.to_local(wi));
}

bool SurfaceScattering::sample(const double u[3], Vec3& wi, Rgb& weight, double& pdf) const {
  if (plugin_) return plugin_->sample(plugin_hit_, wo_world_, u[0], u[1], wi, weight, pdf);
  const BsdfSample s = bsdf_sample(*bsdf_, wo_, u);
  if (!s.valid) return false;
  wi = side_.frame.to_world(s.wi);
  weight = s.weight;
  pdf = s.pdf;
  return true;
}

bool SurfaceScattering::reaches(Vec3 wi, Vec3& origin) const {
  if (dot(wi, side_.geometric_normal) > 0) {
    origin = from_;
    return true;
  }
  origin = through_;
  return plugin_ && dot(wi, side_.frame.n) <= 0;
}

}  // namespace brt
