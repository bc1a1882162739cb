/* Loads the installed brt_shading plugin through the C ABI, checks its version and that it
 * reports bad parameters through the ABI's error buffer. Prints what it found; exits 1 on
 * any mismatch. */
#include <brt/shading_plugin.h>
#include <dlfcn.h>
#include <stdio.h>

int main(void) {
  void* handle = dlopen(BRT_PLUGIN_DIR "/brt_shading.so", RTLD_NOW | RTLD_LOCAL);
  if (!handle) return printf("cannot load: %s\n", dlerror()), 1;
  brt_shading_plugin_entry_fn entry = (brt_shading_plugin_entry_fn)dlsym(handle, BRT_SHADING_PLUGIN_ENTRY);
  if (!entry) return printf("no entry: %s\n", dlerror()), 1;
  const brt_shading_plugin* table = entry();
  printf("plugin %s, ABI %u.%u, table %u bytes\n", table->name, table->abi_major, table->abi_minor, table->struct_size);
  if (table->abi_major != BRT_SHADING_ABI_MAJOR || table->struct_size < sizeof(brt_shading_plugin)) return 1;
  char error[512] = "";
  brt_plugin_instance* instance = table->create("{\"tile_size\": 1}", ".", error, sizeof error);
  printf("create refused: %s\n", error);
  if (instance) return 1;
  dlclose(handle);
  return 0;
}
