// brt-compress transfer: the macro-scale radiance transfer of a scene's objects (direct +
// interreflection orders), projected onto a uniform SRBF set, reduced to one lobe basis
// and compressed along the vertices by CTA or K-CTA, into one Transfer asset. The stages
// (transfer_stages.h) run through a checkpoint, so an interrupted run resumes.
#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include <malloc.h>
#include <sys/resource.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <utility>

#include <nlohmann/json.hpp>

#include "compressor/commands.h"
#include "compressor/distributed/process_group.h"
#include "compressor/facts/output_facts.h"
#include "compressor/transfer/transfer_stages.h"
#include "compressor/transfer/rank_search.h"
#include "compressor/transfer/vertex_clusters.h"
#include "core/asset/transfer_asset.h"
#include "core/meso/tile_geometry.h"
#include "core/scene/scene_description.h"
#include "core/sphere/icosphere.h"
#include "core/util/atomic_file.h"
#include "core/util/crc.h"
#include "core/util/error.h"
#include "core/util/finite_options.h"
#include "core/util/memory_budget.h"

namespace brt {
namespace {

struct TransferArgs {
  std::string scene, output, method = "cta";
  int srbf = 642, bounces = 2, directions = 8192, bounce_directions = 1024, clusters = 0, k = 2;
  std::string ranks_text = "64,12";  // "L,V" or "auto"
  std::vector<std::size_t> ranks;     // L, V as parsed; with auto the most the search may use
  bool auto_ranks = false;
  double error_target = 0.05;  // --ranks auto: the relative error to reach
  // --error-target-of NAME=E: an object's own target (a receiver whose shadows are a small
  // part of its transfer needs a lower one than a meso-structured object can reach).
  std::vector<std::string> object_targets_text;
  std::map<std::string, double> object_targets;
  std::size_t checkpoint_every = 1024;
  std::string indirect;  // also the transfer of the bounces only (empty: not written)
  // From the same precompute, also (empty: not written): the CTA coding a K-CTA run starts
  // from, its bounce twin, and the direct order alone.
  std::string cta_output, cta_indirect, direct_output;
  std::string ranks_from;  // another transfer whose objects' ranks to use (empty: --ranks)
  std::map<std::string, std::pair<std::size_t, std::size_t>> object_ranks;  // from it: name -> lobe, vertex
  bool resume = false, no_meso_visibility = false, unoccluded = false;
  std::uint64_t seed = 1;
};

double target_of(const TransferArgs& a, const std::string& object) {
  const auto own = a.object_targets.find(object);
  return own == a.object_targets.end() ? a.error_target : own->second;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string describe(const StageWork& w) {
  return fmt::format("{} rays {} multiply-adds", w.rays.load(), w.multiply_adds.load());
}

std::size_t clusters_for(const TransferArgs& a, std::size_t vertices) {
  // As the spec's 100-180 clusters for tens of thousands of vertices: one per 200 vertices.
  const std::size_t c = a.clusters > 0 ? std::size_t(a.clusters) : std::clamp<std::size_t>(vertices / 200, 1, 180);
  return std::min(c, vertices);
}

// What the result depends on; a checkpoint made with anything else is refused.
nlohmann::json run_settings(const TransferArgs& a, const Scene& scene) {
  nlohmann::json meshes = nlohmann::json::object(), materials = nlohmann::json::object();
  for (const SceneObject& o : scene.objects) {
    meshes[o.name] = mesh_crc(o.mesh);
    const Material& m = scene.materials[o.material];
    if (m.kind == Material::Kind::bi_scale) materials[m.bi_scale.asset] = file_crc32(m.bi_scale.asset);
  }
  return {{"tool", std::string("brt-compress ") + BRT_VERSION},
          {"records", 5},  // the checkpoint's record meaning (4: Gram-metric coordinates; 5: files with headers)
          {"scene", a.scene},
          {"scene_crc", file_crc32(a.scene)},
          {"meshes", meshes},
          {"materials", materials},
          {"srbf", a.srbf},
          {"bounces", a.bounces},
          {"directions", a.directions},
          {"bounce_directions", a.bounce_directions},
          {"meso_visibility", !a.no_meso_visibility},
          {"unoccluded", a.unoccluded},
          {"method", a.method},
          {"ranks", a.ranks_text},
          {"error_target", a.auto_ranks ? a.error_target : 0.0},
          {"error_targets_of", a.object_targets},
          {"clusters", a.clusters},
          {"k", a.k},
          {"seed", a.seed},
          {"checkpoint_every", a.checkpoint_every}};
}

double peak_memory_gb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / (1 << 20);  // kilobytes on Linux
}

// Memory this run holds at its peak, refused above the limit before any work: what the
// process holds already (scene, Embree, materials and their tables: 0.19 GB at level 2,
// part of what an estimate of the stages alone missed), plus the order a bounce reads (every
// object, RGB, reduced lobes) or one object's features with the coder's projections, and
// two chunks of raw sample records (one computed while the last is appended); and the disk
// the checkpoint needs (the lobe sample, the direct order and the bounces).
void check_resources(const TransferScene& scene, std::size_t lobes, std::size_t rank, const TransferArgs& a) {
  double orders = 0, largest_object = 0, chunk = 0, disk = 0;
  for (const TransferObject& t : scene.objects()) {
    const std::size_t n = t.object->mesh.vertex_count();
    const double vertices = double(n), rows = double(t.light_basis_size()),
                 sample = double(std::min<std::size_t>(n, 4096));
    const double order = 3 * rows * double(rank) * vertices * sizeof(float);
    orders += order;
    // Compressing it: the features, and per cluster a basis of features x vertex rank, held
    // three times (the fit, the previous fit, all of them side by side for the coder), and
    // every vertex's projection onto all of them.
    const double clusters = double(clusters_for(a, n)), vertex_rank = double(a.ranks[1]);
    const double bases = clusters * 3 * rows * double(rank) * vertex_rank * sizeof(float);
    largest_object = std::max(largest_object, order + 3 * bases + vertices * clusters * vertex_rank * sizeof(float));
    chunk = std::max(chunk, std::min(double(a.checkpoint_every), sample) * rows * double(lobes) * sizeof(float));
    disk += sample * rows * double(lobes) * sizeof(float) + order * (1 + a.bounces) / 3;
  }
  const double memory =
      peak_memory_gb() * (1u << 30) + std::max(a.bounces > 0 ? orders : 0.0, largest_object) + 2 * chunk;
  check_memory(memory, fmt::format("{}: the transfer (fewer vertices or a lower lobe rank need less)", a.scene));
  std::error_code ec;
  const std::filesystem::space_info space =
      std::filesystem::space(std::filesystem::absolute(a.output).parent_path(), ec);
  if (!ec && double(space.available) < disk)
    throw Error(fmt::format("{}: the checkpoint needs {:.2f} GB of disk beside the output, {:.2f} GB are free",
                            a.output, disk / (1u << 30), double(space.available) / (1u << 30)));
}

// The clusters used, and why when they are fewer than asked for.
void say_clusters(const TransferArgs& a, const std::string& name, std::size_t vertices, const VertexClusters& vc) {
  const std::size_t asked = a.clusters > 0 ? std::size_t(a.clusters) : clusters_for(a, vertices);
  if (asked > vertices)
    fmt::print("object '{}': --clusters {} is more than its {} vertices: at most {} are possible\n", name, asked,
               vertices, vertices);
  const std::size_t possible = std::min(asked, vertices), used = vc.bases.size();
  if (used < possible)
    fmt::print(
        "object '{}': {} clusters used of the {} asked for: k-means++ found only {} distinct transfers among the {} "
        "vertices it seeds from\n",
        name, used, possible, used, vc.candidates);
}

using Ranks = std::pair<std::size_t, std::size_t>;  // lobe, vertex

// The object's asset from one coding of its features `f`.
TransferObjectAsset object_asset(const Scene& scene, const TransferObject& t, const FeatureMatrix& f,
                                 const TransferCoding& coding, const Eigen::MatrixXf& basis,
                                 const nlohmann::json& settings, TensorMethod method, int max_terms) {
  const std::size_t vertices = static_cast<std::size_t>(f.rows());
  TransferObjectAsset out;
  out.name = t.object->name;
  out.vertex_count = static_cast<std::uint32_t>(vertices);
  out.mesh_crc = mesh_crc(t.object->mesh);
  out.light_basis_size = static_cast<std::uint32_t>(t.light_basis_size());
  const Material& m = scene.materials[t.object->material];
  // What the plugin checks besides the positions and the material file (TransferDependencies).
  const TriangleMesh& mesh = t.object->mesh;
  out.has_dependencies = true;
  out.uv_crc = bytes_crc32(mesh.uvs.data(), mesh.uvs.size() * sizeof(float));
  out.normal_crc = bytes_crc32(mesh.normals.data(), mesh.normals.size() * sizeof(float));
  if (!t.bi_scale()) out.albedo = {t.lambert.albedo.r, t.lambert.albedo.g, t.lambert.albedo.b};
  if (t.bi_scale()) {
    out.material = m.bi_scale.asset;
    out.material_crc = settings["materials"][m.bi_scale.asset].get<std::uint32_t>();
    out.tile_size = m.bi_scale.tile_size;
    for (std::size_t c = 0; c < m.bi_scale.material->btf.model.clusters.size(); ++c)
      out.light_basis_offsets.push_back(static_cast<std::uint32_t>(t.evaluator->light_basis_offset(c)));
  } else {
    out.material = "lambert";
    out.light_basis_offsets = {0};
  }
  const std::size_t blocks = 3 * t.light_basis_size();
  out.model.model =
      clustered_model(coding.clusters, blocks, basis.leftCols(static_cast<Eigen::Index>(coding.lobe_rank)), method);
  out.model.max_terms = static_cast<std::uint32_t>(max_terms);
  const double error2 = coding.error2;
  out.model.relative_error = out.compression_error = coding.relative_error();
  const double elements = double(vertices) * double(blocks) * double(basis.rows());
  const double peak = f.size() > 0 ? double(f.cwiseAbs().maxCoeff()) : 0;
  out.model.psnr_db = error2 > 0 && peak > 0 ? 20 * std::log10(peak / std::sqrt(error2 / elements)) : 0;
  return out;
}

// One object's codings: the method's, and with --cta-output (K-CTA) the CTA one its rounds
// started from, and their cluster times (the CTA output's time leaves out K-CTA's rounds).
struct ObjectCodings {
  TransferObjectAsset main, cta;
  Ranks ranks;
  double kcta_rounds_seconds = 0;
};

// The object's codings at `fixed` ranks (the main transfer's, for its indirect twin and the
// direct-only transfer) or else as the arguments say.
ObjectCodings compress_object(const Scene& scene, const TransferObject& t, ObjectFeatures& features,
                              const ObjectLobeBasis& lobes, const nlohmann::json& settings, const TransferArgs& a,
                              int first_order, const Ranks* fixed, StageWork& work, ProcessGroup& group) {
  const std::size_t vertices = static_cast<std::size_t>(features.features.rows());
  const Eigen::MatrixXf& basis = lobes.basis;
  // The lobe basis leaves out part of the direct order (estimated from its sample); the
  // bounces are computed in the basis and leave out nothing more.
  const double outside_basis = first_order == 0 ? lobes.outside : 0;
  VertexClusterOptions o;
  o.clusters = static_cast<int>(clusters_for(a, vertices));
  o.rank = a.ranks_from.empty() ? a.ranks[1] : a.object_ranks.at(t.object->name).second;
  o.k = a.method == "kcta" ? std::min(a.k, o.clusters) : 1;
  o.seed = a.seed;
  o.processes = &group;
  const FeatureMatrix f = std::move(features.features);
  const TensorMethod method = a.method == "kcta" ? TensorMethod::Kcta : TensorMethod::Cta;
  const std::size_t blocks = 3 * t.light_basis_size(), rank = static_cast<std::size_t>(basis.cols());
  // The direct transfer outside the lobe basis counts in every channel.
  if (fixed) o.rank = fixed->second;
  const bool search = a.auto_ranks && !fixed;
  TransferCoding cta;
  TransferCoding* also = a.cta_output.empty() ? nullptr : &cta;
  const TransferCoding coding =
      search ? cheapest_coding(f, blocks, basis, o, 3 * outside_basis, method, target_of(a, t.object->name), also)
             : code_transfer(f, blocks, basis, fixed ? fixed->first : rank, o, 3 * outside_basis, method, also);
  const VertexClusters& vc = coding.clusters;
  work.multiply_adds += coding.multiply_adds;
  say_clusters(a, t.object->name, vertices, vc);
  if (search)
    fmt::print("object '{}': --ranks auto: lobe rank {} of {}, vertex rank {}: relative error {:.4g}{} ({} bytes)\n",
               t.object->name, coding.lobe_rank, rank, coding.vertex_rank, coding.relative_error(),
               coding.relative_error() <= coding.aimed
                   ? fmt::format(" <= {:.4g} at the fewest bytes tried{}", coding.aimed,
                                 coding.aimed > target_of(a, t.object->name)
                                     ? fmt::format(" (the target {:g} is below what the lobe basis leaves out)",
                                                   target_of(a, t.object->name))
                                     : "")
                   : fmt::format(", above the {:.4g} aimed at: the closest tried", coding.aimed),
               coding.bytes);
  ObjectCodings out;
  out.ranks = {coding.lobe_rank, coding.vertex_rank};
  out.main = object_asset(scene, t, f, coding, basis, settings, method, o.k);
  if (also) {  // (one cluster: K is 1, and the method's coding is CTA's)
    const TransferCoding& first = o.k > 1 ? cta : coding;
    out.cta = object_asset(scene, t, f, first, basis, settings, TensorMethod::Cta, 1);
    out.kcta_rounds_seconds = vc.seconds - first.clusters.seconds;
  }
  return out;
}

// --ranks-from T.brt: the lobe and vertex rank of each object of T.brt, from its sidecar
// (what `transfer` wrote beside it), so that a variant is compressed as T was.
void read_ranks_from(TransferArgs& a) {
  const std::string path = sidecar_path(a.ranks_from);
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read (--ranks-from needs the sidecar transfer wrote beside " + a.ranks_from + ")");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
    for (const nlohmann::json& o : j.at("objects"))
      a.object_ranks[o.at("name").get<std::string>()] = {o.at("lobe_rank").get<std::size_t>(),
                                                          o.at("vertex_rank").get<std::size_t>()};
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + ": expected objects[] with name, lobe_rank and vertex_rank: " + e.what());
  }
}

