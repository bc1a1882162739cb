// Test plugin (ABI 1.5): declares through accept_needs what its accept_hit reads and
// through shade_needs what its shade reads, and each keeps to it only if the host did, so
// a surface that renders 1 proves it. Parameter "needs": "keeps" declares
// BRT_KEEPS_EVERY_HIT and rejects every hit it is asked about (the host must not ask);
// "uv" declares BRT_HIT_UV and keeps hits whose position and normal are 0 and whose uv is
// not; "all" declares all three and keeps hits with every one of them set. Parameter
// "shade": "uv" declares BRT_HIT_UV for shade, which then gives 1 for a hit whose position
// and normal are 0 and whose uv is not (else 0.5); "all" (the default) declares all three
// and gives 1 for a hit with every one of them set.
#include <cstring>

#include "brt/shading_plugin.h"

struct brt_plugin_instance {
  uint32_t needs, shade_needs;
};

namespace {

bool set(const float* v, int n) {
  for (int i = 0; i < n; ++i)
    if (v[i] != 0) return true;
  return false;
}

constexpr uint32_t kAll = BRT_HIT_POSITION | BRT_HIT_NORMAL | BRT_HIT_UV;

// Whether a hit has exactly the fields `needs` asks for among position, normal and uv.
bool kept_to(uint32_t needs, const brt_hit* hit) {
  if (needs == BRT_HIT_UV) return !set(hit->position, 3) && !set(hit->normal, 3) && set(hit->uv, 2);
  return set(hit->position, 3) && set(hit->normal, 3) && set(hit->uv, 2);
}

// Whether the string parameter `key` is `value` in the parameters' JSON text.
bool is(const char* parameters, const char* key, const char* value) {
  const char* at = std::strstr(parameters, key);
  if (!at) return false;
  at += std::strlen(key);
  while (*at == '"' || *at == ':' || *at == ' ') ++at;
  return std::strncmp(at, value, std::strlen(value)) == 0 && at[std::strlen(value)] == '"';
}

brt_plugin_instance* create(const char* parameters, const char*, char*, size_t) {
  const uint32_t shade_needs = is(parameters, "\"shade\"", "uv") ? BRT_HIT_UV : kAll;
  if (is(parameters, "\"needs\"", "keeps")) return new brt_plugin_instance{BRT_KEEPS_EVERY_HIT, shade_needs};
  if (is(parameters, "\"needs\"", "uv")) return new brt_plugin_instance{BRT_HIT_UV, shade_needs};
  return new brt_plugin_instance{kAll, shade_needs};
}
void destroy(brt_plugin_instance* instance) { delete instance; }
int bind_mesh(brt_plugin_instance*, uint32_t, const brt_mesh_view*, char*, size_t) { return 1; }
int accept_hit(const brt_plugin_instance* instance, const brt_hit* hit) {
  if (instance->needs == BRT_KEEPS_EVERY_HIT) return 0;
  return kept_to(instance->needs, hit);
}
void shade(const brt_plugin_instance* instance, const brt_hit* hit, const float*, float radiance[3]) {
  radiance[0] = radiance[1] = radiance[2] = kept_to(instance->shade_needs, hit) ? 1.0f : 0.5f;
}
uint32_t accept_needs(const brt_plugin_instance* instance, uint32_t) { return instance->needs; }
uint32_t shade_needs(const brt_plugin_instance* instance, uint32_t) { return instance->shade_needs; }

const brt_shading_plugin table = {BRT_SHADING_TABLE_SIZE_1_5,
                                  BRT_SHADING_ABI_MAJOR,
                                  5,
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
                                  accept_needs,
                                  shade_needs,
                                  0,  // past struct_size: never read
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr};  // no shade_hits (ABI 1.7)

}  // namespace

extern "C" BRT_SHADING_PLUGIN_EXPORT const brt_shading_plugin* brt_shading_plugin_entry(void) { return &table; }
