// Test plugin that exports the wrong symbol: the host must report dlerror()'s message.
extern "C" __attribute__((visibility("default"))) int not_the_brt_entry(void) { return 0; }
