#pragma once
// Free-form SRBF refinement: N lobes whose centres, bandwidths and RGB weights are all
// optimised with Ceres (Levenberg-Marquardt): centres on ceres::SphereManifold<3>,
// log-bandwidths bounded to [1e-6, 1e6], weights bounded below by 0. The lobes start as the
// N brightest lobes of a uniform fit.
#include "core/image/image.h"
#include "core/srbf/lobe_set.h"

namespace brt {

struct RefineOptions {
  int lobes = 64;
  int max_iterations = 30;  // per round; up to three rounds
  // Residual samples (see adaptive_samples.h): full resolution where the map has detail.
  int sample_budget = 8192;
};

struct RefineStats {
  int rounds = 0;
  int iterations = 0;
  int samples = 0;
};

LobeSet refine_lobes(const Image& map, const LobeSet& uniform_fit, const RefineOptions& options,
                     RefineStats* stats = nullptr);

// The `count` lobes of `fit` with the most energy (luminance of weight x integral), in
// decreasing order; ties keep the lower index first.
LobeSet brightest_lobes(const LobeSet& fit, int count);

}  // namespace brt
