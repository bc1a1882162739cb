#include "compressor/meso/simulate.h"

#include <fmt/format.h>

#include <algorithm>

#include "compressor/meso/periodic_tracer.h"
#include "compressor/meso/signed_distance.h"
#include "core/trace/frame.h"
#include "core/trace/ray_offset.h"
#include "core/trace/sampler.h"
#include "core/util/error.h"
#include "core/util/progress.h"

namespace brt {
namespace {

// Radiance towards -direction of the view ray (origin, direction), lit from `light`.
Rgb trace(const PeriodicTracer& tracer, const Bsdf& bsdf, Vec3 origin, Vec3 direction, Vec3 light, int bounces,
          Sampler& rng) {
  Rgb radiance{}, throughput{1, 1, 1};
  for (int bounce = 0;; ++bounce) {
    TileHit hit;
    if (!tracer.intersect(origin, direction, hit)) break;
    const SurfaceSide side = surface_side(hit.geometric_normal, hit.normal, -direction);
    const Vec3 ng = side.geometric_normal;
    const Frame& frame = side.frame;
    const Vec3 wo = frame.to_local(-direction);
    const Vec3 from = offset_ray_origin(hit.position, ng);
    if (dot(light, ng) > 0) {
      const Rgb f = bsdf_eval(bsdf, wo, frame.to_local(light));  // unit irradiance: f cos is the radiance
      if (max_component(f) > 0 && !tracer.occluded(from, light)) radiance += throughput * f;
    }
    if (bounce >= bounces) break;
    const double u[3] = {rng.next(), rng.next(), rng.next()};
    const BsdfSample s = bsdf_sample(bsdf, wo, u);
    if (!s.valid) break;
    direction = frame.to_world(s.wi);
    if (dot(direction, ng) <= 0) break;
    throughput = throughput * s.weight;
    origin = from;
  }
  return radiance;
}

// Where the view ray that crosses the top of the shell at (x, z) starts: there for a view
// from above; for one from below (it travels up), on the line's entry into the bottom, so
// that texel (x, z) is where it reaches the macro surface either way.
Vec3 view_ray_origin(const PeriodicTracer& tracer, double x, double z, Vec3 view) {
  const Vec3 top{x, tracer.top(), z};
  return view.y > 0 ? top : top - ((tracer.top() - tracer.bottom()) / view.y) * view;
}

Image render_btf_image(const PeriodicTracer& tracer, const MesoTile& tile, const SimulationOptions& o, std::size_t v,
                       std::size_t l) {
  const int res = o.resolution;
  Image image(res, res);
  const Vec3 light = o.lights[l].vector, view = o.views[v].vector;
  const std::uint64_t stream = (v * o.lights.size() + l) * static_cast<std::uint64_t>(res) * res;
  for (int j = 0; j < res; ++j)
    for (int i = 0; i < res; ++i) {
      Rgb sum{};
      for (int s = 0; s < o.spp; ++s) {
        Sampler rng(o.seed, stream + static_cast<std::uint64_t>(j) * res + i, static_cast<std::uint64_t>(s));
        const double x = (i + rng.next()) / res, z = (j + rng.next()) / res;
        sum += trace(tracer, tile.bsdf, view_ray_origin(tracer, x, z, view), -view, light, o.bounces, rng);
      }
      image.set(i, j, (1.0 / o.spp) * sum);
    }
  return image;
}

std::vector<float> render_votf(const PeriodicTracer& tracer, const SimulationOptions& o, std::size_t v) {
  const int res = o.resolution;
  std::vector<bool> mask(static_cast<std::size_t>(res) * res);
  for (int j = 0; j < res; ++j)
    for (int i = 0; i < res; ++i)
      mask[static_cast<std::size_t>(j) * res + i] = tracer.occluded(
          view_ray_origin(tracer, (i + 0.5) / res, (j + 0.5) / res, o.views[v].vector), -o.views[v].vector);
  return periodic_signed_distance(mask, res, res, static_cast<float>(res));
}

}  // namespace

MesoDataset simulate(const MesoTile& tile, const SimulationOptions& o) {
  if (o.resolution < 1 || o.spp < 1 || o.bounces < 0) throw Error("simulate: resolution and spp must be positive");
  const PeriodicTracer tracer(tile.mesh);
  MesoDataset d;
  d.width = d.height = o.resolution;
  d.lights = o.lights;
  d.views = o.views;
  d.tile_size[0] = tile.tile_size[0];
  d.tile_size[1] = tile.tile_size[1];
  d.units = "radiance per unit irradiance (1/sr)";
  d.cosine_included = true;
  const std::size_t images = o.views.size() * o.lights.size();
  d.btf.resize(images);
  d.votf.resize(o.views.size());
  Progress progress("simulating", images + o.views.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < images + o.views.size(); ++k) {
    if (k < images)
      d.btf[k] = render_btf_image(tracer, tile, o, k / o.lights.size(), k % o.lights.size());
    else
      d.votf[k - images] = render_votf(tracer, o, k - images);
    progress.advance();
  }
  progress.finish();
  return d;
}

}  // namespace brt