// --ranks: "L,V" (lobes, vertices), or "auto": the search's caps, 128 lobe directions
// (the features' memory grows with them) and the vertex rank up to 128 (rank_search.cpp).
void parse_ranks(TransferArgs& a) {
  if (!a.ranks_from.empty()) {
    read_ranks_from(a);
    a.ranks_text = "from " + a.ranks_from;
    a.ranks = {1, 1};  // the largest, for the memory estimate: every object has its own
    for (const auto& [name, r] : a.object_ranks) a.ranks = {std::max(a.ranks[0], r.first), std::max(a.ranks[1], r.second)};
    return;
  }
  a.auto_ranks = a.ranks_text == "auto";
  if (!a.auto_ranks && !a.object_targets_text.empty())
    throw Error("--error-target-of " + a.object_targets_text.front() + ": an object's target is for --ranks auto");
  if (a.auto_ranks) {
    if (!(a.error_target > 0 && a.error_target < 1))
      throw Error(fmt::format("--error-target {}: expected a relative error in (0, 1)", a.error_target));
    for (const std::string& text : a.object_targets_text) {
      const std::size_t eq = text.rfind('=');
      char* end = nullptr;
      const double e = eq == std::string::npos ? 0 : std::strtod(text.c_str() + eq + 1, &end);
      if (eq == std::string::npos || eq == 0 || end == text.c_str() + eq + 1 || *end != '\0' || !(e > 0 && e < 1))
        throw Error("--error-target-of " + text + ": expected OBJECT=E, E a relative error in (0, 1)");
      a.object_targets[text.substr(0, eq)] = e;
    }
    a.ranks = {128, 128};
    return;
  }
  a.ranks.clear();
  std::size_t start = 0;
  while (start <= a.ranks_text.size()) {
    const std::size_t comma = std::min(a.ranks_text.find(',', start), a.ranks_text.size());
    const std::string part = a.ranks_text.substr(start, comma - start);
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos || part.size() > 9)
      throw Error("--ranks " + a.ranks_text + ": expected \"auto\" or 2 ranks of at least 1 (lobes,vertices)");
    a.ranks.push_back(std::stoul(part));
    start = comma + 1;
  }
  if (a.ranks.size() != 2 || a.ranks[0] < 1 || a.ranks[1] < 1)
    throw Error("--ranks " + a.ranks_text + ": expected \"auto\" or 2 ranks of at least 1 (lobes,vertices)");
}

