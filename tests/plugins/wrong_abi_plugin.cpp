// Test plugins built for another ABI major version, which the host must refuse: built as
// test_bad_abi (a future major, 2.0) and test_old_abi (an older one, 0.9), so that both a
// host older than its plugin and one newer are covered.
#include "brt/shading_plugin.h"

namespace {
const brt_shading_plugin table = {BRT_SHADING_TABLE_SIZE_1_0,
                                  TEST_ABI_MAJOR,
                                  TEST_ABI_MINOR,
                                  TEST_PLUGIN_NAME,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
                                  nullptr,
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
}

extern "C" BRT_SHADING_PLUGIN_EXPORT const brt_shading_plugin* brt_shading_plugin_entry(void) { return &table; }
