#pragma once
// The whole lighting fit behind `brt-compress light`: the energy-preserving hybrid of a
// uniform SRBF set and free lobes, judged against spherical harmonics of the nearest
// coefficient count (light_quality.h).
//
// 0. Sharp pixels: pixels brighter than 100 times the map's mean radiance (a sun, a lamp)
//    become pixel lobes holding exactly their energy, the brightest first and at most half
//    the free lobes; steps 1-4 fit the map without them.
// 1. Uniform fit: non-negative least squares onto the uniform set, constrained to the
//    map's total energy per channel.
// 2. Free lobes (--free N): N lobes started at the brightest lobes of that fit and refined
//    with Ceres against the whole map (centres, bandwidths, weights), so that they take the
//    concentrated energy (sun, lamps) that wide uniform lobes cannot localise.
// 3. The weights of the uniform set and the free lobes are solved jointly (non-negative,
//    the energy constraint again); the free lobes are then refined once more against what
//    the uniform set leaves (map - uniform part), and the joint weights solved again.
// 4. Free lobes left without energy become pixel lobes (far narrower than a pixel) on the
//    pixels the fit misses most, and the joint weights are solved a last time: a sun of a
//    few pixels is then drawn as the map has it.
#include "compressor/light/light_quality.h"
#include "compressor/light/refine.h"
#include "core/image/image.h"
#include "core/srbf/lobe_set.h"

namespace brt {

struct LightFitOptions {
  int set_size = 642;  // an icosphere size: 12, 42, 162, 642, 2562, 10242
  // Free lobes on top of the uniform set; 0 = the uniform set alone; -1 = the default,
  // 64 or the set size when that is smaller.
  int free = -1;
  RefineOptions refine_options;
};

struct ShComparison {
  int order = 0;
  LightingQuality quality;
  double seconds = 0;
};

struct LightFit {
  int level = 0;
  LobeSet uniform;  // the uniform set alone (step 1)
  LightingQuality uniform_quality;
  double uniform_seconds = 0;

  LobeSet lobes;       // the result: the uniform set's lobes first, then `free_count` free lobes
  int free_count = 0;  // 0: lobes == uniform
  int sharp_pixels = 0;  // of the free lobes, the pixel lobes of step 0 (the last ones)
  LightingQuality quality;
  double seconds = 0;  // the whole fit
  RefineStats refine_stats;

  ShComparison sh;  // spherical harmonics with the coefficient count nearest to lobes.size()
};

// Throws brt::Error for a set size that is no icosphere level, or a free-lobe count out of
// 0..set size.
LightFit fit_lighting(const Image& map, const LightFitOptions& options);

}  // namespace brt
