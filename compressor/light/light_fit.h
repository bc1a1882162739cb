#pragma once
// The whole lighting fit behind `brt-compress light`: a uniform SRBF set by non-negative
// least squares, optionally refined into free lobes, each compared with spherical
// harmonics of the nearest coefficient count. Errors are relative L2 over the sphere.
#include "compressor/light/refine.h"
#include "core/image/image.h"
#include "core/srbf/lobe_set.h"

namespace brt {

struct LightFitOptions {
  int set_size = 642;  // an icosphere size: 12, 42, 162, 642, 2562, 10242
  int refine = 0;      // free lobes to refine into; 0 = none
  RefineOptions refine_options;
};

struct ShComparison {
  int order = 0;
  double relative_l2_error = 0;
  double seconds = 0;
};

struct LightFit {
  int level = 0;
  LobeSet uniform;
  double uniform_error = 0;
  double uniform_seconds = 0;
  ShComparison uniform_sh;

  bool refined = false;
  LobeSet free_lobes;
  double free_error = 0;
  double refine_seconds = 0;
  RefineStats refine_stats;
  ShComparison free_sh;

  const LobeSet& final_lobes() const { return refined ? free_lobes : uniform; }
  double final_error() const { return refined ? free_error : uniform_error; }
  const ShComparison& final_sh() const { return refined ? free_sh : uniform_sh; }
};

// Throws brt::Error for a set size that is no icosphere level, or a refine count outside
// 1..set size.
LightFit fit_lighting(const Image& map, const LightFitOptions& options);

// Spherical harmonics with the coefficient count nearest to `coefficients` (order <= 30).
ShComparison compare_with_sh(const Image& map, int coefficients);

}  // namespace brt