std::string resume_command(const Invocation& invocation) {
  std::string out;
  for (int i = 0; i < invocation.argc; ++i) {
    if (std::string(invocation.argv[i]) == "--resume") continue;
    out += (out.empty() ? "" : " ") + std::string(invocation.argv[i]);
  }
  return out;
}

struct CompressedTransfer {
  TransferAsset asset;
  nlohmann::json objects = nlohmann::json::array();  // the sidecar's
  std::vector<Ranks> ranks;                          // per object
  std::uint64_t direct_rays = 0, bounce_rays = 0;
  double seconds = 0;  // of its coding, features included
};

// One coding's object into its transfer, said on the terminal and in the sidecar's objects.
void add_object(CompressedTransfer& out, TransferObjectAsset object, const ObjectFeatures& f, const Ranks& ranks,
                const TransferArgs& a, bool fixed, std::size_t lobes, const std::string& label) {
  object.projection_error = f.projection_error();
  const std::size_t raw = 3 * std::size_t(object.light_basis_size) * lobes * object.vertex_count * sizeof(float);
  fmt::print(
      "object '{}'{}: {} vertices x {} rows x {} lobes, projection error {:.4g}, {} clusters, relative error "
      "{:.4g}, {} -> {} bytes ({:.1f}:1)\n",
      object.name, label, object.vertex_count, 3 * object.light_basis_size, lobes, object.projection_error,
      object.model.model.clusters.size(), object.compression_error, raw, model_bytes(object.model.model),
      double(raw) / model_bytes(object.model.model));
  out.objects.push_back({{"name", object.name},
                         {"vertices", object.vertex_count},
                         {"rows", 3 * object.light_basis_size},
                         {"lobes", lobes},
                         {"lobe_rank", ranks.first},
                         {"vertex_rank", ranks.second},
                         {"projection_error", object.projection_error},
                         {"clusters", object.model.model.clusters.size()},
                         {"clusters_asked", a.clusters > 0 ? std::size_t(a.clusters) : clusters_for(a, object.vertex_count)},
                         {"relative_error", object.compression_error},
                         {"raw_bytes", raw},
                         {"compressed_bytes", model_bytes(object.model.model)},
                         {"direct_rays", f.direct_rays},
                         {"bounce_rays", f.bounce_rays}});
  if (a.auto_ranks && !fixed) out.objects.back()["error_target"] = target_of(a, object.name);
  out.direct_rays += f.direct_rays;
  out.bounce_rays += f.bounce_rays;
  out.ranks.push_back(ranks);
  out.asset.objects.push_back(std::move(object));
}

