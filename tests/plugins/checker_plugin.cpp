// Test plugin: a cut-out checkerboard of constant radiance. Squares where
// floor(u * checks) + floor(v * checks) is odd are holes (every ray passes through them),
// the others shade as `color`. Parameters: {"color": [r, g, b], "checks": N}.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>

#include "brt/shading_plugin.h"

struct brt_plugin_instance {
  float color[3] = {1, 1, 1};
  double checks = 4;
};

namespace {

void set_error(char* error, size_t size, const char* message) { std::snprintf(error, size, "%s", message); }

brt_plugin_instance* create(const char* parameters, const char*, char* error, size_t error_size) {
  const nlohmann::json p = nlohmann::json::parse(parameters, nullptr, false);
  if (p.is_discarded() || !p.is_object())
    return set_error(error, error_size, "parameters are not a JSON object"), nullptr;
  auto* instance = new brt_plugin_instance;
  for (auto it = p.begin(); it != p.end(); ++it) {
    if (it.key() == "color" && it->is_array() && it->size() == 3) {
      for (int c = 0; c < 3; ++c) instance->color[c] = (*it)[c].get<float>();
    } else if (it.key() == "checks" && it->is_number() && it->get<double>() > 0) {
      instance->checks = it->get<double>();
    } else {
      set_error(error, error_size, ("parameters." + it.key() + ": unknown key or bad value").c_str());
      delete instance;
      return nullptr;
    }
  }
  return instance;
}

void destroy(brt_plugin_instance* instance) { delete instance; }

int bind_mesh(brt_plugin_instance*, uint32_t, const brt_mesh_view* mesh, char* error, size_t error_size) {
  if (!mesh->uvs) return set_error(error, error_size, "the checkerboard needs a mesh with uvs"), 0;
  return 1;
}

int accept_hit(const brt_plugin_instance* instance, const brt_hit* hit) {
  const long sum =
      std::lround(std::floor(hit->uv[0] * instance->checks)) + std::lround(std::floor(hit->uv[1] * instance->checks));
  return sum % 2 == 0;
}

void shade(const brt_plugin_instance* instance, const brt_hit*, const float*, float radiance[3]) {
  for (int c = 0; c < 3; ++c) radiance[c] = instance->color[c];
}

// A 1.0 plugin (its table ends at shade): hosts of 1.1 and later still load it.
const brt_shading_plugin table = {BRT_SHADING_TABLE_SIZE_1_0,
                                  BRT_SHADING_ABI_MAJOR,
                                  0,
                                  "test_checker",
                                  create,
                                  destroy,
                                  bind_mesh,
                                  accept_hit,
                                  shade,
                                  nullptr,  // past struct_size: never read
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  0,  // no ray state (ABI 1.6)
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr};  // no shade_hits (ABI 1.7)

}  // namespace

extern "C" BRT_SHADING_PLUGIN_EXPORT const brt_shading_plugin* brt_shading_plugin_entry(void) { return &table; }
