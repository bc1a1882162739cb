// brt-compress light: fits SRBF lighting to a lat-long HDR map and writes a .brt asset.
#include <fmt/format.h>

#include "compressor/commands.h"
#include "compressor/light/light_fit.h"
#include "core/asset/atomic_file.h"
#include "core/asset/lighting_asset.h"
#include "core/image/environment_map.h"
#include "core/image/image_io.h"
#include "core/sphere/icosphere.h"

namespace brt {
namespace {

struct LightArgs {
  std::string input, output, preview;
  LightFitOptions fit;
};

void print_report(const LightArgs& args, const EnvironmentMap& map, const LightFit& fit) {
  fmt::print("input: {} ({} x {}), {} negative values clamped to 0\n", args.input, map.image.width,
             map.image.height, map.negative_values_clamped);
  fmt::print("uniform SRBF fit: {} lobes (icosphere level {}, bandwidth {:.4g})\n", fit.uniform.size(),
             fit.level, icosphere_bandwidth(fit.level));
  fmt::print("  relative L2 error {:.6f}   fit time {:.2f}s\n", fit.uniform_error, fit.uniform_seconds);
  fmt::print("  spherical harmonics order {} ({} coefficients): relative L2 error {:.6f}\n",
             fit.uniform_sh.order, (fit.uniform_sh.order + 1) * (fit.uniform_sh.order + 1),
             fit.uniform_sh.relative_l2_error);
  if (fit.refined) {
    fmt::print("refined free SRBFs: {} lobes, {} Ceres iterations in {} round(s) on {} samples\n",
               fit.free_lobes.size(), fit.refine_stats.iterations, fit.refine_stats.rounds, fit.refine_stats.samples);
    fmt::print("  relative L2 error {:.6f}   fit time {:.2f}s\n", fit.free_error, fit.refine_seconds);
    fmt::print("  spherical harmonics order {} ({} coefficients): relative L2 error {:.6f}\n",
               fit.free_sh.order, (fit.free_sh.order + 1) * (fit.free_sh.order + 1),
               fit.free_sh.relative_l2_error);
  }
}

std::vector<std::pair<std::string, std::string>> parameters(const LightArgs& args, const Image& map) {
  return {{"input", args.input},
          {"input_size", fmt::format("{}x{}", map.width, map.height)},
          {"set", std::to_string(args.fit.set_size)},
          {"refine", std::to_string(args.fit.refine)},
          {"refine_max_iterations", std::to_string(args.fit.refine_options.max_iterations)},
          {"refine_sample_budget", std::to_string(args.fit.refine_options.sample_budget)}};
}

void run_light(const LightArgs& args, const Invocation& invocation) {
  check_writable_destination(args.output);
  if (!args.preview.empty()) check_writable_destination(args.preview);
  EnvironmentMap map = load_environment_map(args.input);
  const LightFit fit = fit_lighting(map.image, args.fit);
  print_report(args, map, fit);
  LightingAsset asset;
  asset.basis = fit.refined ? LobeBasis::Free : LobeBasis::Uniform;
  asset.icosphere_level = fit.level;
  asset.lobes = fit.final_lobes();
  asset.source_width = map.image.width;
  asset.source_height = map.image.height;
  asset.relative_l2_error = fit.final_error();
  asset.uniform_relative_l2_error = fit.uniform_error;
  asset.sh_order = fit.final_sh().order;
  asset.sh_relative_l2_error = fit.final_sh().relative_l2_error;
  asset.negative_pixels_clamped = map.negative_values_clamped;
  write_lighting_asset(args.output, asset,
                       make_provenance(invocation.argc, invocation.argv, parameters(args, map.image)));
  fmt::print("wrote {}\n", args.output);
  if (!args.preview.empty()) {
    write_image(render_latlong(fit.final_lobes(), map.image.width, map.image.height), args.preview);
    fmt::print("wrote {}\n", args.preview);
  }
}

}  // namespace

Command add_light_command(CLI::App& parent, const Invocation& invocation) {
  CLI::App* app = parent.add_subcommand("light", "fit SRBF lighting to a lat-long HDR environment map");
  auto args = std::make_shared<LightArgs>();
  app->add_option("IN", args->input, "lat-long environment map (EXR, HDR, ...), width = 2 x height")->required();
  app->add_option("-o,--output", args->output, "output lighting asset (.brt)")->required();
  app->add_option("--set", args->fit.set_size, "uniform SRBF set size: 12, 42, 162, 642, 2562 or 10242")
      ->capture_default_str();
  app->add_option("--refine", args->fit.refine,
                  "then fit this many free lobes (centres, bandwidths, weights) with Ceres; 0 = off")
      ->capture_default_str();
  app->add_option("--refine-iterations", args->fit.refine_options.max_iterations,
                  "Levenberg-Marquardt iterations per refinement round (up to three rounds)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app->add_option("--refine-samples", args->fit.refine_options.sample_budget,
                  "residual samples for the refinement: a quadtree of the map, at full resolution where it has detail")
      ->check(CLI::Range(64, 10000000))
      ->capture_default_str();
  app->add_option("--preview", args->preview, "write the reconstructed map here (EXR)");
  return {app, [args, invocation] { run_light(*args, invocation); }};
}

}  // namespace brt