// Process 0's features on every process: each codes its share of them (vertex_clusters.h).
void share_features(ProcessGroup& group, FeatureMatrix& features) {
  if (group.count() == 1) return;
  ByteWriter w;
  w.put_matrix(features);
  features = FeatureMatrix();  // not twice in memory
  group.broadcast(w.bytes);
  features = ByteReader{w.bytes}.get_matrix<FeatureMatrix>();
}

// Every object's orders first_order..a.bounces (0: the direct light), compressed at `fixed`
// ranks per object (empty: as the arguments say): the method's transfer, and with
// --cta-output second the CTA transfer K-CTA's rounds started from.
std::vector<CompressedTransfer> compress_transfer(const Scene& scene, const StageContext& context,
                                                  const std::vector<ObjectLobeBasis>& bases,
                                                  const nlohmann::json& settings, const TransferArgs& a,
                                                  int first_order, const std::vector<Ranks>& fixed = {}) {
  const TransferScene& ts = context.scene;
  const SrbfProjector& projector = context.projector;
  std::vector<CompressedTransfer> out(a.cta_output.empty() ? 1 : 2);
  for (CompressedTransfer& c : out) {
    TransferAsset& asset = c.asset;
    asset.srbf_level = icosphere_level_for_size(a.srbf);
    asset.srbf_bandwidth = projector.bandwidth();
    asset.directions = a.directions;
    asset.bounce_directions = a.bounce_directions;
    asset.bounces = a.bounces;
    asset.first_order = first_order;
    asset.meso_visibility = !a.no_meso_visibility;
  }
  // (A direct-only coding at fixed ranks is --direct-output's.)
  const std::string label = first_order > 0 ? " (bounces only)" : a.bounces == 0 && !fixed.empty() ? " (direct only)" : "";
  for (std::size_t o = 0; o < ts.objects().size(); ++o) {
    // Minutes at tens of thousands of vertices before the clustering's first iteration
    // reports: say what is being done.
    const TransferObject& t = ts.objects()[o];
    fmt::print("compressing '{}'{}: {} vertices x {} features, {} clusters of vertex rank {}\n", t.object->name,
               label, t.object->mesh.vertex_count(), 3 * t.light_basis_size() * std::size_t(bases[o].basis.cols()),
               clusters_for(a, t.object->mesh.vertex_count()),
               !fixed.empty()         ? std::to_string(fixed[o].second)
               : a.auto_ranks         ? "auto"
               : a.ranks_from.empty() ? std::to_string(a.ranks[1])
                                      : std::to_string(a.object_ranks.at(t.object->name).second));
    std::fflush(stdout);
    const auto start = std::chrono::steady_clock::now();
    ObjectFeatures f = context.checkpoint ? object_features(context, o, static_cast<std::size_t>(bases[o].basis.cols()),
                                                            first_order, a.bounces)
                                          : ObjectFeatures{};
    share_features(context.processes, f.features);
    ObjectCodings codings = compress_object(scene, t, f, bases[o], settings, a, first_order,
                                            fixed.empty() ? nullptr : &fixed[o], context.work.compression,
                                            context.processes);
    malloc_trim(0);  // the coder's per-cluster blocks, freed: not on top of the next object's features
    const double seconds = seconds_since(start);
    add_object(out[0], std::move(codings.main), f, codings.ranks, a, !fixed.empty(), projector.lobe_count(), label);
    out[0].seconds += seconds;
    if (out.size() > 1) {
      add_object(out[1], std::move(codings.cta), f, codings.ranks, a, !fixed.empty(), projector.lobe_count(),
                 label + " (CTA, where K-CTA started)");
      out[1].seconds += seconds - codings.kcta_rounds_seconds;
    }
  }
  return out;
}

