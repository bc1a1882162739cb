#include "renderer/render/light_set.h"

#include <cmath>
#include <limits>

namespace brt {
namespace {

double triangle_area(const TriangleMesh& m, std::size_t t) {
  const std::uint32_t* i = &m.indices[3 * t];
  return 0.5 * length(cross(m.position(i[1]) - m.position(i[0]), m.position(i[2]) - m.position(i[0])));
}

}  // namespace

LightSet::LightSet(const Scene& scene, const EnvironmentLight& environment)
    : scene_(scene), environment_(environment), emitter_of_object_(scene.objects.size(), -1) {
  for (std::uint32_t o = 0; o < scene.objects.size(); ++o) {
    const SceneObject& object = scene.objects[o];
    if (object.is_instanced()) continue;  // the loader refuses emissive meso objects
    std::vector<double> weights(object.mesh.triangle_count());
    for (std::size_t t = 0; t < weights.size(); ++t)
      weights[t] = triangle_area(object.mesh, t) * luminance(scene.materials[object.material_of(t)].emission);
    Distribution1D d(weights);
    if (d.empty()) continue;
    emitter_of_object_[o] = static_cast<int>(emitters_.size());
    emitters_.push_back({o, std::move(d)});
  }
  count_ = scene.lights.size() + emitters_.size() + (environment.black() ? 0 : 1);
}

LightSample LightSet::sample(Vec3 p, const double u[3]) const {
  LightSample s;
  if (count_ == 0) return s;
  const double choice = 1.0 / static_cast<double>(count_);
  std::size_t k = std::min(count_ - 1, static_cast<std::size_t>(u[0] * static_cast<double>(count_)));
  const double u0 = u[0] * static_cast<double>(count_) - static_cast<double>(k);  // reuse the rest of u[0]
  if (k < scene_.lights.size()) {
    const Light& light = scene_.lights[k];
    s.delta = true;
    s.pdf = choice;
    if (light.type == Light::Type::directional) {
      s.direction = light.vector;
      s.distance = std::numeric_limits<double>::infinity();
      s.value = light.value;
    } else {
      const Vec3 d = light.vector - p;
      s.distance = length(d);
      if (s.distance <= 0) return {};
      s.direction = (1.0 / s.distance) * d;
      s.value = (1.0 / (s.distance * s.distance)) * light.value;
    }
    return s;
  }
  k -= scene_.lights.size();
  if (k < emitters_.size()) {
    const Emitter& e = emitters_[k];
    const TriangleMesh& mesh = scene_.objects[e.object].mesh;
    double offset;
    const std::size_t t = e.triangles.sample(u0, offset);
    // Uniform point on the triangle (square-root parameterisation).
    const double r = std::sqrt(offset), b1 = 1 - r, b2 = u[1] * r;
    const std::uint32_t* i = &mesh.indices[3 * t];
    const Vec3 p0 = mesh.position(i[0]), p1 = mesh.position(i[1]), p2 = mesh.position(i[2]);
    const Vec3 q = (1 - b1 - b2) * p0 + b1 * p1 + b2 * p2;
    const Vec3 n = cross(p1 - p0, p2 - p0);
    const double area = 0.5 * length(n);
    const Vec3 d = q - p;
    const double dist2 = length_squared(d);
    s.distance = std::sqrt(dist2);
    if (s.distance <= 0 || area <= 0) return {};
    s.direction = (1.0 / s.distance) * d;
    const double cos_l = -dot(s.direction, n) / (2 * area);  // emission leaves the front side only
    if (cos_l <= 1e-12) return {};
    s.pdf = choice * e.triangles.probability(t) / area * dist2 / cos_l;
    s.value = scene_.materials[scene_.objects[e.object].material_of(t)].emission;
    return s;
  }
  double pdf;
  s.direction = environment_.sample(u0, u[1], pdf, s.value);
  s.pdf = choice * pdf;
  s.distance = std::numeric_limits<double>::infinity();
  return s;
}

double LightSet::emitter_pdf(const SurfaceHit& hit, Vec3 from) const {
  const int e = emitter_of_object_[hit.object];
  if (e < 0) return 0;
  const TriangleMesh& mesh = scene_.objects[hit.object].mesh;
  const double area = triangle_area(mesh, hit.triangle);
  const Vec3 d = hit.position - from;
  const double dist2 = length_squared(d);
  const double cos_l = -dot(normalized(d), hit.geometric_normal);
  if (cos_l <= 1e-12 || area <= 0) return 0;
  return emitters_[e].triangles.probability(hit.triangle) / area * dist2 / cos_l / static_cast<double>(count_);
}

}  // namespace brt
