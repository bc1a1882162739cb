#pragma once
// What scatters light at a path vertex, on the side the ray arrived from: the material's
// BSDF in the shading frame, or a plugin's surface model (ABI 1.2) in world directions,
// which may also pass light through the surface. The integrator asks only this, never
// which of the two it is.
#include "core/trace/bsdf.h"
#include "core/trace/frame.h"
#include "renderer/render/render_scene.h"

namespace brt {

class SurfaceScattering {
 public:
  // The hit of a ray travelling along `direction`; `plugin` its surface model, or null for
  // the material's BSDF.
  SurfaceScattering(const RenderScene& geometry, const SurfaceHit& hit, const PluginInstance* plugin, Vec3 direction,
                    brt_ray_kind kind, double travelled);

  // f(wo, wi) cos(theta_i) towards the viewer, for light from wi (world, unit).
  Rgb eval(Vec3 wi) const;
  double pdf(Vec3 wi) const;
  // A direction, its weight f cos / pdf and pdf; false when there is none.
  bool sample(const double u[3], Vec3& wi, Rgb& weight, double& pdf) const;
  // Whether light from wi can reach the viewer here, and from where a ray towards wi
  // starts: on the ray's side, or through the surface for a surface model that passes
  // light. Below the true surface but above the shading normal is neither side (a
  // shading-normal artefact): false.
  bool reaches(Vec3 wi, Vec3& origin) const;

 private:
  const PluginInstance* plugin_;
  const Bsdf* bsdf_;
  SurfaceSide side_;
  Vec3 wo_world_, wo_;  // towards the viewer: world, shading frame
  Vec3 from_, through_;
  brt_hit plugin_hit_{};
};

}  // namespace brt
