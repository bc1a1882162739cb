// brt-compress transfer: the macro-scale radiance transfer of a scene's objects (direct +
// interreflection orders), projected onto a uniform SRBF set and compressed along the
// vertices with the tensor engine, into one Transfer asset.
#include <fmt/format.h>
#include <zlib.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <memory>

#include "compressor/commands.h"
#include "compressor/tensor/compress.h"
#include "compressor/tensor/model_error.h"
#include "compressor/transfer/bounce_transfer.h"
#include "core/asset/atomic_file.h"
#include "core/asset/transfer_asset.h"
#include "core/meso/tile_geometry.h"
#include "core/sphere/icosphere.h"
#include "core/util/error.h"
#include "core/util/finite_options.h"

namespace brt {
namespace {

struct TransferArgs {
  std::string scene, output, method = "cta";
  int srbf = 642, bounces = 2, directions = 8192, bounce_directions = 1024, clusters = 0, k = 2;
  std::vector<std::size_t> ranks = {64, 12};
  double memory_limit_gb = 8;
  std::uint64_t seed = 1;
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::uint32_t file_crc(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return static_cast<std::uint32_t>(
      crc32_z(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
}

// The raw transfer this version holds in memory (the current sum, the previous order and
// the order being computed), refused above the limit before any work.
void check_memory(const TransferScene& scene, std::size_t lobes, const TransferArgs& a) {
  double bytes = 0;
  for (const TransferObject& t : scene.objects())
    bytes += 3.0 * static_cast<double>(t.object->mesh.vertex_count() * t.light_basis_size() * lobes) * sizeof(float);
  bytes *= a.bounces > 0 ? 3 : 1;
  if (bytes > a.memory_limit_gb * (1u << 30))
    throw Error(
        fmt::format("{}: the raw transfer needs about {:.1f} GB in memory, above --memory-limit {:g} GB (this "
                    "version keeps it in memory: fewer vertices, fewer lobes, or a higher limit)",
                    a.scene, bytes / (1u << 30), a.memory_limit_gb));
}

// One object's transfer of every order summed, as (3 x light basis) x lobes x vertices.
Tensor transfer_tensor(const std::vector<RgbTransfer>& vertices) {
  const std::size_t rows = static_cast<std::size_t>(vertices.front()[0].rows()),
                    lobes = static_cast<std::size_t>(vertices.front()[0].cols());
  Tensor x({3 * rows, lobes, vertices.size()});
  for (std::size_t v = 0; v < vertices.size(); ++v)
    for (std::size_t ch = 0; ch < 3; ++ch)
      for (std::size_t r = 0; r < rows; ++r)
        for (std::size_t k = 0; k < lobes; ++k)
          x[((ch * rows + r) * lobes + k) * vertices.size() + v] =
              vertices[v][ch](static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k));
  return x;
}

TransferObjectAsset compress_object(const Scene& scene, const TransferObject& t, const std::vector<RgbTransfer>& total,
                                    const TransferArgs& a) {
  const Tensor x = transfer_tensor(total);
  const std::size_t vertices = total.size();
  CompressionSettings s;
  s.method = a.method;
  s.mode = 2;
  s.tucker.ranks = {0, std::min(a.ranks[0], x.shape()[1]), std::min(a.ranks[1], vertices)};
  // As the spec's 100-180 clusters for tens of thousands of vertices: one per 200 vertices.
  s.clusters = a.clusters > 0 ? a.clusters : static_cast<int>(std::clamp<std::size_t>(vertices / 200, 1, 180));
  s.clusters = std::min<int>(s.clusters, static_cast<int>(vertices));
  s.k = a.k;
  s.seed = a.seed;
  TransferObjectAsset o;
  o.name = t.object->name;
  o.vertex_count = static_cast<std::uint32_t>(vertices);
  o.mesh_crc = mesh_crc(t.object->mesh);
  o.light_basis_size = static_cast<std::uint32_t>(t.light_basis_size());
  const Material& m = scene.materials[t.object->material];
  if (t.bi_scale()) {
    o.material = m.bi_scale.asset;
    o.material_crc = file_crc(m.bi_scale.asset);
    o.tile_size = m.bi_scale.tile_size;
    for (std::size_t c = 0; c < m.bi_scale.material->btf.model.clusters.size(); ++c)
      o.light_basis_offsets.push_back(static_cast<std::uint32_t>(t.evaluator->light_basis_offset(c)));
  } else {
    o.material = "lambert";
    o.light_basis_offsets = {0};
  }
  o.model = compress_tensor(x, s);
  const ModelError e = checked_model_error(x, o.model.model, "the transfer of '" + o.name + "'");
  o.model.relative_error = o.compression_error = e.relative;
  o.model.psnr_db = e.psnr_db;
  return o;
}

void run_transfer(const TransferArgs& a, const Invocation& invocation) {
  check_output_paths({a.scene}, {a.output});
  if (a.ranks.size() != 2) throw Error("--ranks: expected 2 ranks (lobes, vertices)");
  const auto start = std::chrono::steady_clock::now();
  const Scene scene = load_scene(a.scene);
  const TransferScene ts(scene);
  const SrbfProjector projector(a.srbf, a.directions);
  check_memory(ts, projector.lobe_count(), a);
  double projection_error = 0;
  std::uint64_t rays = 0;
  const auto direct_start = std::chrono::steady_clock::now();
  TransferOrder previous = direct_order(ts, projector, &projection_error, &rays);
  const double direct_seconds = seconds_since(direct_start);
  TransferOrder total = previous;
  const auto bounce_start = std::chrono::steady_clock::now();
  for (int b = 1; b <= a.bounces; ++b) {
    TransferOrder next = bounce_order(ts, previous, a.bounce_directions, &rays);
    for (std::size_t o = 0; o < total.objects.size(); ++o)
      for (std::size_t v = 0; v < total.objects[o].size(); ++v)
        for (int ch = 0; ch < 3; ++ch) total.objects[o][v][ch] += next.objects[o][v][ch];
    previous = std::move(next);
  }
  const double bounce_seconds = seconds_since(bounce_start);
  fmt::print("precomputed {} objects: {} rays, direct {:.2f} s, {} bounces {:.2f} s; direct projection error {:.4g}\n",
             ts.objects().size(), rays, direct_seconds, a.bounces, bounce_seconds, projection_error);
  TransferAsset asset;
  asset.srbf_level = icosphere_level_for_size(a.srbf);
  asset.srbf_bandwidth = projector.bandwidth();
  asset.directions = a.directions;
  asset.bounce_directions = a.bounce_directions;
  asset.bounces = a.bounces;
  const auto compress_start = std::chrono::steady_clock::now();
  for (std::size_t o = 0; o < ts.objects().size(); ++o) {
    TransferObjectAsset object = compress_object(scene, ts.objects()[o], total.objects[o], a);
    object.projection_error = projection_error;
    const std::size_t raw =
        3 * std::size_t(object.light_basis_size) * projector.lobe_count() * object.vertex_count * sizeof(float);
    fmt::print(
        "object '{}': {} vertices x {} rows x {} lobes, {} clusters, relative error {:.4g}, {} -> {} bytes "
        "({:.1f}:1)\n",
        object.name, object.vertex_count, 3 * object.light_basis_size, projector.lobe_count(),
        object.model.model.clusters.size(), object.compression_error, raw, model_bytes(object.model.model),
        double(raw) / model_bytes(object.model.model));
    asset.objects.push_back(std::move(object));
  }
  const double compress_seconds = seconds_since(compress_start);
  const std::vector<std::pair<std::string, std::string>> parameters = {
      {"scene", a.scene},
      {"srbf", std::to_string(a.srbf)},
      {"bounces", std::to_string(a.bounces)},
      {"directions", std::to_string(a.directions)},
      {"bounce_directions", std::to_string(a.bounce_directions)},
      {"method", a.method},
      {"ranks", shape_text(a.ranks)},
      {"clusters", a.clusters > 0 ? std::to_string(a.clusters) : "auto (vertices / 200, 1..180)"},
      {"k", std::to_string(a.k)},
      {"seed", std::to_string(a.seed)},
      {"rays", std::to_string(rays)}};
  write_transfer_asset(a.output, asset, make_provenance(invocation.argc, invocation.argv, parameters));
  fmt::print("compressed in {:.2f} s; wrote {} ({:.2f} s in all)\n", compress_seconds, a.output, seconds_since(start));
}

}  // namespace

Command add_transfer_command(CLI::App& parent, const Invocation& invocation) {
  CLI::App* app = parent.add_subcommand(
      "transfer", "precompute and compress the macro-scale radiance transfer of a bi-scale scene (.brt)");
  auto a = std::make_shared<TransferArgs>();
  app->add_option("SCENE", a->scene, "scene file (bi_scale and lambert objects)")->required();
  app->add_option("-o,--output", a->output, "transfer asset (.brt)")->required();
  app->add_option("--srbf", a->srbf, "uniform SRBF set: 642 or 2562 lobes (also 12, 42, 162)")
      ->check(CLI::IsMember({12, 42, 162, 642, 2562}))
      ->capture_default_str();
  app->add_option("--bounces", a->bounces, "interreflection orders after the direct term")
      ->check(CLI::Range(0, 2))
      ->capture_default_str();
  app->add_option("--directions", a->directions, "direct term: Fibonacci-lattice directions over the sphere")
      ->check(CLI::Range(64, 1 << 20))
      ->capture_default_str();
  app->add_option("--bounce-directions", a->bounce_directions, "bounces: lattice directions over the sphere")
      ->check(CLI::Range(16, 1 << 20))
      ->capture_default_str();
  app->add_option("--method", a->method, "cta or kcta (clustered along the vertices)")
      ->check(CLI::IsMember({"cta", "kcta"}))
      ->capture_default_str();
  app->add_option("--ranks", a->ranks, "core ranks: lobes,vertices (the row mode is kept whole)")
      ->delimiter(',')
      ->check(kWholeNumber)
      ->capture_default_str();
  app->add_option("--clusters", a->clusters, "vertex clusters (default: one per 200 vertices, 1 to 180)")
      ->check(CLI::Range(1, 100000));
  app->add_option("--k", a->k, "kcta: most clusters per vertex")->check(CLI::Range(1, 64))->capture_default_str();
  app->add_option("--memory-limit", a->memory_limit_gb, "GB of raw transfer this run may hold")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->add_option("--seed", a->seed, "seed of the k-means initialisation")->check(kWholeNumber)->capture_default_str();
  return {app, [a, invocation] { run_transfer(*a, invocation); }};
}

}  // namespace brt
