#include "renderer/render/environment_light.h"

#include <algorithm>
#include <cmath>

#include "core/math/constants.h"

namespace brt {

void EnvironmentLight::set_rotation(double degrees) {
  env_.rotation_degrees = degrees;
  cos_r_ = std::cos(degrees * kPi / 180.0);
  sin_r_ = std::sin(degrees * kPi / 180.0);
}

EnvironmentLight::EnvironmentLight(const Environment& environment, bool importance)
    : env_(environment), importance_(importance) {
  set_rotation(env_.rotation_degrees);
  if (!env_.map) {
    black_ = env_.scale * max_component(env_.color) <= 0;
    importance_ = false;
    return;
  }
  grid_ = {env_.map->width, env_.map->height};
  locator_ = LatLongLocator(grid_);
  for (int y = 0; y < grid_.height; ++y) row_solid_angle_.push_back(grid_.solid_angle(y));
  std::vector<double> weights(static_cast<std::size_t>(grid_.width) * grid_.height);
  for (int y = 0; y < grid_.height; ++y)
    for (int x = 0; x < grid_.width; ++x)
      weights[static_cast<std::size_t>(y) * grid_.width + x] =
          std::max(0.0, luminance(env_.map->at(x, y))) * row_solid_angle_[y];
  distribution_ = Distribution2D(weights, grid_.width, grid_.height);
  black_ = env_.scale <= 0 || distribution_.empty();
  if (distribution_.empty()) importance_ = false;
}

// The map is turned by +r about +Y (right-handed: +X goes towards -Z); world directions
// are turned back by -r to look it up.
Vec3 EnvironmentLight::to_world(Vec3 m) const {
  return {cos_r_ * m.x + sin_r_ * m.z, m.y, -sin_r_ * m.x + cos_r_ * m.z};
}
Vec3 EnvironmentLight::to_map(Vec3 w) const { return {cos_r_ * w.x - sin_r_ * w.z, w.y, sin_r_ * w.x + cos_r_ * w.z}; }

Rgb EnvironmentLight::radiance(Vec3 w) const {
  if (!env_.map) return env_.scale * env_.color;
  int x, y;
  locator_.pixel_of(to_map(w), x, y);
  return env_.scale * env_.map->at(x, y);
}

Rgb EnvironmentLight::evaluate(Vec3 w, double& pdf) const {
  if (!env_.map) {
    pdf = black_ ? 0 : 1 / (4 * kPi);
    return env_.scale * env_.color;
  }
  int x, y;
  locator_.pixel_of(to_map(w), x, y);
  pdf = black_ ? 0 : importance_ ? distribution_.probability(x, y) / row_solid_angle_[y] : 1 / (4 * kPi);
  return env_.scale * env_.map->at(x, y);
}

Vec3 EnvironmentLight::sample(double u1, double u2, double& pdf, Rgb& radiance) const {
  if (black_) {
    pdf = 0;
    radiance = {};
    return {0, 1, 0};
  }
  if (!importance_) {  // uniform over the sphere
    const double z = 1 - 2 * u1, r = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * kPi * u2;
    pdf = 1 / (4 * kPi);
    const Vec3 w{r * std::cos(phi), z, r * std::sin(phi)};
    radiance = this->radiance(w);
    return w;
  }
  int x, y;
  double ox, oy;
  distribution_.sample(u1, u2, x, y, ox, oy);
  // Uniform in solid angle within the texel: linear in cos(theta), linear in phi.
  const double c0 = locator_.row_top_cos(y), c1 = locator_.row_top_cos(y + 1);
  const double cos_t = c0 + oy * (c1 - c0), sin_t = std::sqrt(std::max(0.0, 1 - cos_t * cos_t));
  const double phi = 2 * kPi * (x + ox) / grid_.width;
  pdf = distribution_.probability(x, y) / row_solid_angle_[y];
  radiance = env_.scale * env_.map->at(x, y);
  return to_world({sin_t * std::cos(phi), cos_t, sin_t * std::sin(phi)});
}

double EnvironmentLight::pdf(Vec3 w) const {
  double p;
  evaluate(w, p);
  return p;
}

}  // namespace brt
