#include "compressor/facts/output_facts.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "core/asset/asset_file.h"
#include "core/asset/lighting_asset.h"
#include "core/asset/material_asset.h"
#include "core/asset/tensor_asset.h"
#include "core/asset/transfer_asset.h"
#include "core/meso/material_evaluation.h"
#include "core/sphere/icosphere.h"
#include "core/util/atomic_file.h"

namespace brt {
namespace {

nlohmann::json errors_facts(const LightingErrors& e) {
  return {{"relative_l2", e.relative_l2},
          {"energy_ratio", e.energy_ratio},
          {"irradiance", e.irradiance},
          {"glossy", e.glossy}};
}

nlohmann::json lighting_facts(const LightingAsset& l) {
  double lo = 0, hi = 0;
  if (!l.lobes.empty()) {
    lo = hi = l.lobes.front().bandwidth;
    for (const Lobe& lobe : l.lobes) lo = std::min(lo, lobe.bandwidth), hi = std::max(hi, lobe.bandwidth);
  }
  return {{"basis", l.basis == LobeBasis::Uniform ? "uniform"
                    : l.basis == LobeBasis::Free  ? "free"
                                                  : "hybrid"},
          {"icosphere_level", l.icosphere_level},
          {"lobes", l.lobes.size()},
          {"free_lobes", l.free_lobes},
          {"bandwidth", {lo, hi}},
          {"source",
           {{"width", l.source_width},
            {"height", l.source_height},
            {"path", l.source_path},
            {"content_crc", l.source_crc}}},
          {"negative_pixels_clamped", l.negative_pixels_clamped},
          {"errors", errors_facts(l.errors)},
          {"uniform_relative_l2", l.uniform_relative_l2_error},
          {"sh", {{"order", l.sh_order}, {"errors", errors_facts(l.sh_errors)}}}};
}

nlohmann::json material_facts(const MaterialAsset& m) {
  const MaterialEvaluator evaluator(m);
  const TileSource& t = m.tile;
  return {{"lights", m.lights.size()},
          {"views", m.views.size()},
          {"resolution", {m.width, m.height}},
          {"tile_size", {m.tile_size[0], m.tile_size[1]}},
          {"btf", tensor_facts(m.btf)},
          {"votf", m.votf ? tensor_facts(*m.votf) : nlohmann::json()},
          {"votf_absent_because", m.votf               ? ""
                                  : m.dataset_had_votf ? "coverage is complete at every view"
                                                       : "the dataset has no VOTF"},
          {"light_basis", evaluator.light_basis_size()},
          {"grey", evaluator.grey()},
          {"lit_from_below", evaluator.lit_from_below()},
          {"seen_from_below", evaluator.seen_from_below()},
          {"tile",
           {{"kind", kind_name(t.kind)},
            {"name", t.name},
            {"parameters", t.parameters},
            {"voxel", t.voxel},
            {"path", t.path},
            {"shell", {t.shell_bottom, t.shell_top}},
            {"mesh_crc", t.mesh_crc}}}};
}

nlohmann::json transfer_facts(const TransferAsset& t) {
  nlohmann::json objects = nlohmann::json::array();
  for (const TransferObjectAsset& o : t.objects)
    objects.push_back({{"name", o.name},
                       {"vertices", o.vertex_count},
                       {"material", o.material},
                       {"tile_size", o.tile_size},
                       {"light_basis", o.light_basis_size},
                       {"projection_error", o.projection_error},
                       {"compression_error", o.compression_error},
                       {"model", tensor_facts(o.model)}});
  return {
      {"srbf_level", t.srbf_level}, {"lobes", icosphere_size(t.srbf_level)},    {"srbf_bandwidth", t.srbf_bandwidth},
      {"directions", t.directions}, {"bounce_directions", t.bounce_directions}, {"bounces", t.bounces},
      {"objects", objects}};
}

}  // namespace

nlohmann::json tensor_facts(const TensorAsset& tensor) {
  const ClusteredTucker& m = tensor.model;
  nlohmann::json clusters = nlohmann::json::array();
  for (const TuckerCluster& c : m.clusters) clusters.push_back(c.core.shape());
  return {{"method", method_name(m.method)},
          {"shape", m.shape},
          {"cluster_mode", m.mode},
          {"cores", clusters},
          {"max_terms", tensor.max_terms},
          {"relative_error", tensor.relative_error},
          {"psnr_db", std::isinf(tensor.psnr_db) ? nlohmann::json("inf") : nlohmann::json(tensor.psnr_db)},
          {"compressed_bytes", model_bytes(m)},
          {"multiply_adds_per_element", element_multiply_adds(m)}};
}

nlohmann::json asset_facts(const std::string& path) {
  const AssetHeader h = read_asset_header(path);
  nlohmann::json out = {{"path", path},
                        {"kind", h.kind},
                        {"format", {h.format_major, h.format_minor}},
                        {"bytes", h.bytes},
                        {"provenance",
                         {{"tool", h.provenance.tool_version},
                          {"command_line", h.provenance.command_line},
                          {"parameters", h.provenance.parameters}}}};
  if (h.kind == "SRBF lighting") out["lighting"] = lighting_facts(read_lighting_asset(path));
  if (h.kind == "tensor model") out["tensor"] = tensor_facts(read_tensor_asset(path));
  if (h.kind == "meso-structure material") out["material"] = material_facts(read_material_asset(path));
  if (h.kind == "radiance transfer") out["transfer"] = transfer_facts(read_transfer_asset(path));
  return out;
}

std::string sidecar_path(const std::string& output) { return output + ".json"; }

void write_sidecar(OutputGroup& files, const std::string& output, const nlohmann::json& facts) {
  const std::string text = facts.dump(1) + "\n";
  write_file_atomically(files.add(sidecar_path(output)), std::vector<std::uint8_t>(text.begin(), text.end()));
}

}  // namespace brt
