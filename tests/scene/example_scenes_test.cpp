// The example scenes under scenes/ load, and every key they use is documented in
// schemas/scene.schema.json (so the schema, the loader and the examples agree).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace brt {
namespace {

using nlohmann::json;

const json& resolve(const json& node, const json& root) {
  if (!node.contains("$ref")) return node;
  const std::string ref = node["$ref"];  // "#/$defs/name"
  return root["$defs"][ref.substr(ref.rfind('/') + 1)];
}

// Empty when `value` fits `schema`'s keys, else the first undocumented key path.
std::string undocumented_key(const json& value, const json& schema_node, const json& root, const std::string& path) {
  const json& s = resolve(schema_node, root);
  if (s.contains("oneOf")) {
    std::string first;
    for (const json& branch : s["oneOf"]) {
      const json& b = resolve(branch, root);
      const bool type_matches = !value.is_object() || !b.contains("properties") || !b["properties"].contains("type") ||
                                !b["properties"]["type"].contains("const") ||
                                (value.contains("type") && value["type"] == b["properties"]["type"]["const"]);
      if (!type_matches) continue;
      const std::string e = undocumented_key(value, b, root, path);
      if (e.empty()) return "";
      if (first.empty()) first = e;
    }
    return first.empty() ? path + " (no matching alternative)" : first;
  }
  if (value.is_array() && s.contains("items")) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      const std::string e = undocumented_key(value[i], s["items"], root, path + "[" + std::to_string(i) + "]");
      if (!e.empty()) return e;
    }
  }
  if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it) {
      const std::string key_path = path.empty() ? it.key() : path + "." + it.key();
      if (s.contains("properties") && s["properties"].contains(it.key())) {
        const std::string e = undocumented_key(it.value(), s["properties"][it.key()], root, key_path);
        if (!e.empty()) return e;
      } else if (s.contains("additionalProperties") && s["additionalProperties"].is_object()) {
        const std::string e = undocumented_key(it.value(), s["additionalProperties"], root, key_path);
        if (!e.empty()) return e;
      } else if (s.contains("properties")) {
        return key_path;
      }
    }
  }
  return "";
}

// The "assets/..." paths a scene names.
std::vector<std::string> built_assets(const std::string& text) {
  std::vector<std::string> out;
  for (std::size_t at = text.find("\"assets/"); at != std::string::npos; at = text.find("\"assets/", at + 1))
    out.push_back(text.substr(at + 1, text.find('"', at + 1) - at - 1));
  return out;
}

// scenes/recipes.json has a recipe for the asset: a list of brt-compress commands, the
// last writing it (-o ASSET).
bool has_recipe(const std::string& asset) {
  std::ifstream in(std::string(BRT_SOURCE_DIR) + "/scenes/recipes.json");
  const json recipes = json::parse(in);
  if (!recipes.contains(asset) || recipes[asset].empty()) return false;
  const json& last = recipes[asset].back();
  for (std::size_t i = 0; i + 1 < last.size(); ++i)
    if (last[i] == "-o" && last[i + 1] == asset) return true;
  return false;
}

TEST(ExampleScenes, LoadAndUseOnlyDocumentedKeys) {
  std::ifstream schema_file(std::string(BRT_SOURCE_DIR) + "/schemas/scene.schema.json");
  const json schema = json::parse(schema_file);
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(BRT_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() != ".json" || entry.path().filename() == "recipes.json") continue;
    ++scenes;
    std::ifstream in(entry.path());
    const json scene = json::parse(in);
    EXPECT_EQ(undocumented_key(scene, schema, schema, ""), "") << entry.path();
    // Scenes with built assets (scenes/assets/, not committed) are loaded by the test that
    // builds the small one (GroundTruth.SmallBunnySpongeSceneBuildsAndRenders) and by the
    // ground-truth benchmark; here every asset they name must have a build recipe.
    // A scene with bi-scale materials names its BRT assets, so that brt-render and brt-view
    // render it as it is once scripts/build-scenes.sh has built them.
    bool bi_scale = false;
    for (const auto& m : scene.value("materials", json::object())) bi_scale = bi_scale || m.value("type", "") == "bi_scale";
    if (bi_scale) {
      EXPECT_TRUE(scene.contains("brt") && scene["brt"].contains("transfer")) << entry.path();
    }
    const std::vector<std::string> assets = built_assets(scene.dump());
    for (const std::string& asset : assets) EXPECT_TRUE(has_recipe(asset)) << entry.path() << ": " << asset;
    if (assets.empty()) {
      EXPECT_NO_THROW(load_scene(entry.path().string())) << entry.path();
    }
  }
  EXPECT_GE(scenes, 2);
  // The checker itself notices an undocumented key.
  EXPECT_EQ(undocumented_key(json::parse(R"({"camera": {"eye": [0, 0, 1], "zoom": 2}})"), schema, schema, ""),
            "camera.zoom");
  EXPECT_EQ(undocumented_key(json::parse(R"({"materials": {"m": {"type": "lambert", "ior": 2}}})"), schema, schema, ""),
            "materials.m.ior");
}

}  // namespace
}  // namespace brt
