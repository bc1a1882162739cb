// Test plugin (ABI 1.4): declares through accept_needs what its accept_hit reads, and
// accept_hit keeps a hit only when the host kept to that declaration, so a surface that
// renders at all proves it. Parameters: {"needs": "keeps"} declares BRT_KEEPS_EVERY_HIT
// and rejects every hit it is asked about (the host must not ask); {"needs": "uv"}
// declares BRT_HIT_UV and keeps hits whose position and normal are 0 and whose uv is not;
// {"needs": "all"} declares all three and keeps hits with every one of them set. Shades 1.
#include <cstring>

#include "brt/shading_plugin.h"

struct brt_plugin_instance {
  uint32_t needs;
};

namespace {

bool set(const float* v, int n) {
  for (int i = 0; i < n; ++i)
    if (v[i] != 0) return true;
  return false;
}

brt_plugin_instance* create(const char* parameters, const char*, char*, size_t) {
  if (std::strstr(parameters, "\"keeps\"")) return new brt_plugin_instance{BRT_KEEPS_EVERY_HIT};
  if (std::strstr(parameters, "\"uv\"")) return new brt_plugin_instance{BRT_HIT_UV};
  return new brt_plugin_instance{BRT_HIT_POSITION | BRT_HIT_NORMAL | BRT_HIT_UV};
}
void destroy(brt_plugin_instance* instance) { delete instance; }
int bind_mesh(brt_plugin_instance*, uint32_t, const brt_mesh_view*, char*, size_t) { return 1; }
int accept_hit(const brt_plugin_instance* instance, const brt_hit* hit) {
  if (instance->needs == BRT_KEEPS_EVERY_HIT) return 0;
  if (instance->needs == BRT_HIT_UV) return !set(hit->position, 3) && !set(hit->normal, 3) && set(hit->uv, 2);
  return set(hit->position, 3) && set(hit->normal, 3) && set(hit->uv, 2);
}
void shade(const brt_plugin_instance*, const brt_hit*, const float*, float radiance[3]) {
  radiance[0] = radiance[1] = radiance[2] = 1;
}
uint32_t accept_needs(const brt_plugin_instance* instance, uint32_t) { return instance->needs; }

const brt_shading_plugin table = {sizeof(brt_shading_plugin),
                                  BRT_SHADING_ABI_MAJOR,
                                  BRT_SHADING_ABI_MINOR,
                                  "test_needs",
                                  create,
                                  destroy,
                                  bind_mesh,
                                  accept_hit,
                                  shade,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  accept_needs};

}  // namespace

extern "C" BRT_SHADING_PLUGIN_EXPORT const brt_shading_plugin* brt_shading_plugin_entry(void) { return &table; }
