// Test plugin built for an older ABI major version (0.9): the host must refuse it, as a
// host of an older major refuses a newer plugin (test_bad_abi).
#include "brt/shading_plugin.h"

namespace {
const brt_shading_plugin table = {BRT_SHADING_TABLE_SIZE_1_0,
                                  BRT_SHADING_ABI_MAJOR - 1,
                                  9,
                                  "test_old_abi",
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr};
}

extern "C" BRT_SHADING_PLUGIN_EXPORT const brt_shading_plugin* brt_shading_plugin_entry(void) { return &table; }
