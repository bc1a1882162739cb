#include "renderer/render/render_loop.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "core/util/progress.h"
#include "renderer/render/camera_rays.h"

namespace brt {
namespace {

constexpr int kTile = 16;

struct PixelStats {
  double mean[3] = {0, 0, 0};
  double m2[3] = {0, 0, 0};
};

// Samples [first, first + count) of every pixel of one tile.
void render_tile(const PathContext& context, const CameraRays& camera, const Camera& cam, int tile, int first,
                 int count, std::uint64_t seed, std::vector<PixelStats>& stats, std::uint64_t& rays,
                 std::uint64_t& invalid) {
  const int tiles_x = (cam.width + kTile - 1) / kTile;
  const int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
  for (int y = y0; y < std::min(y0 + kTile, cam.height); ++y)
    for (int x = x0; x < std::min(x0 + kTile, cam.width); ++x) {
      const std::uint64_t pixel = static_cast<std::uint64_t>(y) * cam.width + x;
      PixelStats& p = stats[pixel];
      for (int s = first; s < first + count; ++s) {
        Sampler sampler(seed, pixel, static_cast<std::uint64_t>(s));
        const double jx = sampler.next(), jy = sampler.next();
        Rgb L = trace_path(context, camera.origin(), camera.direction(x + jx, y + jy), sampler, rays);
        if (!std::isfinite(L.r) || !std::isfinite(L.g) || !std::isfinite(L.b)) {
          ++invalid;
          L = {};
        }
        const double v[3] = {L.r, L.g, L.b}, n = s + 1;
        for (int c = 0; c < 3; ++c) {
          const double delta = v[c] - p.mean[c];
          p.mean[c] += delta / n;
          p.m2[c] += delta * (v[c] - p.mean[c]);
        }
      }
    }
}

}  // namespace

RenderResult render_image(const PathContext& context, const Camera& cam, const RenderOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const CameraRays camera(cam);
  const int tiles = ((cam.width + kTile - 1) / kTile) * ((cam.height + kTile - 1) / kTile);
  std::vector<PixelStats> stats(static_cast<std::size_t>(cam.width) * cam.height);
  // Without a time limit all samples go in one pass (best locality); with one, a pass per
  // sample so the limit can be honoured.
  const int per_pass = options.time_limit > 0 ? 1 : options.spp;
  const int passes = (options.spp + per_pass - 1) / per_pass;
  RenderResult result;
  Progress progress("render", static_cast<std::size_t>(passes) * tiles);
  double last_pass_seconds = 0;
  for (int pass = 0; pass < passes; ++pass) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options.time_limit > 0 && pass > 0 && elapsed + last_pass_seconds > options.time_limit) break;
    const auto pass_start = std::chrono::steady_clock::now();
    const int first = pass * per_pass, count = std::min(per_pass, options.spp - first);
    std::uint64_t rays = 0, invalid = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : rays, invalid)
    for (int tile = 0; tile < tiles; ++tile) {
      render_tile(context, camera, cam, tile, first, count, options.seed, stats, rays, invalid);
      progress.advance();
    }
    result.rays += rays;
    result.invalid_samples += invalid;
    result.spp = first + count;
    last_pass_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - pass_start).count();
  }
  progress.finish();
  result.mean = Image(cam.width, cam.height);
  result.variance = Image(cam.width, cam.height);
  const double n = result.spp;
  for (std::size_t i = 0; i < stats.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      result.mean.rgb[3 * i + c] = static_cast<float>(stats[i].mean[c]);
      result.variance.rgb[3 * i + c] = static_cast<float>(n > 1 ? stats[i].m2[c] / (n - 1) / n : 0.0);
    }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace brt
