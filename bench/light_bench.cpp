// SRBF lighting benchmarks on 1024 x 512 procedural skies: the time of the 642-lobe
// uniform fit and of a 64-lobe Ceres refinement, with the spherical-harmonics projection of
// the same map, timed in the same run, as the baseline; then the table of the light
// command's report (L2, energy, irradiance and glossy errors) for uniform, hybrid and SH.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "compressor/light/light_fit.h"
#include "compressor/light/lobe_weights.h"
#include "compressor/sky/sky_model.h"
#include "core/sh/spherical_harmonics.h"
#include "core/util/progress.h"

namespace brt {
namespace {

const Image& default_sky() {
  static const Image sky = make_sky(SkyOptions{});
  return sky;
}

void BM_ShProjection625(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(sh_project_latlong(default_sky(), 24));
}
BENCHMARK(BM_ShProjection625)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_UniformFit642(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(fit_lobe_weights(default_sky(), uniform_lobes(3)));
}
BENCHMARK(BM_UniformFit642)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Refine64(benchmark::State& state) {
  const LobeSet uniform = fit_lobe_weights(default_sky(), uniform_lobes(3));
  const RefineOptions options;
  for (auto _ : state)
    benchmark::DoNotOptimize(refine_lobes(default_sky(), brightest_lobes(uniform, 64), uniform, options));
}
BENCHMARK(BM_Refine64)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void print_row(const char* sky, const std::string& fit, const LightingQuality& q, double seconds) {
  std::printf("%-22s %-22s %9.5f %9.5f %10.5f %9.5f %8.2f\n", sky, fit.c_str(), q.l2, q.energy_ratio,
              q.irradiance_error, q.glossy_error, seconds);
}

void print_error_table() {
  std::printf(
      "Lighting fits of 1024x512 skies (relative L2 over the sphere; irradiance and glossy over 512 normals)\n");
  std::printf("%-22s %-22s %9s %9s %10s %9s %8s\n", "sky", "fit", "L2", "energy", "irradiance", "glossy", "time s");
  const struct { double elevation, turbidity; } skies[] = {{10, 2}, {30, 3}, {60, 6}, {45, 10}};
  for (const auto& s : skies) {
    SkyOptions options;
    options.sun_elevation_deg = s.elevation;
    options.turbidity = s.turbidity;
    const Image sky = make_sky(options);
    const LightFit fit = fit_lighting(sky, LightFitOptions{});
    char name[64];
    std::snprintf(name, sizeof name, "elev %2.0f turbidity %2.0f", s.elevation, s.turbidity);
    print_row(name, "uniform 642", fit.uniform_quality, fit.uniform_seconds);
    print_row(name, "hybrid 642 + 64", fit.quality, fit.seconds);
    print_row(name, "SH L=" + std::to_string(fit.sh.order), fit.sh.quality, fit.sh.seconds);
    std::printf("%-22s hybrid / SH: L2 %.3f, glossy %.3f\n", name, fit.quality.l2 / fit.sh.quality.l2,
                fit.quality.glossy_error / fit.sh.quality.glossy_error);
  }
  std::fflush(stdout);
}

}  // namespace
}  // namespace brt

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  brt::Progress::set_enabled(false);
  brt::print_error_table();
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
