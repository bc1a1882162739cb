#include "tests/support/gltf_files.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace brt::test {
namespace {

std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned n =
        bytes[i] << 16 | (i + 1 < bytes.size() ? bytes[i + 1] << 8 : 0) | (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += digits[n >> 18 & 63];
    out += digits[n >> 12 & 63];
    out += i + 1 < bytes.size() ? digits[n >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? digits[n & 63] : '=';
  }
  return out;
}

template <typename T>
void put(std::vector<unsigned char>& bytes, const std::vector<T>& values) {
  const auto* p = reinterpret_cast<const unsigned char*>(values.data());
  bytes.insert(bytes.end(), p, p + values.size() * sizeof(T));
}

}  // namespace

const std::vector<float> kQuadPositions = {0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1};
const std::vector<float> kQuadNormals = {0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0};
const std::vector<float> kQuadUv0 = {0, 0, 1, 0, 1, 1, 0, 1};
const std::vector<float> kQuadUv1 = {0.25f, 0.5f, 0.75f, 0.5f, 0.75f, 1, 0.25f, 1};
const std::vector<std::uint16_t> kQuadIndices = {0, 2, 1, 0, 3, 2};
const double kCameraYfov = 0.7;

std::string two_quads_gltf(const std::string& external_buffer, bool camera_and_light) {
  std::vector<unsigned char> buffer;
  put(buffer, kQuadPositions);  // offset 0, 48 bytes
  put(buffer, kQuadNormals);    // 48
  put(buffer, kQuadUv0);        // 96, 32 bytes
  put(buffer, kQuadUv1);        // 128
  put(buffer, kQuadIndices);    // 160, 12 bytes
  using nlohmann::json;
  auto view = [](int offset, int length) {
    return json{{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}};
  };
  auto accessor = [](int view_index, int component, int count, const char* type) {
    return json{{"bufferView", view_index}, {"componentType", component}, {"count", count}, {"type", type}};
  };
  json positions = accessor(0, 5126, 4, "VEC3");
  positions["min"] = {0, 0, 0}, positions["max"] = {1, 0, 1};
  const json attributes = {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}, {"TEXCOORD_1", 3}};
  json gltf = {{"asset", {{"version", "2.0"}}},
               {"scene", 0},
               {"scenes", {{{"nodes", {0, 1}}}}},
               {"nodes",
                {{{"mesh", 0}, {"name", "cloth"}},
                 {{"mesh", 1}, {"name", "tile"}, {"translation", {0, 1, 0}}, {"scale", {2, 2, 2}}}}},
               {"meshes",
                {{{"primitives", {{{"attributes", attributes}, {"indices", 4}, {"material", 0}}}}},
                 {{"primitives", {{{"attributes", attributes}, {"indices", 4}, {"material", 1}}}}}}},
               {"materials",
                {{{"name", "cloth"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.25, 0.125, 1}}}}},
                 {{"name", "tile"}}}},
               {"buffers",
                {{{"byteLength", buffer.size()},
                  {"uri", external_buffer.empty() ? "data:application/octet-stream;base64," + base64(buffer)
                                                  : std::filesystem::path(external_buffer).filename().string()}}}},
               {"bufferViews", {view(0, 48), view(48, 48), view(96, 32), view(128, 32), view(160, 12)}},
               {"accessors",
                {positions, accessor(1, 5126, 4, "VEC3"), accessor(2, 5126, 4, "VEC2"), accessor(3, 5126, 4, "VEC2"),
                 accessor(4, 5123, 6, "SCALAR")}}};
  if (camera_and_light) {
    // A camera at (0, 1, 5) looking down -z (glTF's default); a sun pointing straight down
    // (-z turned -90 degrees about x), colour (1, 0.5, 0.25) at intensity 2.
    gltf["cameras"] = {
        {{"type", "perspective"}, {"perspective", {{"yfov", kCameraYfov}, {"aspectRatio", 1.5}, {"znear", 0.1}}}}};
    gltf["extensionsUsed"] = {"KHR_lights_punctual"};
    const json sun = {{"type", "directional"}, {"color", {1, 0.5, 0.25}}, {"intensity", 2}};
    gltf["extensions"]["KHR_lights_punctual"]["lights"] = json::array({sun});
    gltf["nodes"].push_back({{"name", "view"}, {"camera", 0}, {"translation", {0, 1, 5}}});
    json sun_node = {{"name", "sun"}, {"rotation", {-0.70710678118654752, 0, 0, 0.70710678118654752}}};
    sun_node["extensions"]["KHR_lights_punctual"]["light"] = 0;
    gltf["nodes"].push_back(sun_node);
    gltf["scenes"][0]["nodes"] = {0, 1, 2, 3};
  }
  if (!external_buffer.empty())
    std::ofstream(external_buffer, std::ios::binary)
        .write(reinterpret_cast<const char*>(buffer.data()), std::streamsize(buffer.size()));
  return gltf.dump();
}

}  // namespace brt::test
