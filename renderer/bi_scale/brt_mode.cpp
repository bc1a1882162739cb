#include "renderer/bi_scale/brt_mode.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

#include "core/asset/lighting_asset.h"
#include "core/math/constants.h"
#include "core/util/crc.h"
#include "core/util/error.h"

namespace brt {

double sample_pixel_angle(const Camera& camera, int spp) {
  return 2 * std::tan(camera.fov_degrees * kPi / 360) / camera.height / std::sqrt(double(spp));
}

void warn_if_fitted_to_another_map(const Scene& scene, const std::string& lighting_path) {
  const LightingAsset lighting = read_lighting_asset(lighting_path);
  if (!lighting.has_source()) return;  // written before format 1.5: nothing recorded
  const Environment& e = scene.environment;
  if (e.map_path.empty()) {
    fmt::print(stderr,
               "brt-render: warning: {} was fitted to {}, but the scene's environment is a constant colour: the "
               "background shows one light and BRT lights the scene with another\n",
               lighting_path, lighting.source_path);
  } else if (file_crc32(e.map_path) != lighting.source_crc) {
    fmt::print(stderr,
               "brt-render: warning: {} was fitted to {} (CRC-32 {:08x}), but the scene's environment map is {} "
               "(CRC-32 {:08x}): the background shows one map and BRT lights the scene with another (fit it with "
               "brt-compress light)\n",
               lighting_path, lighting.source_path, lighting.source_crc, e.map_path, file_crc32(e.map_path));
  }
}

int use_brt_plugin(Scene& scene, const BrtModeAssets& assets) {
  warn_if_fitted_to_another_map(scene, assets.lighting);
  // The transfer's Lambert materials: flat Lambert on every object that uses them.
  std::vector<bool> used(scene.materials.size(), false), lambert(scene.materials.size(), true);
  for (const SceneObject& o : scene.objects) {
    used[o.material] = true;
    lambert[o.material] = lambert[o.material] && is_flat_lambert(scene.materials[o.material], o);
  }
  for (std::size_t i = 0; i < lambert.size(); ++i) lambert[i] = lambert[i] && used[i];
  // The objects the plugin shades, which a transfer of this scene holds (emitters and other
  // materials stay the host's, and no transfer can hold them): the plugin refuses a transfer
  // whose objects are other ones.
  nlohmann::json names = nlohmann::json::array();
  for (const SceneObject& o : scene.objects)
    if (scene.materials[o.material].kind == Material::Kind::bi_scale || lambert[o.material]) names.push_back(o.name);
  int count = 0;
  for (std::size_t i = 0; i < scene.materials.size(); ++i) {
    Material& m = scene.materials[i];
    if (m.kind != Material::Kind::bi_scale && !lambert[i]) continue;
    nlohmann::json parameters = {{"mode", "brt"},
                                 {"scene_objects", names},
                                 {"transfer", std::filesystem::absolute(assets.transfer).string()},
                                 {"lighting", std::filesystem::absolute(assets.lighting).string()},
                                 {"rotate_y", scene.environment.rotation_degrees},
                                 {"lighting_scale", scene.environment.scale},
                                 {"pixel_angle", assets.pixel_angle},
                                 {"visibility_aa", assets.visibility_aa},
                                 {"votf", assets.votf},
                                 {"sharp_lights", assets.sharp_lights}};
    if (!assets.indirect_transfer.empty())
      parameters["indirect_transfer"] = std::filesystem::absolute(assets.indirect_transfer).string();
    if (lambert[i]) {
      parameters["material"] = "lambert";
      parameters["albedo"] = {m.bsdf.albedo.r, m.bsdf.albedo.g, m.bsdf.albedo.b};
    } else {
      parameters["material"] = std::filesystem::absolute(m.bi_scale.asset).string();
      parameters["tile_size"] = m.bi_scale.tile_size;
    }
    ++count;
    m.kind = Material::Kind::plugin;
    m.plugin = "brt_shading";
    m.parameters_json = parameters.dump();
  }
  if (count == 0) throw Error(scene.file + ": --mode brt: the scene has no bi_scale or Lambert material");
  return count;
}

int use_path_plugin(Scene& scene, bool votf) {
  int count = 0;
  for (Material& m : scene.materials) {
    if (m.kind != Material::Kind::bi_scale) continue;
    const nlohmann::json parameters = {{"mode", "path"},
                                       {"material", std::filesystem::absolute(m.bi_scale.asset).string()},
                                       {"tile_size", m.bi_scale.tile_size},
                                       {"votf", votf}};
    m.kind = Material::Kind::plugin;
    m.plugin = "brt_shading";
    m.parameters_json = parameters.dump();
    ++count;
  }
  if (count == 0) throw Error(scene.file + ": --mode path: the scene has no bi_scale material");
  return count;
}

}  // namespace brt
