// brt-compress light: fits SRBF lighting to a lat-long HDR map and writes a .brt asset.
#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include "compressor/commands.h"
#include "compressor/facts/output_facts.h"
#include "compressor/light/light_fit.h"
#include "core/asset/lighting_asset.h"
#include "core/image/environment_map.h"
#include "core/image/image_io.h"
#include "core/sphere/icosphere.h"
#include "core/util/atomic_file.h"
#include "core/util/crc.h"

namespace brt {
namespace {

struct LightArgs {
  std::string input, output, preview;
  LightFitOptions fit;
};

void print_quality_row(const std::string& name, const LightingQuality& q, double seconds) {
  fmt::print("  {:<34} {:>10.6f} {:>10.6f} {:>11.6f} {:>10.6f} {:>8.2f}\n", name, q.l2, q.energy_ratio,
             q.irradiance_error, q.glossy_error, seconds);
}

void print_report(const LightArgs& args, const EnvironmentMap& map, const LightFit& fit) {
  fmt::print("input: {} ({} x {}), {} negative values clamped to 0\n", args.input, map.image.width, map.image.height,
             map.negative_values_clamped);
  fmt::print("uniform set: {} lobes (icosphere level {}, bandwidth {:.4g})", fit.uniform.size(), fit.level,
             icosphere_bandwidth(fit.level));
  if (fit.free_count > 0)
    fmt::print(
        "; {} free lobes: {} sharp pixels (over 100 x the mean radiance) as pixel lobes of their exact energy, {} "
        "refined with Ceres ({} iterations in {} round(s) on {} samples)",
        fit.free_count, fit.sharp_pixels, fit.free_count - fit.sharp_pixels, fit.refine_stats.iterations,
        fit.refine_stats.rounds, fit.refine_stats.samples);
  fmt::print(
      "\nerrors against the map (relative L2 over the sphere; irradiance and glossy (lambda {:g}) over 512 "
      "normals):\n",
      kGlossyBandwidth);
  fmt::print("  {:<34} {:>10} {:>10} {:>11} {:>10} {:>8}\n", "fit", "L2", "energy", "irradiance", "glossy", "time s");
  print_quality_row(fmt::format("uniform {} (NNLS, energy kept)", fit.uniform.size()), fit.uniform_quality,
                    fit.uniform_seconds);
  if (fit.free_count > 0)
    print_quality_row(fmt::format("hybrid {} + {} free", fit.uniform.size(), fit.free_count), fit.quality, fit.seconds);
  const int coefficients = (fit.sh.order + 1) * (fit.sh.order + 1);
  print_quality_row(fmt::format("spherical harmonics L={} ({})", fit.sh.order, coefficients), fit.sh.quality,
                    fit.sh.seconds);
}

LightingErrors errors_of(const LightingQuality& q) {
  return {q.l2, q.energy_ratio, q.irradiance_error, q.glossy_error};
}

nlohmann::json quality_facts(const LightingQuality& q, double seconds) {
  return {{"relative_l2", q.l2},
          {"energy_ratio", q.energy_ratio},
          {"irradiance", q.irradiance_error},
          {"glossy", q.glossy_error},
          {"seconds", seconds}};
}

// What the report's table says, as data (the sidecar).
nlohmann::json fit_facts(const LightArgs& args, const EnvironmentMap& map, const LightFit& fit) {
  double widest = 0, narrowest = 0;
  for (const Lobe& l : fit.lobes) narrowest = std::max(narrowest, l.bandwidth);
  widest = fit.lobes.empty() ? 0 : fit.lobes.front().bandwidth;
  for (const Lobe& l : fit.lobes) widest = std::min(widest, l.bandwidth);
  return {{"input", args.input},
          {"size", {map.image.width, map.image.height}},
          {"negative_values_clamped", map.negative_values_clamped},
          {"set", fit.uniform.size()},
          {"icosphere_level", fit.level},
          {"uniform_bandwidth", icosphere_bandwidth(fit.level)},
          {"free_lobes", fit.free_count},
          {"sharp_pixels", fit.sharp_pixels},
          {"lobes", fit.lobes.size()},
          {"bandwidth", {widest, narrowest}},
          {"refine",
           {{"iterations", fit.refine_stats.iterations},
            {"rounds", fit.refine_stats.rounds},
            {"samples", fit.refine_stats.samples}}},
          {"uniform", quality_facts(fit.uniform_quality, fit.uniform_seconds)},
          {"hybrid", fit.free_count > 0 ? quality_facts(fit.quality, fit.seconds) : nlohmann::json()},
          {"sh",
           {{"order", fit.sh.order},
            {"coefficients", (fit.sh.order + 1) * (fit.sh.order + 1)},
            {"fit", quality_facts(fit.sh.quality, fit.sh.seconds)}}},
          {"seconds", fit.seconds}};
}

std::vector<std::pair<std::string, std::string>> parameters(const LightArgs& args, const Image& map) {
  return {{"input", args.input},
          {"input_size", fmt::format("{}x{}", map.width, map.height)},
          {"set", std::to_string(args.fit.set_size)},
          {"free", args.fit.free < 0 ? "default" : std::to_string(args.fit.free)},
          {"refine_max_iterations", std::to_string(args.fit.refine_options.max_iterations)},
          {"refine_sample_budget", std::to_string(args.fit.refine_options.sample_budget)}};
}

void run_light(const LightArgs& args, const Invocation& invocation) {
  std::vector<std::string> outputs = {args.output, sidecar_path(args.output)};
  if (!args.preview.empty()) {
    check_image_format(args.preview);
    outputs.push_back(args.preview);
  }
  check_output_paths({args.input}, outputs);
  EnvironmentMap map = load_environment_map(args.input);
  fmt::print("fitting {} ({} x {}) with {} uniform lobes", args.input, map.image.width, map.image.height,
             args.fit.set_size);
  if (args.fit.free != 0) fmt::print(" and free lobes");
  fmt::print("\n");
  std::fflush(stdout);  // what is being done, before the minute it may take
  const LightFit fit = fit_lighting(map.image, args.fit);
  print_report(args, map, fit);
  LightingAsset asset;
  asset.basis = fit.free_count > 0 ? LobeBasis::Hybrid : LobeBasis::Uniform;
  asset.icosphere_level = fit.level;
  asset.free_lobes = fit.free_count;
  asset.lobes = fit.lobes;
  asset.source_width = map.image.width;
  asset.source_height = map.image.height;
  asset.errors = errors_of(fit.quality);
  asset.uniform_relative_l2_error = fit.uniform_quality.l2;
  asset.sh_order = fit.sh.order;
  asset.sh_errors = errors_of(fit.sh.quality);
  asset.negative_pixels_clamped = map.negative_values_clamped;
  asset.source_path = args.input;  // a renderer lighting a scene with it can tell another map
  asset.source_crc = file_crc32(args.input);
  // The asset, its sidecar and the preview appear together or not at all.
  OutputGroup files;
  write_lighting_asset(files.add(args.output), asset,
                       make_provenance(invocation.argc, invocation.argv, parameters(args, map.image)));
  write_sidecar(files, args.output, fit_facts(args, map, fit));
  if (!args.preview.empty())
    write_image(render_latlong_average(fit.lobes, map.image.width, map.image.height), files.add(args.preview));
  files.commit();
  fmt::print("wrote {}\n", args.output);
  if (!args.preview.empty()) fmt::print("wrote {}\n", args.preview);
}

}  // namespace

Command add_light_command(CLI::App& parent, const Invocation& invocation) {
  CLI::App* app = parent.add_subcommand("light", "fit SRBF lighting to a lat-long HDR environment map");
  auto args = std::make_shared<LightArgs>();
  app->add_option("IN", args->input, "lat-long environment map (EXR, HDR, ...), width = 2 x height")->required();
  app->add_option("-o,--output", args->output, "output lighting asset (.brt)")->required();
  app->add_option("--set", args->fit.set_size, "uniform SRBF set size: 12, 42, 162, 642, 2562 or 10242")
      ->capture_default_str();
  app->add_option("--free", args->fit.free,
                  "free lobes (centres, bandwidths, weights fitted with Ceres) on top of the uniform set, for the "
                  "concentrated light (sun, lamps); 0 = the uniform set alone; default 64 (at most the set size)")
      ->check(CLI::Range(0, 10242));
  app->add_option("--refine-iterations", args->fit.refine_options.max_iterations,
                  "Levenberg-Marquardt iterations per refinement round")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app->add_option("--refine-samples", args->fit.refine_options.sample_budget,
                  "residual samples for the refinement: a quadtree of the map, at full resolution where it has detail")
      ->check(CLI::Range(64, 10000000))
      ->capture_default_str();
  app->add_option("--preview", args->preview,
                  "write the fit here (float EXR): each pixel the average of the fitted function over it");
  return {app, [args, invocation] { run_light(*args, invocation); }};
}

}  // namespace brt
