// SRBF lighting benchmarks on 1024 x 512 procedural skies: the time of the 642-lobe
// uniform fit and of a 64-lobe Ceres refinement, with the spherical-harmonics projection of
// the same map, timed in the same run, as the baseline; then the SRBF-vs-SH error table.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>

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
  RefineOptions options;
  options.lobes = 64;
  for (auto _ : state) benchmark::DoNotOptimize(refine_lobes(default_sky(), uniform, options));
}
BENCHMARK(BM_Refine64)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void print_error_table() {
  std::printf("SRBF vs spherical harmonics on 1024x512 skies (relative L2 error over the sphere)\n");
  std::printf("%-22s %10s %10s %8s %9s | %10s %10s %8s\n", "sky", "642 SRBF", "625 SH", "fit s", "fit/SH t",
              "64 free", "64 SH", "refine s");
  const struct {
    double elevation, turbidity;
  } skies[] = {{10, 2}, {30, 3}, {60, 6}};
  for (const auto& s : skies) {
    SkyOptions options;
    options.sun_elevation_deg = s.elevation;
    options.turbidity = s.turbidity;
    const Image sky = make_sky(options);
    LightFitOptions fit_options;
    fit_options.refine = 64;
    const LightFit fit = fit_lighting(sky, fit_options);
    char name[64];
    std::snprintf(name, sizeof name, "elev %2.0f turbidity %.0f", s.elevation, s.turbidity);
    std::printf("%-22s %10.6f %10.6f %8.2f %9.2f | %10.6f %10.6f %8.1f\n", name, fit.uniform_error,
                fit.uniform_sh.relative_l2_error, fit.uniform_seconds, fit.uniform_seconds / fit.uniform_sh.seconds,
                fit.free_error, fit.free_sh.relative_l2_error, fit.refine_seconds);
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
