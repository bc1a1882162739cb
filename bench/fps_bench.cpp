// BRT frames per second (spec Table 9.4's FPS rows) and what they are made of, against
// baselines measured in the same run:
//   - the host alone: camera rays of a plain scene (max_depth 1) through the frame loop
//     against plain Embree packets of the same camera rays (goal: the host adds < 5 ms at 512²);
//   - per scene: a camera orbit in BRT mode with and without visibility anti-aliasing,
//     broken down into plain Embree traversal of the macro meshes, the host's hit records,
//     the VOTF (the occlusion filter), shading and the rest, and the per-frame transfer
//     (relighting, measured on an environment orbit); peak memory;
//   - with a ground-truth image: BRT's error at 1 spp, and the time the explicit-geometry
//     path tracer needs for the same error (spp doubled until it gets there); with two
//     (different seeds), every error is the noise-free one against both
//     (core/image/metrics.h noise_free_error), the references' own noise taken out.
//   brt_fps_bench SCENE.json TRANSFER.brt LIGHTING.brt [GROUND_TRUTH.exr [GROUND_TRUTH_2.exr]] [--frames N]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "core/image/image_io.h"
#include "core/image/metrics.h"
#include "core/util/progress.h"
#include "renderer/bi_scale/brt_mode.h"
#include "renderer/bi_scale/ground_truth.h"
#include "renderer/render/animation.h"
#include "renderer/render/frame_parts.h"
#include "renderer/render/render_loop.h"

namespace brt {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double peak_memory_mib() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024;
  return 0;
}

// Seconds per frame of `frame(k)` over the orbit's frames, after one warm-up frame; the
// median of three orbits, so that a busy moment of the machine does not decide.
template <typename F>
double per_frame(int frames, F frame) {
  frame(0);
  double orbits[3];
  for (double& seconds : orbits) {
    const auto start = Clock::now();
    for (int k = 0; k < frames; ++k) frame(k);
    seconds = seconds_since(start) / frames;
  }
  std::sort(orbits, orbits + 3);
  return orbits[1];
}

struct Rendering {
  Scene scene;
  std::unique_ptr<RenderScene> geometry;
  std::unique_ptr<EnvironmentLight> environment;
  std::unique_ptr<LightSet> lights;
  PathContext context() const { return {*geometry, *lights, *environment, scene.integrator}; }
};

// On the heap: the render scene keeps a reference to the scene.
std::unique_ptr<Rendering> prepare(Scene scene) {
  auto r = std::make_unique<Rendering>();
  r->scene = std::move(scene);
  r->geometry = std::make_unique<RenderScene>(r->scene, std::vector<std::string>{BRT_PLUGIN_DIR});
  r->environment = std::make_unique<EnvironmentLight>(r->scene.environment);
  r->lights = std::make_unique<LightSet>(r->scene, *r->environment);
  return r;
}

void host_alone(int frames) {
  Scene scene = load_scene(BRT_SOURCE_DIR "/scenes/bunny_sky.json");
  scene.camera.width = scene.camera.height = 512;
  scene.integrator.max_depth = 1;
  const auto r = prepare(scene);
  FrameRenderer renderer;
  const PathContext context = r->context();
  const double host = per_frame(frames, [&](int k) {
    renderer.render(context, orbited(r->scene.camera, 360.0 * k / frames), {1, 0, 0});
  });
  const double plain = per_frame(
      frames, [&](int k) { plain_camera_packets(r->geometry->embree_scene(), orbited(r->scene.camera, 360.0 * k / frames)); });
  std::printf(
      "host alone (scenes/bunny_sky.json, 512², 1 spp, max_depth 1): frame %.2f ms, plain Embree packets "
      "%.2f ms: the host adds %.2f ms\n",
      1e3 * host, 1e3 * plain, 1e3 * (host - plain));
}

// Against one reference, or the noise-free error against two.
double relative_error(const Image& image, const std::vector<Image>& references) {
  return references.size() == 2 ? noise_free_error(image, references[0], references[1]).relative
                                : compare_images(image, references[0]).relative;
}

