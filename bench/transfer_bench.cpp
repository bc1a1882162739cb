// The macro-scale transfer precompute and compression (brt-compress transfer) on the bunny
// scenes: level 0 (bunny_sponge_small) and level 2 (bunny_sponge), 642 SRBFs, 2 bounces.
// Runs the command as a user would and reports its stage times, peak memory (of the child,
// from wait4), rays, raw and compressed bytes; and, in the same run, plain Embree on the
// same macro meshes: the same kind of rays (from every vertex along the lattice directions
// above its tangent plane, rtcOccluded1, no occlusion filter), so rays/s of the direct
// stage (ray casting, the VOTF filter, light basis and SRBF integrals) is a ratio to it.
// Each precompute stage's floor: the rays and multiply-adds the command reports it did
// ("work of this run"), at plain Embree's ray rate and the machine's float GEMM rate, both
// measured here on every thread.
//   brt_transfer_bench [SCENE.json ...]   (default: the two bunny scenes; build their
//   assets first: bash scripts/build-scenes.sh --no-brt)
//   brt_transfer_bench --processes 1,2 [SCENE.json ...]   (default: the level-2 bunny) runs
//   brt-compress-mpi under mpirun at each process count, the machine's cores shared among
//   the processes (--threads), and reports each stage's time and the bytes it exchanged.
#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "compressor/transfer/srbf_projection.h"
#include "compressor/transfer/transfer_scene.h"
#include "core/sphere/fibonacci.h"
#include "core/trace/embree_device.h"
#include "core/util/error.h"
#include "core/util/progress.h"

