// Test plugin built for a future ABI major version: the host must refuse it.
#include "brt/shading_plugin.h"

namespace {
const brt_shading_plugin table = {sizeof(brt_shading_plugin),
                                  BRT_SHADING_ABI_MAJOR + 1,
                                  0,
                                  "test_bad_abi",
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr};
}

extern "C" BRT_SHADING_PLUGIN_EXPORT const brt_shading_plugin* brt_shading_plugin_entry(void) { return &table; }
