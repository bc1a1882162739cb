#pragma once
// Free-form SRBF refinement: N lobes whose centres, bandwidths and RGB weights are all
// optimised with Ceres (Levenberg-Marquardt): centres on ceres::SphereManifold<3>,
// log-bandwidths bounded to [1e-6, 1e6], weights bounded below by 0.
#include "core/image/image.h"
#include "core/srbf/lobe_set.h"

namespace brt {

struct RefineOptions {
  int max_iterations = 30;  // per round
  int rounds = 3;           // later rounds only run when lobes died and were re-seeded
  // Residual samples (see adaptive_samples.h): full resolution where the map has detail.
  int sample_budget = 8192;
};

struct RefineStats {
  int rounds = 0;
  int iterations = 0;
  int samples = 0;
};

// Refines the lobes `initial` against `target`. Lobes that end
// a round without energy are moved to where the fit misses most, chosen among the lobes of
// `candidates` (a uniform fit of the same map).
LobeSet refine_lobes(const Image& target, const LobeSet& initial, const LobeSet& candidates,
                     const RefineOptions& options, RefineStats* stats = nullptr);

// The `count` lobes of `fit` with the most energy (luminance of weight x integral), in
// decreasing order; ties keep the lower index first.
LobeSet brightest_lobes(const LobeSet& fit, int count);

}  // namespace brt
