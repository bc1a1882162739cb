#include "compressor/light/light_fit.h"

#include <chrono>

#include <fmt/format.h>

#include "compressor/light/lobe_weights.h"
#include "core/sh/spherical_harmonics.h"
#include "core/sphere/icosphere.h"
#include "core/sphere/latlong.h"
#include "core/util/error.h"

namespace brt {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double lobe_error(const Image& map, const LobeSet& lobes) {
  return latlong_relative_l2_error(map, render_latlong(lobes, map.width, map.height));
}

}  // namespace

ShComparison compare_with_sh(const Image& map, int coefficients) {
  const auto start = std::chrono::steady_clock::now();
  ShComparison out;
  out.order = sh_order_for_count(coefficients);
  const ShCoefficients sh = sh_project_latlong(map, out.order);
  out.seconds = seconds_since(start);
  out.relative_l2_error = latlong_relative_l2_error(map, sh_render_latlong(sh, map.width, map.height));
  return out;
}

LightFit fit_lighting(const Image& map, const LightFitOptions& options) {
  LightFit fit;
  fit.level = icosphere_level_for_size(options.set_size);
  if (fit.level < 0)
    throw Error(fmt::format("--set {}: expected an icosphere size: 12, 42, 162, 642, 2562 or 10242",
                            options.set_size));
  if (options.refine < 0 || options.refine > options.set_size)
    throw Error(fmt::format("--refine {}: expected 0 (off) .. {} (the uniform set's size)", options.refine,
                            options.set_size));
  auto start = std::chrono::steady_clock::now();
  fit.uniform = fit_lobe_weights(map, uniform_lobes(fit.level));
  fit.uniform_seconds = seconds_since(start);
  fit.uniform_error = lobe_error(map, fit.uniform);
  fit.uniform_sh = compare_with_sh(map, options.set_size);
  if (options.refine > 0) {
    RefineOptions refine = options.refine_options;
    refine.lobes = options.refine;
    start = std::chrono::steady_clock::now();
    fit.free_lobes = refine_lobes(map, fit.uniform, refine, &fit.refine_stats);
    fit.refine_seconds = seconds_since(start);
    fit.refined = true;
    fit.free_error = lobe_error(map, fit.free_lobes);
    fit.free_sh = compare_with_sh(map, options.refine);
  }
  return fit;
}

}  // namespace brt
