// Test plugin (ABI 1.5, without accept_needs): every camera hit covers half its pixel
// (coverage 0.5), and a surface shades as the distance the host reports for the hit (all
// three channels), so a test sees which distance a camera ray continued behind a partly
// covering surface gets. Its shade reads none of position, normal and uv (shade_needs 0):
// its camera hits come partial, and the host completes them for the path behind. No
// parameters.
#include <cstdio>

#include "brt/shading_plugin.h"

struct brt_plugin_instance {};

namespace {

brt_plugin_instance* create(const char*, const char*, char*, size_t) { return new brt_plugin_instance; }
void destroy(brt_plugin_instance* instance) { delete instance; }
int bind_mesh(brt_plugin_instance*, uint32_t, const brt_mesh_view*, char*, size_t) { return 1; }
int accept_hit(const brt_plugin_instance*, const brt_hit*) { return 1; }
void shade(const brt_plugin_instance*, const brt_hit* hit, const float*, float radiance[3]) {
  for (int c = 0; c < 3; ++c) radiance[c] = hit->distance;
}
float coverage(const brt_plugin_instance*, const brt_hit* hit) { return hit->ray_kind == BRT_RAY_CAMERA ? 0.5f : 1.0f; }
uint32_t shade_needs(const brt_plugin_instance*, uint32_t) { return 0; }  // shade reads the distance alone

const brt_shading_plugin table = {BRT_SHADING_TABLE_SIZE_1_5,
                                  BRT_SHADING_ABI_MAJOR,
                                  5,
                                  "test_layers",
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
                                  coverage,
                                  nullptr,
                                  shade_needs,
                                  0,  // past struct_size: never read
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr};  // no shade_hits (ABI 1.7)

}  // namespace

extern "C" BRT_SHADING_PLUGIN_EXPORT const brt_shading_plugin* brt_shading_plugin_entry(void) { return &table; }
