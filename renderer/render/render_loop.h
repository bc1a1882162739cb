#pragma once
// Renders a whole image: the image is cut into 16x16 tiles shared among threads, and
// samples are taken in passes over all pixels. Each pixel keeps a running mean and
// variance (Welford) of its samples (a frame of one sample writes it as the mean); the
// random stream of a sample is keyed by (seed, pixel, sample index), so the image is
// bitwise identical at any thread count.
#include <cstdint>
#include <utility>
#include <vector>

#include "core/image/image.h"
#include "renderer/render/path_tracer.h"

namespace brt {

struct RenderOptions {
  int spp = 16;           // samples per pixel (the most, with a time limit)
  double time_limit = 0;  // seconds; 0: none. Stops before a pass that would overrun it.
  std::uint64_t seed = 0;
};

struct RenderResult {
  Image mean;
  Image variance;  // of the mean: sample variance / samples
  int spp = 0;
  std::uint64_t rays = 0;
  std::uint64_t invalid_samples = 0;  // non-finite path results, counted and dropped as 0
  double seconds = 0;
};

// Renders frames into buffers it keeps from one frame to the next (interactive frames
// allocate and fault in nothing once the image size is set).
class FrameRenderer {
 public:
  const RenderResult& render(const PathContext& context, const Camera& camera, const RenderOptions& options);
  // Allocates (and so faults in) the buffers of frames of this camera and sample count,
  // which the first render() would otherwise do: at 512² that is a frame's worth of page
  // faults, so an animation prepares before its first frame is timed.
  void prepare(const Camera& camera, int spp);
  RenderResult take_result() { return std::move(result_); }

  struct PixelStats {  // Welford's running mean and sum of squared deviations
    double mean[3] = {0, 0, 0};
    double m2[3] = {0, 0, 0};
  };

 private:
  std::vector<PixelStats> stats_;  // not used by frames of one sample per pixel
  RenderResult result_;
  bool variance_zero_ = false;  // result_.variance is all 0 (the last frame had one sample)
};

// One image (a FrameRenderer used once).
RenderResult render_image(const PathContext& context, const Camera& camera, const RenderOptions& options);

}  // namespace brt