// The outputs besides --output, before any work: each a .brt whose options fit together.
void check_extra_outputs(const TransferArgs& a) {
  if (!a.indirect.empty()) {
    check_output_extension(a.indirect, ".brt", "--indirect");
    if (a.bounces < 1) throw Error("--indirect: expected --bounces 1 or 2 (the bounces are all it keeps)");
  }
  if (!a.cta_output.empty()) {
    check_output_extension(a.cta_output, ".brt", "--cta-output");
    if (a.method != "kcta") throw Error("--cta-output: expected --method kcta (the CTA coding its rounds start from)");
  }
  if (!a.cta_indirect.empty()) {
    check_output_extension(a.cta_indirect, ".brt", "--cta-indirect");
    if (a.cta_output.empty() || a.indirect.empty())
      throw Error("--cta-indirect: expected --cta-output and --indirect (it is the bounces of the CTA output)");
  }
  if (!a.direct_output.empty()) {
    check_output_extension(a.direct_output, ".brt", "--direct-output");
    if (a.bounces < 1) throw Error("--direct-output: expected --bounces 1 or 2 (with 0 the transfer is direct only)");
  }
}

std::string megabytes(std::uint64_t bytes) { return fmt::format("{:.1f} MB", double(bytes) / 1e6); }

// Every process must run the same build on the same inputs with the same settings (the
// settings hold the tool version and the inputs' CRC-32s): process 0's are compared on each.
void refuse_other_settings(ProcessGroup& group, const nlohmann::json& settings) {
  const std::string own = settings.dump();
  std::vector<char> bytes(own.begin(), own.end());
  group.broadcast(bytes);
  const nlohmann::json leader = nlohmann::json::parse(bytes.begin(), bytes.end());
  for (auto it = leader.begin(); it != leader.end(); ++it)
    if (!settings.contains(it.key()) || settings[it.key()] != it.value())
      throw Error(fmt::format("process {} of {}: its '{}' is {}, process 0's {}: every process must run the same build "
                              "with the same settings on the same inputs",
                              group.index(), group.count(), it.key(),
                              settings.contains(it.key()) ? settings[it.key()].dump() : "missing", it.value().dump()));
}

