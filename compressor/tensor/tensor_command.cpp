// brt-compress tensor / decompress: compress a .npy tensor into a .brt model and back.
#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>

#include "compressor/commands.h"
#include "compressor/tensor/compress.h"
#include "compressor/tensor/model_error.h"
#include "core/asset/tensor_asset.h"
#include "core/tensor/npy.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/finite_options.h"

namespace brt {
namespace {

struct TensorArgs {
  std::string input, output, method = "nsvd";
  std::vector<std::size_t> ranks;
  double error_target = 0;
  int mode = 0, clusters = 8, k = 2, max_iterations = 50, cluster_iterations = 20;
  double threshold = 0;
  std::uint64_t seed = 1;
};

void check_finite(const Tensor& x, const std::string& path) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw Error(fmt::format("{}: element {} (flat C-order index) is {}: tensors must be finite", path, i,
                              std::isnan(x[i]) ? "NaN" : "infinite"));
}

std::string ranks_text(const ClusteredTucker& model) {
  std::string text;
  for (std::size_t c = 0; c < model.clusters.size() && c < 4; ++c)
    text += (c ? ", " : "") + shape_text(model.clusters[c].core.shape());
  if (model.clusters.size() > 4) text += ", ...";
  return text;
}

void run_tensor(const TensorArgs& args, const Invocation& invocation) {
  check_output_paths({args.input}, {args.output});
  const Tensor x = read_npy(args.input);
  check_finite(x, args.input);
  TuckerOptions tucker;
  tucker.ranks = args.ranks;
  tucker.error_target = args.error_target;
  tucker.max_iterations = args.max_iterations;
  bool clamped = false;
  TuckerOptions fixed = tucker;
  fixed.error_target = 0;  // only the clamping matters here; the fit searches ranks itself
  effective_ranks(x, fixed, &clamped);
  if (clamped) fmt::print(stderr, "warning: --ranks above a mode's extent were clamped to the extent\n");
  if (args.mode < 0 || args.mode >= x.order())
    throw Error(fmt::format("--cluster-mode {}: the tensor {} has modes 0..{}", args.mode, shape_text(x.shape()),
                            x.order() - 1));
  const auto start = std::chrono::steady_clock::now();
  const CompressionSettings settings{
      args.method, tucker, args.mode, args.clusters, args.k, args.cluster_iterations, args.threshold, args.seed};
  ClusteredStats stats;
  TensorAsset asset = compress_tensor(x, settings, &stats);
  if (args.method != "nsvd") {
    fmt::print("clustering: {} iterations, {:.2f} terms per slice on average\n", stats.iterations, stats.mean_terms);
    if (stats.clusters < args.clusters)
      fmt::print("clusters: {} requested, {} used (the slices along mode {} have only {} distinct values)\n",
                 args.clusters, stats.clusters, args.mode, stats.clusters);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const ModelError error = checked_model_error(x, asset.model, args.input);
  asset.relative_error = error.relative;
  asset.psnr_db = error.psnr_db;
  const std::size_t raw = x.size() * sizeof(float), compressed = model_bytes(asset.model);
  fmt::print("input: {} ({}, {} bytes)\n", args.input, shape_text(x.shape()), raw);
  fmt::print("method: {}, clustered along mode {}, {} cluster(s), at most {} term(s) per slice\n",
             method_name(asset.model.method), asset.model.mode, asset.model.clusters.size(), asset.max_terms);
  fmt::print("core ranks: {}\n", ranks_text(asset.model));
  fmt::print("relative Frobenius error {:.6g}, PSNR {:.2f} dB\n", asset.relative_error, asset.psnr_db);
  fmt::print("compressed {} bytes, ratio {:.2f}:1\n", compressed, double(raw) / compressed);
  fmt::print("fit time {:.2f}s, reconstruction cost {} multiply-adds per element\n", seconds,
             element_multiply_adds(asset.model));
  const std::vector<std::pair<std::string, std::string>> parameters = {
      {"input", args.input},
      {"method", args.method},
      {"ranks", shape_text(args.ranks)},
      {"error_target", fmt::format("{}", args.error_target)},
      {"cluster_mode", std::to_string(args.mode)},
      {"clusters", std::to_string(args.clusters)},
      {"k", std::to_string(args.k)},
      {"threshold", fmt::format("{}", args.threshold)},
      {"max_iterations", std::to_string(args.max_iterations)},
      {"cluster_iterations", std::to_string(args.cluster_iterations)},
      {"seed", std::to_string(args.seed)}};
  write_tensor_asset(args.output, asset, make_provenance(invocation.argc, invocation.argv, parameters));
  fmt::print("wrote {}\n", args.output);
}

}  // namespace

Command add_tensor_command(CLI::App& parent, const Invocation& invocation) {
  CLI::App* app =
      parent.add_subcommand("tensor", "compress a tensor (.npy) with N-SVD, CTA or K-CTA into a .brt model");
  auto args = std::make_shared<TensorArgs>();
  app->add_option("IN", args->input, ".npy tensor: float32 or float64, C order, order 1..5")->required();
  app->add_option("-o,--output", args->output, "output tensor model (.brt)")->required();
  app->add_option("--method", args->method,
                  "nsvd (one Tucker model), cta (clustered) or kcta (up to K clusters per slice)")
      ->check(CLI::IsMember({"nsvd", "cta", "kcta"}))
      ->capture_default_str();
  app->add_option("--ranks", args->ranks, "core ranks per mode, comma separated (0 = full)")
      ->delimiter(',')
      ->check(kWholeNumber);
  app->add_option("--error-target", args->error_target,
                  "choose ranks (at most --ranks) for this relative error of the HOSVD bound")
      ->check(CLI::Range(0.0, 1.0));
  app->add_option("--cluster-mode", args->mode, "mode whose slices are clustered (and carry per-slice coefficients)")
      ->capture_default_str();
  app->add_option("--clusters", args->clusters, "clusters for cta and kcta")->capture_default_str();
  app->add_option("--k", args->k, "kcta: most clusters coding one slice (the run-time cost bound)")
      ->capture_default_str();
  app->add_option("--threshold", args->threshold,
                  "kcta: stop adding terms once a slice's relative residual is this small")
      ->capture_default_str();
  app->add_option("--cluster-iterations", args->cluster_iterations,
                  "cta/kcta: most fit-and-code alternations (per phase: cta, then kcta)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app->add_option("--max-iterations", args->max_iterations, "HOOI iterations per Tucker fit")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  app->add_option("--seed", args->seed, "seed of the k-means initialisation")
      ->check(kWholeNumber)
      ->capture_default_str();
  return {app, [args, invocation] { run_tensor(*args, invocation); }};
}

Command add_decompress_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("decompress", "reconstruct the full tensor of a .brt tensor model as .npy");
  auto args = std::make_shared<std::pair<std::string, std::string>>();
  app->add_option("IN", args->first, "tensor model (.brt)")->required();
  app->add_option("-o,--output", args->second, "output .npy (float32, C order)")->required();
  return {app, [args] {
            check_output_paths({args->first}, {args->second});
            const TensorAsset asset = read_tensor_asset(args->first);
            write_npy(reconstruct(asset.model), args->second);
            fmt::print("wrote {} ({})\n", args->second, shape_text(asset.model.shape));
          }};
}

}  // namespace brt
