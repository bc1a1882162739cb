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

// Where a frame's samples go: each pixel's running statistics, or, in a frame of one sample
// per pixel, the mean image itself (the sample is the pixel, its variance 0: a 48-byte
// record written and read back per pixel was a quarter of a camera-ray frame's memory
// traffic).
struct Film {
  int width;
  std::vector<PixelStats>* stats;
  float* single;  // the mean image's floats, or null
};

// The pixels of one tile: [x0, x1) x [y0, y1).
struct TileRect {
  int x0, y0, x1, y1;
  TileRect(int tile, const Camera& cam) {
    const int tiles_x = (cam.width + kTile - 1) / kTile;
    x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
    x1 = std::min(x0 + kTile, cam.width), y1 = std::min(y0 + kTile, cam.height);
  }
};

// One tile's share of the film, written by one thread. A single-sample frame goes through a
// tile of floats on the stack, copied out a row at a time at the end (stored pixel by
// pixel into the image, whose rows of a tile lie a frame row apart, the host's 512²
// camera-ray frame took 5.5 ms more than plain Embree packets instead of 3.6).
class TileFilm {
 public:
  TileFilm(const Film& film, const TileRect& rect) : film_(film), rect_(rect) {}
  void add(int x, int y, int sample, Rgb radiance) {
    if (film_.single) {
      const Rgb L = finite_or_zero(radiance, invalid);
      float* rgb = tile_rgb_ + 3 * ((y - rect_.y0) * kTile + x - rect_.x0);
      rgb[0] = static_cast<float>(L.r), rgb[1] = static_cast<float>(L.g), rgb[2] = static_cast<float>(L.b);
    } else {
      accumulate((*film_.stats)[static_cast<std::size_t>(y) * film_.width + x], radiance, sample, invalid);
    }
  }
  void finish() const {
    if (!film_.single) return;
    for (int y = rect_.y0; y < rect_.y1; ++y)
      std::copy_n(tile_rgb_ + 3 * (y - rect_.y0) * kTile, 3 * (rect_.x1 - rect_.x0),
                  film_.single + 3 * (std::size_t(y) * film_.width + rect_.x0));
  }
  std::uint64_t invalid = 0;  // non-finite samples, stored as 0

 private:
  const Film& film_;
  const TileRect& rect_;
  float tile_rgb_[3 * kTile * kTile];
};

// What every tile of a pass shares.
struct Pass {
  const PathContext& context;
  const CameraRays& camera;
  const Camera& cam;
  int first, count;  // the samples [first, first + count) of every pixel
  std::uint64_t seed;
};

// One tile's samples of a pass. Camera rays go to Embree a block of up to kPacket pixels at
// a time (packet_pixels; one packet per sample), each sample's stream drawn in the same order as a
// path traced alone (jitter, then the path).
void render_tile(const Pass& pass, const TileRect& rect, TileFilm& film, std::uint64_t& rays) {
  constexpr int kPacket = RenderScene::kPacket;
  static_assert(kPacket <= CameraRays::kMostDirections);
  const Sampler::SeedKey seed_key(pass.seed);
  Sampler samplers[kPacket];  // an array, not a vector: the lanes' hashes interleave in registers
  Vec3 directions[kPacket];
  bool found[kPacket];
  SurfaceHit hits[kPacket];
  const PathContext& context = pass.context;
  for (int yb = rect.y0; yb < rect.y1; yb += kPacket / kPacketBlockWidth)
    for (int xb = rect.x0; xb < rect.x1; xb += kPacketBlockWidth) {
      int lane_x[kPacket], lane_y[kPacket];
      const int lanes = packet_pixels(xb, yb, rect.x1, rect.y1, kPacket, lane_x, lane_y);
      for (int s = pass.first; s < pass.first + pass.count; ++s) {
        double px[kPacket], py[kPacket];
        for (int i = 0; i < lanes; ++i) {
          const std::uint64_t pixel = static_cast<std::uint64_t>(lane_y[i]) * pass.cam.width + lane_x[i];
          samplers[i] = Sampler(seed_key, pixel, static_cast<std::uint64_t>(s));
          px[i] = lane_x[i] + samplers[i].next();
          py[i] = lane_y[i] + samplers[i].next();
        }
        pass.camera.directions(px, py, lanes, directions);
        context.geometry.intersect_camera_packet(pass.camera.origin(), directions, lanes, found, hits,
                                                 context.integrator.max_depth <= 1);
        Rgb shaded[kPacket];
        CameraLane end[kPacket];
        shade_camera_packet(context, directions, hits, found, lanes, shaded, end, rays);
        for (int i = 0; i < lanes; ++i) {
          const SurfaceHit* hit = found[i] ? &hits[i] : nullptr;
          Rgb L = shaded[i];
          if (end[i] == CameraLane::layers ||
              (end[i] == CameraLane::open && !trace_camera_path_end(context, directions[i], hit, rays, L))) {
            const PrimaryHit primary{hit};
            L = trace_path(context, pass.camera.origin(), directions[i], samplers[i], rays, &primary);
          }
          film.add(lane_x[i], lane_y[i], s, L);
        }
      }
    }
  film.finish();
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
    const Film film{cam.width, &stats_, single ? result_.mean.rgb.data() : nullptr};
    const Pass this_pass{context, camera, cam, first, count, options.seed};
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : rays, invalid)
    for (int tile = 0; tile < tiles; ++tile) {
      const TileRect rect(tile, cam);
      TileFilm tile_film(film, rect);
      render_tile(this_pass, rect, tile_film, rays);
      invalid += tile_film.invalid;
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
