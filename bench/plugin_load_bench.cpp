// How long a host waits to load a plugin: dlopen of brt_shading.so (and its dependencies)
// against a minimal plugin (tests/plugins/checker_plugin.cpp) as the baseline, each in a
// fresh process (a library already loaded costs nothing the second time), alternating,
// median of the runs.
//   brt_plugin_load_bench [--runs 9]
#include <dlfcn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

// Milliseconds a fresh child takes to dlopen `path` and find the entry point.
double load_ms(const std::string& path) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const auto start = std::chrono::steady_clock::now();
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    const bool found = handle && ::dlsym(handle, "brt_shading_plugin_entry");
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const double out = found ? ms : -1;
    (void)!::write(fds[1], &out, sizeof out);
    ::_exit(0);
  }
  double ms = -1;
  (void)!::read(fds[0], &ms, sizeof ms);
  ::close(fds[0]);
  ::close(fds[1]);
  ::waitpid(pid, nullptr, 0);
  return ms;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 9;
  for (int i = 1; i + 1 < argc; i += 2)
    if (std::string(argv[i]) == "--runs") runs = std::max(1, std::atoi(argv[i + 1]));
  const std::string plugin = BRT_PLUGIN, baseline = BRT_BASELINE_PLUGIN;
  std::vector<double> a, b;
  for (int r = 0; r < runs; ++r) {
    a.push_back(load_ms(plugin));
    b.push_back(load_ms(baseline));
  }
  if (median(a) < 0 || median(b) < 0) {
    std::fprintf(stderr, "brt_plugin_load_bench: a plugin did not load\n");
    return 1;
  }
  std::printf("dlopen + entry point, median of %d fresh processes each (alternating):\n", runs);
  std::printf(
      "  brt_shading.so      %8.2f ms\n  minimal plugin      %8.2f ms (baseline)\n  ratio               %8.2fx\n",
      median(a), median(b), median(a) / median(b));
  return 0;
}
