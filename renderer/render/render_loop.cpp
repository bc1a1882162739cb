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
using PixelStats = FrameRenderer::PixelStats;

// A path's result, or 0 (counted in `invalid`) when it is not finite.
Rgb finite_or_zero(Rgb L, std::uint64_t& invalid) {
  if (std::isfinite(L.r) && std::isfinite(L.g) && std::isfinite(L.b)) return L;
  ++invalid;
  return {};
}

void accumulate(PixelStats& p, Rgb sample_radiance, int sample, std::uint64_t& invalid) {
  const Rgb L = finite_or_zero(sample_radiance, invalid);
  const double v[3] = {L.r, L.g, L.b};
  if (sample == 0) {  // the first sample is the mean (no division: interactive frames take one)
    p = {{v[0], v[1], v[2]}, {0, 0, 0}};
    return;
  }
  const double inverse_n = 1.0 / (sample + 1);
  for (int c = 0; c < 3; ++c) {
    const double delta = v[c] - p.mean[c];
    p.mean[c] += delta * inverse_n;
    p.m2[c] += delta * (v[c] - p.mean[c]);
  }
}

// A frame of one sample per pixel: the sample is the pixel (its variance 0), written
// as it is instead of through the running statistics (a 48-byte record
// written and read back per pixel: a quarter of a camera-ray frame's memory traffic).
void store(float* rgb, Rgb sample_radiance, std::uint64_t& invalid) {
  const Rgb L = finite_or_zero(sample_radiance, invalid);
  rgb[0] = static_cast<float>(L.r);
  rgb[1] = static_cast<float>(L.g);
  rgb[2] = static_cast<float>(L.b);
}

// Samples [first, first + count) of every pixel of one tile, into `stats`, or into
// `single` (the mean image's floats) when the frame has one sample per pixel: through a
// tile of floats on the stack, copied out a row at a time at the end (stored pixel by pixel
// into the image, whose rows of a tile lie a frame row apart, the host's 512² camera-ray
// frame took 5.5 ms more than plain Embree packets instead of 3.6). Camera rays go to
// Embree a row segment of up to 8 pixels at a time (one packet per sample), each sample's
// stream drawn in the same order as a path traced alone (jitter, then the path).
void render_tile(const PathContext& context, const CameraRays& camera, const Camera& cam, int tile, int first,
                 int count, std::uint64_t seed, std::vector<PixelStats>& stats, float* single, std::uint64_t& rays,
                 std::uint64_t& invalid) {
  constexpr int kPacket = RenderScene::kPacket;
  const int tiles_x = (cam.width + kTile - 1) / kTile;
  const int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
  const int x1 = std::min(x0 + kTile, cam.width);
  const Sampler::SeedKey seed_key(seed);
  Sampler samplers[kPacket];  // an array, not a vector: the lanes' hashes interleave in registers
  Vec3 directions[kPacket];
  bool found[kPacket];
  SurfaceHit hits[kPacket];
  const int y1 = std::min(y0 + kTile, cam.height);
  float tile_rgb[3 * kTile * kTile];
  for (int y = y0; y < y1; ++y)
    for (int xs = x0; xs < x1; xs += kPacket) {
      const int lanes = std::min(kPacket, x1 - xs);
      for (int s = first; s < first + count; ++s) {
        double px[kPacket], py[kPacket];
        for (int i = 0; i < lanes; ++i) {
          const std::uint64_t pixel = static_cast<std::uint64_t>(y) * cam.width + xs + i;
          samplers[i] = Sampler(seed_key, pixel, static_cast<std::uint64_t>(s));
          px[i] = xs + i + samplers[i].next();
          py[i] = y + samplers[i].next();
        }
        camera.directions(px, py, lanes, directions);
        context.geometry.intersect_camera_packet(camera.origin(), directions, lanes, found, hits,
                                                 context.integrator.max_depth <= 1);
        for (int i = 0; i < lanes; ++i) {
          const SurfaceHit* hit = found[i] ? &hits[i] : nullptr;
          Rgb L;
          if (!trace_camera_path_end(context, directions[i], hit, rays, L)) {
            const PrimaryHit primary{hit};
            L = trace_path(context, camera.origin(), directions[i], samplers[i], rays, &primary);
          }
          const std::size_t pixel = static_cast<std::size_t>(y) * cam.width + xs + i;
          if (single)
            store(tile_rgb + 3 * ((y - y0) * kTile + xs + i - x0), L, invalid);
          else
            accumulate(stats[pixel], L, s, invalid);
        }
      }
    }
  if (single)
    for (int y = y0; y < y1; ++y)
      std::copy_n(tile_rgb + 3 * (y - y0) * kTile, 3 * (x1 - x0), single + 3 * (std::size_t(y) * cam.width + x0));
}

}  // namespace

void FrameRenderer::prepare(const Camera& cam, int spp) {
  const std::size_t pixels = static_cast<std::size_t>(cam.width) * cam.height;
  if (spp > 1 && stats_.size() != pixels) stats_.assign(pixels, {});  // each pixel is reset by its first sample
  if (result_.mean.width != cam.width || result_.mean.height != cam.height || result_.mean.rgb.size() != 3 * pixels) {
    result_.mean = Image(cam.width, cam.height);
    result_.variance = Image(cam.width, cam.height);
    variance_zero_ = true;
  }
}

const RenderResult& FrameRenderer::render(const PathContext& context, const Camera& cam, const RenderOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const CameraRays camera(cam);
  const int tiles = ((cam.width + kTile - 1) / kTile) * ((cam.height + kTile - 1) / kTile);
  const std::size_t pixels = static_cast<std::size_t>(cam.width) * cam.height;
  const bool single = options.spp == 1;
  prepare(cam, options.spp);
  if (single && !variance_zero_) std::fill(result_.variance.rgb.begin(), result_.variance.rgb.end(), 0.0f);
  variance_zero_ = single;
  result_.spp = 0, result_.rays = 0, result_.invalid_samples = 0;
  // Without a time limit all samples go in one pass (best locality); with one, a pass per
  // sample so the limit can be honoured.
  const int per_pass = options.time_limit > 0 ? 1 : options.spp;
  const int passes = (options.spp + per_pass - 1) / per_pass;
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
      render_tile(context, camera, cam, tile, first, count, options.seed, stats_,
                  single ? result_.mean.rgb.data() : nullptr, rays, invalid);
      progress.advance();
    }
    result_.rays += rays;
    result_.invalid_samples += invalid;
    result_.spp = first + count;
    last_pass_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - pass_start).count();
  }
  progress.finish();
  const double n = result_.spp;
  if (!single) {  // (a single sample went straight into the image)
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < pixels; ++i)
      for (int c = 0; c < 3; ++c) {
        result_.mean.rgb[3 * i + c] = static_cast<float>(stats_[i].mean[c]);
        result_.variance.rgb[3 * i + c] = static_cast<float>(n > 1 ? stats_[i].m2[c] / (n - 1) / n : 0.0);
      }
  }
  result_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result_;
}

RenderResult render_image(const PathContext& context, const Camera& camera, const RenderOptions& options) {
  FrameRenderer renderer;
  renderer.render(context, camera, options);
  return renderer.take_result();
}

}  // namespace brt