void run_transfer(const TransferArgs& a, const Invocation& invocation) {
  check_output_extension(a.output, ".brt", "--output");
  std::vector<std::string> outputs;
  for (const std::string* path : {&a.output, &a.indirect, &a.cta_output, &a.cta_indirect, &a.direct_output})
    if (!path->empty()) outputs.insert(outputs.end(), {*path, sidecar_path(*path)});
  check_output_paths(a.ranks_from.empty() ? std::vector<std::string>{a.scene}
                                          : std::vector<std::string>{a.scene, a.ranks_from, sidecar_path(a.ranks_from)},
                     outputs);
  check_extra_outputs(a);
  const auto start = std::chrono::steady_clock::now();
  const SceneDescription description = describe_scene(a.scene);
  // the scene's meshes, materials, maps, ...
  check_output_paths(input_paths(description.inputs), outputs);
  const Scene scene = build_scene(description);
  const TransferScene ts(scene, !a.no_meso_visibility, a.unoccluded);
  for (const auto& [name, e] : a.object_targets)
    if (std::none_of(scene.objects.begin(), scene.objects.end(), [&](const SceneObject& o) { return o.name == name; }))
      throw Error(fmt::format("--error-target-of {}={:g}: {} has no object '{}'", name, e, a.scene, name));
  const SrbfProjector projector(a.srbf, a.directions);
  const std::size_t rank = std::min(a.ranks[0], projector.lobe_count());
  check_resources(ts, projector.lobe_count(), rank, a);
  const nlohmann::json settings = run_settings(a, scene);
  ProcessGroup& group = invocation.processes ? *invocation.processes : single_process();
  refuse_other_settings(group, settings);
  std::optional<TransferCheckpoint> checkpoint;  // process 0's
  if (group.leads()) checkpoint.emplace(a.output, settings, a.resume, resume_command(invocation), a.checkpoint_every);
  PrecomputeWork work;
  const StageContext context{ts, projector, checkpoint ? &*checkpoint : nullptr, work, a.checkpoint_every, group};

  auto stage_start = std::chrono::steady_clock::now();
  std::uint64_t moved = group.moved();
  const auto bytes_since = [&] {  // what the processes exchanged since the last call
    const std::uint64_t before = std::exchange(moved, group.moved());
    return moved - before;
  };
  run_sample_stage(context);
  const double sample_seconds = seconds_since(stage_start);
  const std::uint64_t sample_bytes = bytes_since();
  stage_start = std::chrono::steady_clock::now();
  // --ranks auto: lobe directions to within half the target (a quarter of its square);
  // the compression may drop more of them (rank_search.h).
  std::vector<std::size_t> object_lobe_ranks;
  if (!a.ranks_from.empty())
    for (const TransferObject& t : ts.objects()) {
      const auto r = a.object_ranks.find(t.object->name);
      if (r == a.object_ranks.end())
        throw Error(fmt::format("--ranks-from {}: it has no object '{}'", a.ranks_from, t.object->name));
      object_lobe_ranks.push_back(std::min(r->second.first, projector.lobe_count()));
    }
  std::vector<double> lobe_errors;
  for (const TransferObject& t : ts.objects()) lobe_errors.push_back(a.auto_ranks ? 0.5 * target_of(a, t.object->name) : 0);
  const std::vector<ObjectLobeBasis> bases = lobe_bases(context, rank, lobe_errors, object_lobe_ranks);
  const double basis_seconds = seconds_since(stage_start);
  const std::uint64_t basis_bytes = bytes_since();
  stage_start = std::chrono::steady_clock::now();
  run_direct_stage(context, bases);
  const double direct_seconds = seconds_since(stage_start);
  const std::uint64_t direct_bytes = bytes_since();
  stage_start = std::chrono::steady_clock::now();
  for (int b = 1; b <= a.bounces; ++b)
    run_bounce_stage(context, load_order(context, bases, b - 1), b, a.bounce_directions);
  // The order a bounce read is a vertex's matrices each (tens of kilobytes: heap, not
  // mmap), which glibc keeps after they are freed; the compression's features are large
  // blocks (mmap) and would come on top of them: BunnyPlane at 2562 lobes peaked at 15.9 GB
  // (with this and the trim after each object's coding, 9.5 GB: the bounces' own peak).
  malloc_trim(0);
  const double bounce_seconds = seconds_since(stage_start);
  const std::uint64_t bounce_bytes = bytes_since();
  fmt::print("precomputed {} objects: lobe sample {:.2f} s, lobe bases {:.2f} s, direct {:.2f} s, {} bounces {:.2f} s\n",
             ts.objects().size(), sample_seconds, basis_seconds, direct_seconds, a.bounces, bounce_seconds);
  fmt::print("work of this run: sample {}, bases {}, direct {}, bounces {}\n", describe(work.sample),
             describe(work.bases), describe(work.direct), describe(work.bounces));
  if (ts.grey() && a.bounces > 0) fmt::print("grey scene (every material's channels equal): bounces in one channel\n");
  if (group.count() > 1)
    fmt::print("{} processes exchanged: sample {}, bases {}, direct {}, bounces {}\n", group.count(),
               megabytes(sample_bytes), megabytes(basis_bytes), megabytes(direct_bytes), megabytes(bounce_bytes));

  stage_start = std::chrono::steady_clock::now();
  OutputGroup files;  // the assets and their sidecars together
  std::vector<std::pair<std::string, std::string>> parameters = {
      {"scene", a.scene},
      {"srbf", std::to_string(a.srbf)},
      {"bounces", std::to_string(a.bounces)},
      {"orders", "the direct light and the bounces"},
      {"directions", std::to_string(a.directions)},
      {"bounce_directions", std::to_string(a.bounce_directions)},
      {"meso_visibility", a.no_meso_visibility ? "off (bi_scale surfaces solid)" : "on (VOTF)"},
      {"macro_visibility", a.unoccluded ? "off (--unoccluded: no rays traced)" : "on"},
      {"channels", ts.grey() ? "grey scene: bounces computed in one channel" : "rgb"},
      {"method", a.method},
      {"ranks", a.auto_ranks ? fmt::format("auto (--error-target {:g})", a.error_target) : a.ranks_text},
      {"clusters", a.clusters > 0 ? std::to_string(a.clusters) : "auto (vertices / 200, 1..180)"},
      {"k", std::to_string(a.k)},
      {"seed", std::to_string(a.seed)}};
  // Each coding goes to its temporary file as soon as it is made, and is freed there: at
  // BunnyPlane's 2562 lobes one asset is 0.86 GB, and a run may make five.
  struct Written {
    std::string path, method, orders;
    int bounces = 0, first_order = 0;
    nlohmann::json objects;
    std::uint64_t direct_rays = 0, bounce_rays = 0;
  };
  std::vector<Written> written;
  const auto write = [&](const std::string& path, CompressedTransfer& t, const std::string& method,
                         const std::string& orders) {
    if (!group.leads()) return;  // process 0 writes
    std::vector<std::pair<std::string, std::string>> p = parameters;
    for (auto& [key, value] : p)
      value = key == "method" ? method : key == "orders" ? orders
              : key == "bounces" ? std::to_string(t.asset.bounces) : value;
    p.emplace_back("rays", fmt::format("direct {}, bounces {}", t.direct_rays, t.bounce_rays));
    write_transfer_asset(files.add(path), t.asset, make_provenance(invocation.argc, invocation.argv, p));
    written.push_back({path, method, orders, t.asset.bounces, t.asset.first_order, std::move(t.objects),
                       t.direct_rays, t.bounce_rays});
    t.asset = TransferAsset{};
  };
  std::vector<CompressedTransfer> main = compress_transfer(scene, context, bases, settings, a, 0);
  const std::vector<Ranks> ranks = main[0].ranks;
  const std::uint64_t direct_rays = main[0].direct_rays, bounce_rays = main[0].bounce_rays;
  // A family's compression time: its transfer's coding and its bounce twin's.
  double method_seconds = main[0].seconds, cta_seconds = main.size() > 1 ? main[1].seconds : 0;
  write(a.output, main[0], a.method, "the direct light and the bounces");
  if (main.size() > 1) write(a.cta_output, main[1], "cta", "the direct light and the bounces (--cta-output)");
  main.clear();
  if (!a.indirect.empty()) {
    // The bounces alone at the ranks the whole transfer used (no second rank search).
    TransferArgs twin = a;
    if (a.cta_indirect.empty()) twin.cta_output.clear();
    std::vector<CompressedTransfer> indirect = compress_transfer(scene, context, bases, settings, twin, 1, ranks);
    method_seconds += indirect[0].seconds;
    write(a.indirect, indirect[0], a.method, "the bounces only (--indirect, at the transfer's ranks)");
    if (indirect.size() > 1) {
      cta_seconds += indirect[1].seconds;
      write(a.cta_indirect, indirect[1], "cta", "the bounces only (--cta-indirect, at the transfer's ranks)");
    }
  }
  double direct_only_seconds = 0;
  if (!a.direct_output.empty()) {
    // The direct order alone, by CTA at the transfer's ranks: what `--bounces 0 --method
    // cta` makes from the same lobe sample and direct stage.
    TransferArgs direct = a;
    direct.bounces = 0;
    direct.method = "cta";
    direct.cta_output.clear();
    std::vector<CompressedTransfer> only = compress_transfer(scene, context, bases, settings, direct, 0, ranks);
    direct_only_seconds = only[0].seconds;
    write(a.direct_output, only[0], "cta", "the direct light only (--direct-output, at the transfer's ranks)");
  }
  const double compress_seconds = seconds_since(stage_start);
  const std::uint64_t compression_bytes = bytes_since();
  if (!group.leads()) return;
  if (group.count() > 1) fmt::print("the compression exchanged {}\n", megabytes(compression_bytes));
  nlohmann::json facts = {{"scene", a.scene},
                          {"srbf", a.srbf},
                          {"ranks", a.ranks_text},
                          {"grey", ts.grey()},
                          {"resumed", a.resume},
                          {"seconds",
                           {{"lobe_sample", sample_seconds},
                            {"lobe_bases", basis_seconds},
                            {"direct", direct_seconds},
                            {"bounces", bounce_seconds},
                            {"precompute", sample_seconds + basis_seconds + direct_seconds + bounce_seconds},
                            {"all_codings", compress_seconds},
                            {"total", seconds_since(start)}}},
                          {"peak_memory_gb", peak_memory_gb()},
                          {"processes", group.count()},
                          {"exchanged_bytes",
                           {{"lobe_sample", sample_bytes},
                            {"lobe_bases", basis_bytes},
                            {"direct", direct_bytes},
                            {"bounces", bounce_bytes},
                            {"compression", compression_bytes}}}};
  if (a.auto_ranks) facts["error_target"] = a.error_target;
  if (!a.object_targets.empty()) facts["error_targets_of"] = a.object_targets;
  for (Written& w : written) {
    facts["objects"] = std::move(w.objects);
    facts["method"] = w.method;
    facts["bounces"] = w.bounces;
    facts["first_order"] = w.first_order;
    facts["rays"] = {{"direct", w.direct_rays}, {"bounces", w.bounce_rays}};
    facts["seconds"]["compression"] = w.bounces == 0 && a.bounces > 0 ? direct_only_seconds
                                      : w.method == a.method         ? method_seconds
                                                                     : cta_seconds;
    write_sidecar(files, w.path, facts);
  }
  files.commit();
  checkpoint->remove();
  std::string names;
  for (const Written& w : written) names += (names.empty() ? "" : ", ") + w.path;
  fmt::print("compressed in {:.2f} s; wrote {} ({:.2f} s in all, {} direct and {} bounce rays, peak memory {:.2f} GB)\n",
             compress_seconds, names, seconds_since(start), direct_rays, bounce_rays, peak_memory_gb());
  fmt::print("work of the compression: {}\n", describe(work.compression));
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
  app->add_option("--indirect", a->indirect,
                  "also write the transfer of the bounces only (.brt, orders 1..B, from the same precompute): "
                  "brt-render --sharp-lights adds it for the bounce light of the sharp lights it traces");
  app->add_option("--cta-output", a->cta_output,
                  "with --method kcta: also write the CTA transfer (.brt) its rounds start from (the same precompute "
                  "and clusters: what --method cta makes; with --ranks auto CTA's search chooses both's ranks)");
  app->add_option("--cta-indirect", a->cta_indirect,
                  "with --cta-output and --indirect: also write the CTA transfer's bounces only (.brt)");
  app->add_option("--direct-output", a->direct_output,
                  "also write the transfer of the direct light alone (.brt, by CTA at this transfer's ranks, from "
                  "the same precompute: what --bounces 0 --method cta makes)");
  app->add_option("--directions", a->directions, "direct term: Fibonacci-lattice directions over the sphere")
      ->check(CLI::Range(64, 1 << 20))
      ->capture_default_str();
  app->add_option("--bounce-directions", a->bounce_directions, "bounces: lattice directions over the sphere")
      ->check(CLI::Range(16, 1 << 20))
      ->capture_default_str();
  app->add_option("--method", a->method, "cta or kcta (clustered along the vertices)")
      ->check(CLI::IsMember({"cta", "kcta"}))
      ->capture_default_str();
  CLI::Option* ranks_option = app->add_option("--ranks", a->ranks_text,
                  "core ranks: lobes,vertices (the row mode is kept whole), or auto: the ranks reaching "
                  "--error-target at the fewest bytes")
      ->capture_default_str();
  app->add_option("--ranks-from", a->ranks_from,
                  "the lobe and vertex rank each object of this transfer used (its sidecar TRANSFER.brt.json), "
                  "instead of --ranks: a variant compressed as that transfer was")
      ->check(CLI::ExistingFile)
      ->excludes(ranks_option);
  app->add_option("--error-target,--target-error", a->error_target,
                  "--ranks auto: the relative error (L2 over the sphere, as reported) to reach")
      ->capture_default_str();
  app->add_option("--error-target-of", a->object_targets_text,
                  "--ranks auto: OBJECT=E, that object's own target instead of --error-target (repeatable)");
  app->add_option("--clusters", a->clusters, "vertex clusters (default: one per 200 vertices, 1 to 180)")
      ->check(CLI::Range(1, 100000));
  app->add_option("--k", a->k, "kcta: most clusters per vertex")->check(CLI::Range(1, 64))->capture_default_str();
  app->add_option("--checkpoint-every", a->checkpoint_every, "vertices per checkpoint (OUTPUT.checkpoint/)")
      ->check(CLI::Range(1, 1 << 24))
      ->capture_default_str();
  app->add_flag("--no-meso-visibility", a->no_meso_visibility,
                "baseline: bi_scale surfaces stop every ray as solid macro surfaces (their VOTF's holes let no light "
                "through)");
  app->add_flag("--unoccluded", a->unoccluded,
                "every ray escapes, none is traced: exact only for a lone convex object (brt-report passes it "
                "there, with --bounces 0)");
  app->add_flag("--resume", a->resume, "continue an interrupted run from its checkpoint (the same settings)");
  app->add_option("--seed", a->seed, "seed of the k-means initialisation")->check(kWholeNumber)->capture_default_str();
  return {app, [a, invocation] {
            parse_ranks(*a);
            run_transfer(*a, invocation);
          }};
}

}  // namespace brt