void run(const std::string& path, const BrtModeAssets& assets, const std::vector<std::string>& reference_paths,
         int frames) {
  const Scene loaded = load_scene(path);
  const Camera& cam = loaded.camera;
  std::printf("%s: %dx%d, 1 spp, %d-frame orbit\n", path.c_str(), cam.width, cam.height, frames);
  Scene brt_scene = loaded;
  BrtModeAssets plain_assets = assets;
  plain_assets.pixel_angle = sample_pixel_angle(cam, 1);
  use_brt_plugin(brt_scene, plain_assets);
  const auto brt = prepare(brt_scene);
  BrtModeAssets aa_assets = plain_assets;
  aa_assets.visibility_aa = true;
  Scene aa_scene = loaded;
  use_brt_plugin(aa_scene, aa_assets);
  auto aa = prepare(aa_scene);
  const auto solid = prepare(opaque_twin(loaded));

  auto orbit = [&](int k) { return orbited(cam, 360.0 * k / frames); };
  FrameRenderer renderer;
  const PathContext brt_context = brt->context(), aa_context = aa->context();
  const double plain = per_frame(frames, [&](int k) { plain_camera_packets(solid->geometry->embree_scene(), orbit(k)); });
  const double records = per_frame(frames, [&](int k) { host_camera_packets(*solid->geometry, orbit(k)); });
  const double votf = per_frame(frames, [&](int k) { host_camera_packets(*brt->geometry, orbit(k)); });
  const double frame = per_frame(frames, [&](int k) { renderer.render(brt_context, orbit(k), {1, 0, 0}); });
  const double frame_aa = per_frame(frames, [&](int k) { renderer.render(aa_context, orbit(k), {1, 0, 0}); });
  int turn = 0;  // every call a new rotation (the warm-up's included): each one relights
  const double relight = per_frame(frames, [&](int) {
    ++turn;
    brt->geometry->begin_frame(frame_at(turn, 360.0 * turn / frames));
  });
  std::printf("  BRT: %.1f fps (%.1f ms a frame); with visibility anti-aliasing %.1f fps (%.1f ms)\n", 1 / frame,
              1e3 * frame, 1 / frame_aa, 1e3 * frame_aa);
  std::printf(
      "  a frame: Embree traversal %.1f ms, host hit records %.1f ms, VOTF %.1f ms, shading and the rest "
      "%.1f ms; relighting (environment turned) %.1f ms more\n",
      1e3 * plain, 1e3 * (records - plain), 1e3 * (votf - records), 1e3 * (frame - votf), 1e3 * relight);
  std::printf("  peak memory %.0f MiB (three copies of the scene: BRT, BRT with anti-aliasing, opaque)\n",
              peak_memory_mib());
  if (reference_paths.empty()) return;

  std::vector<Image> reference;
  for (const std::string& r : reference_paths) reference.push_back(read_image(r));
  if (reference.size() == 2)
    std::printf("  the references' own noise: %.4f (errors below are noise-free)\n",
                noise_free_error(reference[0], reference[0], reference[1]).reference_noise);
  brt->geometry->begin_frame(frame_at(0, 0));
  const RenderResult one = render_image(brt_context, cam, {1, 0, 0});
  // At 16 spp a sample's footprint is smaller (as brt-render passes it); the anti-aliased
  // scene's memory goes to it.
  aa.reset();
  BrtModeAssets sixteen_assets = plain_assets;
  sixteen_assets.pixel_angle = sample_pixel_angle(cam, 16);
  Scene sixteen_scene = loaded;
  use_brt_plugin(sixteen_scene, sixteen_assets);
  const auto brt16 = prepare(sixteen_scene);
  brt16->geometry->begin_frame(frame_at(0, 0));
  const RenderResult sixteen = render_image(brt16->context(), cam, {16, 0, 0});
  const double target = relative_error(one.mean, reference);
  std::printf("  against %s: BRT 1 spp %.4f (%.1f ms), 16 spp %.4f (%.1f ms)\n", reference_paths[0].c_str(), target,
              1e3 * one.seconds, relative_error(sixteen.mean, reference), 1e3 * sixteen.seconds);
  Scene truth = loaded;
  expand_ground_truth(truth);
  const auto gt = prepare(truth);
  const PathContext gt_context = gt->context();
  for (int spp = 1; spp <= 4096; spp *= 2) {
    const RenderResult r = render_image(gt_context, cam, {spp, 0, 1});  // seed 1: not the references' samples
    const double error = relative_error(r.mean, reference);
    std::printf("  ground-truth path tracer %4d spp: error %.4f in %.2f s\n", spp, error, r.seconds);
    if (error <= target) {
      // Between spp / 2 and spp: the error falls as 1 / sqrt(spp), the time grows as spp.
      const double scale = std::pow(error / target, 2), equal = r.seconds * scale;
      std::printf(
          "  equal error: path tracer about %.2f s (%.1f spp by 1/sqrt(spp) from the last step), BRT %.1f ms "
          "a frame: BRT %.0fx faster\n",
          equal, spp * scale, 1e3 * frame, equal / frame);
      return;
    }
  }
  std::printf("  the path tracer did not reach BRT's error within 4096 spp\n");
}

}  // namespace
}  // namespace brt

int main(int argc, char** argv) {
  brt::Progress::set_enabled(false);
  std::vector<std::string> args;
  int frames = 36;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc)
      frames = std::max(1, std::atoi(argv[++i]));
    else
      args.push_back(argv[i]);
  }
  if (args.size() < 3 || args.size() > 5) {
    std::fprintf(stderr,
                 "usage: brt_fps_bench SCENE.json TRANSFER.brt LIGHTING.brt [GROUND_TRUTH.exr [GROUND_TRUTH_2.exr]] "
                 "[--frames N]\n");
    return 2;
  }
  std::printf("threads: %d\n", omp_get_max_threads());
  try {
    brt::host_alone(frames);
    brt::BrtModeAssets assets;
    assets.transfer = args[1];
    assets.lighting = args[2];
    brt::run(args[0], assets, std::vector<std::string>(args.begin() + 3, args.end()), frames);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "brt_fps_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
