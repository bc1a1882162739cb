#include "renderer/bi_scale/brt_mode.h"

#include <nlohmann/json.hpp>

#include <filesystem>

#include "core/util/error.h"

namespace brt {

int use_brt_plugin(Scene& scene, const BrtModeAssets& assets) {
  int count = 0;
  for (Material& m : scene.materials) {
    if (m.kind != Material::Kind::bi_scale) continue;
    const nlohmann::json parameters = {{"material", std::filesystem::absolute(m.bi_scale.asset).string()},
                                       {"tile_size", m.bi_scale.tile_size},
                                       {"mode", "brt"},
                                       {"transfer", std::filesystem::absolute(assets.transfer).string()},
                                       {"lighting", std::filesystem::absolute(assets.lighting).string()},
                                       {"rotate_y", scene.environment.rotation_degrees}};
    m.kind = Material::Kind::plugin;
    m.plugin = "brt_shading";
    m.parameters_json = parameters.dump();
    ++count;
  }
  if (count == 0) throw Error(scene.file + ": --mode brt: the scene has no bi_scale material");
  return count;
}

}  // namespace brt