namespace brt {
namespace {

struct Child {
  std::string output;
  double seconds = 0, peak_gb = 0;
  int status = -1;
};

// Runs `command` through the shell, capturing stdout; peak memory from the child's rusage.
Child run_child(const std::string& command) {
  Child c;
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) return c;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(pipe_fds[1], 1);
    close(pipe_fds[0]);
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(pipe_fds[1]);
  char buffer[4096];
  for (ssize_t n; (n = read(pipe_fds[0], buffer, sizeof buffer)) > 0;) c.output.append(buffer, std::size_t(n));
  close(pipe_fds[0]);
  rusage usage{};
  wait4(pid, &c.status, 0, &usage);
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  c.peak_gb = double(usage.ru_maxrss) / (1 << 20);
  return c;
}

double number_after(const std::string& text, const std::string& pattern) {
  std::smatch m;
  return std::regex_search(text, m, std::regex(pattern)) ? std::stod(m[1]) : -1;
}

// Float multiply-adds per second of independent 256 x 256 x 256 products on every thread
// (as the stages run theirs: one per thread, Eigen's own kernel); the best of 5 trials, so
// that a busy moment of the machine does not lower the floors. A trial is some 0.3 s: with
// 30 ms ones (24 products) the same build's rate ranged from 33 to 59 G a run; with 0.3 s
// ones it was 154 and 158 G in two runs and 64 G in a third minutes later (the machine's
// neighbours), so run() measures it before and after the transfer and takes the better.
double gemm_rate() {
  constexpr int kSize = 256, kPerThread = 240, kTrials = 5;
  const int threads = omp_get_max_threads();
  double best = 0, checksum = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto start = std::chrono::steady_clock::now();
#pragma omp parallel reduction(+ : checksum)
    {
      const Eigen::MatrixXf a = Eigen::MatrixXf::Random(kSize, kSize), b = Eigen::MatrixXf::Random(kSize, kSize);
      Eigen::MatrixXf c = Eigen::MatrixXf::Zero(kSize, kSize);
      for (int i = 0; i < kPerThread; ++i) c.noalias() += a * b;
      checksum += c(0, 0);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::max(best, double(threads) * kPerThread * kSize * double(kSize) * kSize / seconds);
  }
  if (!(checksum == checksum)) std::printf("    warning: the GEMM's result is not finite\n");
  return best;
}

// One stage: its time beside the floor of the work it reports.
// `stage`: its name in the work line; `label`: what precedes its seconds.
void print_floor(const std::string& output, const std::string& name, const std::string& stage, const std::string& label,
                 double ray_rate, double gemm) {
  const double rays = number_after(output, stage + R"( (\d+) rays)"),
               macs = number_after(output, stage + R"( \d+ rays (\d+) multiply-adds)"),
               seconds = number_after(output, label + R"( ([0-9.]+) s)");
  const double floor = rays / ray_rate + macs / gemm;
  std::printf("  %-12s %7.2f s  floor %7.2f s (%.3g rays, %.3g multiply-adds)  ratio %.2f\n", name.c_str(), seconds,
              floor, rays, macs, seconds / floor);
}

// Plain Embree over the scene's macro meshes: every vertex's lattice directions above its
// tangent plane (the direct stage's rays), occlusion only.
double raw_rays_per_second(const Scene& scene, std::uint64_t& rays) {
  const TransferScene ts(scene);  // for the vertex frames the direct stage uses
  EmbreeDevice device;
  EmbreeScene plain(device);
  for (const SceneObject& o : scene.objects) plain.add_triangles(o.mesh, nullptr);
  plain.commit("baseline");
  const std::vector<Vec3> dirs = fibonacci_sphere(8192);
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t count = 0, blocked = 0;
  for (const TransferObject& t : ts.objects()) {
    const auto n = static_cast<std::int64_t>(t.object->mesh.vertex_count());
#pragma omp parallel for schedule(dynamic, 16) reduction(+ : count, blocked)
    for (std::int64_t v = 0; v < n; ++v) {
      const TransferObject::VertexFrame f = t.vertex_frame(std::size_t(v), ts.scale());
      for (const Vec3& d : dirs) {
        if (!(dot(d, f.normal) > 0)) continue;
        RTCRayHit rh = make_ray(f.origin, d, 1e30);
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        rtcOccluded1(plain.get(), &context, &rh.ray);
        ++count;
        blocked += rh.ray.tfar < 0;
      }
    }
  }
  rays = count;
  if (blocked == 0) std::printf("    warning: no baseline ray was blocked\n");
  return double(count) / std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void run(const std::string& path) {
  const Scene scene = load_scene(path);
  std::size_t vertices = 0;
  for (const SceneObject& o : scene.objects) vertices += o.mesh.vertex_count();
  std::uint64_t raw_rays = 0;
  const double raw = raw_rays_per_second(scene, raw_rays), gemm_before = gemm_rate();
  const std::string output = (std::filesystem::temp_directory_path() / "brt_transfer_bench.brt").string();
  std::filesystem::remove_all(output + ".checkpoint");
  const Child c = run_child(std::string(BRT_COMPRESS) + " transfer " + path + " -o " + output + " 2>/dev/null");
  if (c.status != 0) {
    std::printf("%s: brt-compress transfer failed (status %d)\n%s", path.c_str(), c.status, c.output.c_str());
    return;
  }
  const double gemm_after = gemm_rate(), gemm = std::max(gemm_before, gemm_after);
  const std::string& o = c.output;
  const double direct_rays = number_after(o, R"((\d+) direct and)"),
               bounce_rays = number_after(o, R"((\d+) bounce rays)");
  const double direct = number_after(o, R"(direct ([0-9.]+) s,)"), bounces = number_after(o, R"(bounces ([0-9.]+) s)");
  const double compression = number_after(o, R"(compressed in ([0-9.]+) s)");
  double raw_bytes = 0, compressed_bytes = 0;
  const std::regex object(R"(object '[^']*': .* (\d+) -> (\d+) bytes)");
  for (auto it = std::sregex_iterator(o.begin(), o.end(), object); it != std::sregex_iterator(); ++it) {
    raw_bytes += std::stod((*it)[1]);
    compressed_bytes += std::stod((*it)[2]);
  }
  std::printf("%s: %zu vertices\n%s", path.c_str(), vertices, o.c_str());
  const double sample = number_after(o, R"(lobe sample ([0-9.]+) s)"), basis = number_after(o, R"(lobe bases ([0-9.]+) s)");
  std::printf(
      "  | lobe sample %.1f s | lobe bases %.1f s | direct %.1f s | bounces %.1f s | compression %.1f s | total %.1f s | "
      "peak %.2f GB |\n",
      sample, basis, direct, bounces, compression, c.seconds, c.peak_gb);
  std::printf("  floors at plain Embree's %.2f Mrays/s and float GEMM's %.1f G multiply-adds/s (%.1f before the run, "
              "%.1f after):\n",
              raw * 1e-6, gemm * 1e-9, gemm_before * 1e-9, gemm_after * 1e-9);
  print_floor(o, "lobe sample", "sample", "lobe sample", raw, gemm);
  print_floor(o, "lobe bases", "bases", "lobe bases", raw, gemm);
  print_floor(o, "direct", "direct", "direct", raw, gemm);
  print_floor(o, "bounces", "bounces", "bounces", raw, gemm);
  print_floor(o, "compression", "compression:", "compressed in", raw, gemm);
  std::printf("  bounce stages %.2f Mrays/s\n", bounce_rays / bounces * 1e-6);
  const double sample_rays = number_after(o, R"(sample (\d+) rays)"), stage_rays = number_after(o, R"(direct (\d+) rays)");
  std::printf("  direct stage %.2f Mrays/s, with the lobe sample %.2f Mrays/s, against plain Embree %.2f Mrays/s "
              "(%llu rays): ratios %.3f and %.3f\n",
              stage_rays / direct * 1e-6, direct_rays / (direct + sample) * 1e-6, raw * 1e-6,
              static_cast<unsigned long long>(raw_rays), stage_rays / direct / raw, direct_rays / (direct + sample) / raw);
  if (sample_rays + stage_rays != direct_rays) std::printf("    (a resumed run: the stages' rays are this run's only)\n");
  std::printf("  raw transfer %.2f GB, compressed %.1f MB (%.0f:1)\n", raw_bytes / (1 << 30),
              compressed_bytes / (1 << 20), raw_bytes / compressed_bytes);
  std::filesystem::remove(output);
}

// The scene's transfer on each of `counts` processes (one machine: its cores shared out).
void run_processes(const std::string& path, const std::vector<int>& counts) {
#ifdef BRT_COMPRESS_MPI
  const int cores = omp_get_max_threads();
  const std::string output = (std::filesystem::temp_directory_path() / "brt_transfer_bench_mpi.brt").string();
  std::printf("%s\n  | processes | threads each | lobe sample | lobe bases | direct | bounces | compression | total | "
              "exchanged: sample, bases, direct, bounces, compression (MB) |\n  |---|---|---|---|---|---|---|---|---|\n",
              path.c_str());
  for (const int n : counts) {
    std::filesystem::remove_all(output + ".checkpoint");
    const int threads = std::max(1, cores / n);
    const Child c = run_child(fmt::format("mpirun --allow-run-as-root --oversubscribe -np {} {} --threads {} transfer {} -o {} "
                                          "2>/dev/null",
                                          n, BRT_COMPRESS_MPI, threads, path, output));
    if (c.status != 0) {
      std::printf("%d processes: brt-compress-mpi transfer failed (status %d)\n%s", n, c.status, c.output.c_str());
      continue;
    }
    const std::string& o = c.output;
    const auto mb = [&](const char* stage) {
      return n == 1 ? 0.0 : number_after(o, std::string(stage) + R"( ([0-9.]+) MB)");
    };
    std::printf("  | %d | %d | %.1f s | %.1f s | %.1f s | %.1f s | %.1f s | %.1f s | %.1f, %.1f, %.1f, %.1f, %.1f |\n", n,
                threads,
                number_after(o, R"(lobe sample ([0-9.]+) s)"), number_after(o, R"(lobe bases ([0-9.]+) s)"),
                number_after(o, R"(direct ([0-9.]+) s,)"), number_after(o, R"(bounces ([0-9.]+) s)"),
                number_after(o, R"(compressed in ([0-9.]+) s)"), c.seconds, mb("exchanged: sample"), mb("bases"),
                mb("direct"), mb(", bounces"), mb("the compression exchanged"));
    std::filesystem::remove(output);
  }
#else
  (void)path;
  (void)counts;
  throw Error("--processes: this build has no brt-compress-mpi (Open MPI was not found when it was configured)");
#endif
}

}  // namespace
}  // namespace brt

int main(int argc, char** argv) {
  brt::Progress::set_enabled(false);
  std::vector<std::string> scenes(argv + 1, argv + argc);
  std::vector<int> processes;
  if (scenes.size() >= 2 && scenes[0] == "--processes") {
    for (std::size_t at = 0; at < scenes[1].size();) {
      const std::size_t comma = std::min(scenes[1].find(',', at), scenes[1].size());
      processes.push_back(std::stoi(scenes[1].substr(at, comma - at)));
      at = comma + 1;
    }
    scenes.erase(scenes.begin(), scenes.begin() + 2);
    if (scenes.empty()) scenes.push_back(std::string(BRT_SOURCE_DIR) + "/scenes/bunny_sponge.json");
  }
  if (scenes.empty())
    for (const char* s : {"bunny_sponge_small", "bunny_sponge"})
      scenes.push_back(std::string(BRT_SOURCE_DIR) + "/scenes/" + s + ".json");
  std::printf("threads: %d\n", omp_get_max_threads());
  try {
    for (const std::string& s : scenes) processes.empty() ? brt::run(s) : brt::run_processes(s, processes);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "brt_transfer_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
