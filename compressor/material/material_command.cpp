// brt-compress material: compress a BTF (+ VOTF) dataset into one material asset.
#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "compressor/commands.h"
#include "compressor/dataset/dataset.h"
#include "compressor/facts/output_facts.h"
#include "compressor/tensor/compress.h"
#include "compressor/tensor/model_error.h"
#include "core/asset/material_asset.h"
#include "core/meso/tile_geometry.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/finite_options.h"

namespace brt {
namespace {

struct MaterialArgs {
  std::string dataset, output, method = "cta";
  std::vector<std::size_t> btf_ranks = {16, 16, 16, 16, 3}, votf_ranks = {16, 16, 16};
  int clusters = 8, k = 2, max_iterations = 20, cluster_iterations = 20;
  double threshold = 0;
  std::uint64_t seed = 1;
  bool keep_votf = false;  // store a VOTF even where coverage is complete (to check the skip)
};

TensorAsset compress(const Tensor& x, std::vector<std::size_t> ranks, int view_mode, const MaterialArgs& a) {
  for (std::size_t m = 0; m < ranks.size(); ++m)
    ranks[m] = std::min(ranks[m] == 0 ? x.shape()[m] : ranks[m], x.shape()[m]);
  CompressionSettings s;
  s.method = a.method;
  s.tucker.ranks = ranks;
  s.tucker.max_iterations = a.max_iterations;
  s.mode = view_mode;
  s.clusters = std::min<int>(a.clusters, static_cast<int>(x.shape()[view_mode]));
  s.k = a.k;
  s.threshold = a.threshold;
  s.cluster_iterations = a.cluster_iterations;
  s.seed = a.seed;
  TensorAsset asset = compress_tensor(x, s);
  const ModelError error = checked_model_error(x, asset.model, a.dataset);
  asset.relative_error = error.relative;
  asset.psnr_db = error.psnr_db;
  return asset;
}

bool coverage_complete(const MesoDataset& d) {
  for (const std::vector<float>& view : d.votf)
    for (float sd : view)
      if (sd <= 0) return false;
  return true;
}

std::string report_line(const char* what, const Tensor& x, const TensorAsset& t, const MaterialArgs& a) {
  const std::size_t raw = x.size() * sizeof(float), compressed = model_bytes(t.model);
  const std::size_t requested = a.method == "nsvd" ? 1 : std::min<std::size_t>(a.clusters, x.shape()[t.model.mode]);
  std::string line =
      fmt::format("{}: {} -> {} clusters, relative error {:.6g}, PSNR {:.2f} dB, {} -> {} bytes ({:.1f}:1)", what,
                  shape_text(x.shape()), t.model.clusters.size(), t.relative_error, t.psnr_db, raw, compressed,
                  double(raw) / compressed);
  if (t.model.clusters.size() < requested)
    line += fmt::format(" ({} clusters requested: only {} distinct views)", requested, t.model.clusters.size());
  return line;
}

// A compressed tensor's facts, with its raw size and the clusters asked for (the sidecar).
nlohmann::json compressed_facts(const Tensor& x, const TensorAsset& t, const MaterialArgs& a) {
  nlohmann::json f = tensor_facts(t);
  f["raw_bytes"] = x.size() * sizeof(float);
  f["clusters"] = t.model.clusters.size();
  f["clusters_asked"] = a.method == "nsvd" ? 1 : std::min<std::size_t>(a.clusters, x.shape()[t.model.mode]);
  return f;
}

void run_material(const MaterialArgs& a, const Invocation& invocation) {
  check_output_paths({a.dataset}, {a.output, sidecar_path(a.output)});
  if (a.btf_ranks.size() != 5) throw Error("--btf-ranks: expected 5 ranks (light, view, x, y, rgb)");
  if (a.votf_ranks.size() != 3) throw Error("--votf-ranks: expected 3 ranks (view, x, y)");
  const MesoDataset d = read_dataset(a.dataset);
  MaterialAsset m;
  for (const Direction& l : d.lights) m.lights.push_back(l.vector);
  for (const Direction& v : d.views) m.views.push_back(v.vector);
  m.width = d.width;
  m.height = d.height;
  m.tile_size[0] = d.tile_size[0];
  m.tile_size[1] = d.tile_size[1];
  m.units = d.units;
  m.cosine_included = d.cosine_included;
  m.tile = d.tile;
  m.tile.path = m.tile.path.empty()
                    ? ""
                    : rebase_tile_path(d.tile.path, a.dataset, std::filesystem::path(a.output).parent_path().string());
  const auto start = std::chrono::steady_clock::now();
  const Tensor btf = btf_tensor(d);
  m.btf = compress(btf, a.btf_ranks, 1, a);
  fmt::print("{}\n", report_line("BTF", btf, m.btf, a));
  nlohmann::json facts = {
      {"dataset", a.dataset}, {"method", a.method}, {"btf", compressed_facts(btf, m.btf, a)}, {"votf", nullptr}};
  std::string votf_note;
  if (d.votf.empty()) {
    votf_note = "none: the dataset has no VOTF";
    m.dataset_had_votf = false;
  } else if (!a.keep_votf && coverage_complete(d)) {
    votf_note = "not stored: coverage is complete (no holes or silhouettes at any view)";
  } else {
    const Tensor votf = votf_tensor(d);
    m.votf = compress(votf, a.votf_ranks, 0, a);
    fmt::print("{}\n", report_line("VOTF", votf, *m.votf, a));
    facts["votf"] = compressed_facts(votf, *m.votf, a);
    votf_note = fmt::format("relative error {:.6g}", m.votf->relative_error);
  }
  if (!m.votf) fmt::print("VOTF: {}\n", votf_note);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print("method {}, compressed in {:.2f}s\n", a.method, seconds);
  std::vector<std::pair<std::string, std::string>> parameters = {
      {"dataset", a.dataset},
      {"method", a.method},
      {"btf_ranks", shape_text(a.btf_ranks)},
      {"votf_ranks", shape_text(a.votf_ranks)},
      {"clusters", std::to_string(a.clusters)},
      {"k", std::to_string(a.k)},
      {"threshold", fmt::format("{}", a.threshold)},
      {"seed", std::to_string(a.seed)},
      {"btf_relative_error", fmt::format("{:.6g}", m.btf.relative_error)},
      {"votf", votf_note}};
  for (const auto& [key, value] : d.generation) parameters.emplace_back("dataset." + key, value);
  facts["votf_note"] = votf_note;
  facts["seconds"] = seconds;
  OutputGroup files;  // the asset and its sidecar together
  write_material_asset(files.add(a.output), m, make_provenance(invocation.argc, invocation.argv, parameters));
  write_sidecar(files, a.output, facts);
  files.commit();
  fmt::print("wrote {}\n", a.output);
}

}  // namespace

Command add_material_command(CLI::App& parent, const Invocation& invocation) {
  CLI::App* app = parent.add_subcommand("material", "compress a BTF + VOTF dataset into a material asset (.brt)");
  auto a = std::make_shared<MaterialArgs>();
  app->add_option("DATASET_DIR", a->dataset, "dataset folder (from brt-compress meso or import)")->required();
  app->add_option("-o,--output", a->output, "material asset (.brt)")->required();
  app->add_option("--method", a->method, "nsvd, cta or kcta (clustered along the view mode)")
      ->check(CLI::IsMember({"nsvd", "cta", "kcta"}))
      ->capture_default_str();
  app->add_option("--btf-ranks", a->btf_ranks, "BTF core ranks: light,view,x,y,rgb (0 = full; clamped to the extents)")
      ->delimiter(',')
      ->check(kWholeNumber)
      ->capture_default_str();
  app->add_option("--votf-ranks", a->votf_ranks, "VOTF core ranks: view,x,y")
      ->delimiter(',')
      ->check(kWholeNumber)
      ->capture_default_str();
  app->add_option("--clusters", a->clusters, "cta/kcta: clusters of views (at most the view count)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app->add_option("--k", a->k, "kcta: most clusters per view")->check(CLI::Range(1, 64))->capture_default_str();
  app->add_option("--threshold", a->threshold, "kcta: relative residual at which a view stops adding clusters")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app->add_option("--cluster-iterations", a->cluster_iterations, "cta/kcta: most fit-and-code alternations")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app->add_option("--max-iterations", a->max_iterations, "HOOI iterations per Tucker fit")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  app->add_option("--seed", a->seed, "seed of the k-means initialisation")->check(kWholeNumber)->capture_default_str();
  app->add_flag("--keep-votf", a->keep_votf,
                "store the VOTF even when coverage is complete (by default it is left out: it would reject nothing)");
  return {app, [a, invocation] { run_material(*a, invocation); }};
}

}  // namespace brt
