#pragma once
// The environment as a light: radiance from a lat-long map (nearest texel, so that the
// map is exactly the piecewise-constant function the sampler draws from) or a constant,
// and importance sampling proportional to luminance times each texel's solid angle.
#include <vector>

#include "core/math/vec3.h"
#include "core/scene/scene.h"
#include "core/sphere/latlong.h"
#include "renderer/render/distribution.h"

namespace brt {

class EnvironmentLight {
 public:
  // importance: false samples uniformly over the sphere (the baseline the tests compare).
  EnvironmentLight(const Environment& environment, bool importance = true);

  bool black() const { return black_; }
  // Turns the environment to `degrees` about +Y (the sampling distribution lives in map
  // space and stays): relighting between frames without rebuilding it.
  void set_rotation(double degrees);
  double rotation_degrees() const { return env_.rotation_degrees; }
  // Radiance alone (what a camera ray that leaves the scene sees: no density needed).
  Rgb radiance(Vec3 world_direction) const;
  // Radiance and sampling density of a direction, from one texel lookup.
  Rgb evaluate(Vec3 world_direction, double& pdf) const;
  // A direction, its solid-angle density (0 when nothing can be sampled) and radiance.
  Vec3 sample(double u1, double u2, double& pdf, Rgb& radiance) const;
  double pdf(Vec3 world_direction) const;

 private:
  Vec3 to_map(Vec3 w) const;
  Vec3 to_world(Vec3 m) const;

  Environment env_;
  LatLongGrid grid_;
  LatLongLocator locator_;
  Distribution2D distribution_;
  std::vector<double> row_solid_angle_;  // of one texel of each row (two sines per lookup otherwise)
  double cos_r_ = 1, sin_r_ = 0;
  bool importance_ = true;
  bool black_ = true;
};

}  // namespace brt
