#include "renderer/bi_scale/ground_truth.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>

#include "core/meso/shell_mapping.h"
#include "core/meso/tile_geometry.h"
#include "core/util/error.h"

namespace brt {
namespace {

// The tile a material was simulated from, rebuilt and checked.
TriangleMesh rebuild_tile(const Scene& scene, const SceneObject& object, const Material& m) {
  const MaterialAsset& asset = *m.bi_scale.material;
  const std::string where =
      fmt::format("{}: object '{}', material '{}' ({})", scene.file, object.name, m.name, m.bi_scale.asset);
  if (asset.tile.kind == TileSource::Kind::measured)
    throw Error(where +
                ": the material comes from measured (imported) data and has no tile geometry, so it "
                "has no explicit-geometry ground truth");
  double tile_size[2] = {1, 1};
  TriangleMesh tile;
  try {
    tile = build_tile_mesh(asset.tile, std::filesystem::path(m.bi_scale.asset).parent_path().string(), tile_size);
  } catch (const Error& e) {
    throw Error(where + ": rebuilding its tile: " + e.what());
  }
  const std::uint32_t crc = mesh_crc(tile);
  if (crc != asset.tile.mesh_crc)
    throw Error(
        fmt::format("{}: the rebuilt tile geometry (CRC-32 {:08x}) is not the one the BTF was simulated "
                    "from ({:08x}): its source changed since; simulate the material again",
                    where, crc, asset.tile.mesh_crc));
  return tile;
}

Material surface_material(const Material& m) {
  Material out;
  out.name = "ground-truth:" + m.name;
  out.bsdf = make_bsdf(m.bi_scale.material->tile.reflectance);
  return out;
}

}  // namespace

std::vector<GroundTruthObject> expand_ground_truth(Scene& scene) {
  std::vector<GroundTruthObject> report;
  std::map<std::uint32_t, std::uint32_t> replacement;  // bi_scale material -> its surface material
  std::map<std::uint32_t, TriangleMesh> tiles;
  for (SceneObject& object : scene.objects) {
    const std::uint32_t index = object.material;
    if (scene.materials[index].kind != Material::Kind::bi_scale) continue;
    const auto start = std::chrono::steady_clock::now();
    const Material m = scene.materials[index];
    if (!tiles.count(index)) {
      tiles[index] = rebuild_tile(scene, object, m);
      replacement[index] = static_cast<std::uint32_t>(scene.materials.size());
      scene.materials.push_back(surface_material(m));
    }
    ShellMappingOptions options;
    options.tile_size = m.bi_scale.tile_size;
    options.shell_top = m.bi_scale.material->tile.shell_top;
    GroundTruthObject entry;
    entry.name = object.name;
    entry.macro_triangles = object.mesh.triangle_count();
    entry.tile_triangles = tiles[index].triangle_count();
    const Bounds b = bounds_of(object.mesh);
    entry.tiles_across = std::max({b.extent().x, b.extent().y, b.extent().z}) / options.tile_size;
    try {
      object.mesh = map_tile_over_surface(object.mesh, tiles[index], options).mesh;
    } catch (const Error& e) {
      throw Error(fmt::format("{}: object '{}', material '{}': {}", scene.file, object.name, m.name, e.what()));
    }
    if (object.mesh.triangle_count() == 0)
      throw Error(
          fmt::format("{}: object '{}', material '{}': no tile geometry falls inside the object's uv "
                      "footprint",
                      scene.file, object.name, m.name));
    object.material = replacement[index];
    entry.triangles = object.mesh.triangle_count();
    entry.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.push_back(entry);
  }
  return report;
}

}  // namespace brt
