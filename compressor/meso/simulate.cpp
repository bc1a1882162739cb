#include "compressor/meso/simulate.h"

#include <fmt/format.h>

#include <algorithm>

#include "compressor/meso/periodic_tracer.h"
#include "compressor/meso/signed_distance.h"
#include "core/trace/frame.h"
#include "core/trace/ray_offset.h"
#include "core/trace/sampler.h"
#include "core/util/error.h"
#include "core/util/parallel.h"
#include "core/util/progress.h"

namespace brt {
namespace {

// Radiance towards -direction of the view ray (origin, direction), lit from `light`;
// `hits`: whether the ray hits the structure at all.
Rgb trace(const PeriodicTracer& tracer, const Bsdf& bsdf, Vec3 origin, Vec3 direction, Vec3 light, int bounces,
          Sampler& rng, bool& hits) {
  Rgb radiance{}, throughput{1, 1, 1};
  hits = false;
  for (int bounce = 0;; ++bounce) {
    TileHit hit;
    if (!tracer.intersect(origin, direction, hit)) break;
    hits = true;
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

// Gives every texel without a value (`filled` false) the mean of its filled neighbours
// (8-connected, periodic), ring by ring inwards from the filled ones, until all are filled
// (an image with none stays as it is). Each ring reads only the rings before it, so the
// result does not depend on the order texels are visited.
void fill_from_neighbours(Image& image, std::vector<bool>& filled) {
  const int w = image.width, h = image.height;
  std::vector<int> ring;
  for (;;) {
    ring.clear();
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        if (filled[std::size_t(j) * w + i]) continue;
        Rgb sum{};
        int n = 0;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int x = (i + di + w) % w, y = (j + dj + h) % h;
            if (filled[std::size_t(y) * w + x]) sum += image.at(x, y), ++n;
          }
        if (n == 0) continue;
        image.set(i, j, (1.0 / n) * sum);
        ring.push_back(j * w + i);
      }
    if (ring.empty()) return;
    for (int k : ring) filled[std::size_t(k)] = true;
  }
}

// A texel is the mean of its rays that hit the structure: the radiance of the structure
// where the VOTF says a ray stops, not diluted by the rays of the same texel that fall
// through a hole (the VOTF already takes those out: counting them as black as well would
// darken every edge). Texels none of whose rays hit (inside a hole) are filled from their
// neighbours, so that interpolating between texels across the VOTF's boundary blends in
// the structure's radiance rather than the black of the hole.
Image render_btf_image(const PeriodicTracer& tracer, const MesoTile& tile, const SimulationOptions& o, std::size_t v,
                       std::size_t l) {
  const int res = o.resolution;
  Image image(res, res);
  std::vector<bool> filled(std::size_t(res) * res);
  const Vec3 light = o.lights[l].vector, view = o.views[v].vector;
  const std::uint64_t stream = (v * o.lights.size() + l) * static_cast<std::uint64_t>(res) * res;
  for (int j = 0; j < res; ++j)
    for (int i = 0; i < res; ++i) {
      Rgb sum{};
      int hits = 0;
      for (int s = 0; s < o.spp; ++s) {
        Sampler rng(o.seed, stream + static_cast<std::uint64_t>(j) * res + i, static_cast<std::uint64_t>(s));
        const double x = (i + rng.next()) / res, z = (j + rng.next()) / res;
        bool hit = false;
        sum += trace(tracer, tile.bsdf, view_ray_origin(tracer, x, z, view), -view, light, o.bounces, rng, hit);
        hits += hit;
      }
      if (hits > 0) image.set(i, j, (1.0 / hits) * sum);
      filled[std::size_t(j) * res + i] = hits > 0;
    }
  fill_from_neighbours(image, filled);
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
  WorkerErrors errors;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < images + o.views.size(); ++k)
    errors.run(k, [&] {
      if (k < images)
        d.btf[k] = render_btf_image(tracer, tile, o, k / o.lights.size(), k % o.lights.size());
      else
        d.votf[k - images] = render_votf(tracer, o, k - images);
      progress.advance();
    });
  errors.rethrow();
  progress.finish();
  return d;
}

}  // namespace brt
