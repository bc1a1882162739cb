#pragma once
// Every light next-event estimation can aim at: point and directional lights (delta),
// emissive triangles of plain objects (chosen by area times emitted luminance), and the
// environment. One of them is chosen uniformly per sample; the densities returned include
// that choice so that they can be compared with BSDF densities for MIS.
#include <vector>

#include "renderer/render/distribution.h"
#include "renderer/render/environment_light.h"
#include "renderer/render/render_scene.h"

namespace brt {

struct LightSample {
  Vec3 direction;       // unit, from the shaded point towards the light
  double distance = 0;  // to the light (infinity for directional and environment)
  Rgb value;            // radiance, or for delta lights the irradiance at normal incidence
  double pdf = 0;       // solid-angle density (delta lights: the choice probability alone)
  bool delta = false;
};

class LightSet {
 public:
  LightSet(const Scene& scene, const EnvironmentLight& environment);

  bool empty() const { return count_ == 0; }
  // Whether a BSDF-sampled ray can reach any light: an emissive surface or the environment
  // (with delta lights only, it cannot).
  bool reachable_by_rays() const { return !emitters_.empty() || !environment_.black(); }
  LightSample sample(Vec3 point, const double u[3]) const;
  // Densities of sampling what a BSDF-sampled ray found: an emissive surface seen from
  // `from`, or the environment in direction w.
  double emitter_pdf(const SurfaceHit& hit, Vec3 from) const;
  // Probability of choosing the environment (its density is EnvironmentLight's).
  double environment_choice() const { return environment_.black() ? 0.0 : 1.0 / static_cast<double>(count_); }

 private:
  struct Emitter {
    std::uint32_t object;
    Distribution1D triangles;  // weight: area * luminance of emission
  };
  const Scene& scene_;
  const EnvironmentLight& environment_;
  std::vector<Emitter> emitters_;
  std::vector<int> emitter_of_object_;  // -1 for objects that emit nothing
  std::size_t count_ = 0;
};

}  // namespace brt
