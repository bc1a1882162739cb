// brt-render: the host renderer. Path traces a JSON scene (the ground truth), hosting
// shading plugins for plugin materials, and compares with a reference image.
#include <omp.h>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "core/image/image_io.h"
#include "core/image/metrics.h"
#include "core/math/rotation.h"
#include "core/scene/scene_description.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/finite_options.h"
#include "core/util/huge_page_malloc.h"
#include "core/util/interrupt.h"
#include "core/util/memory_budget.h"
#include "core/util/program.h"
#include "core/util/progress.h"
#include "renderer/bi_scale/brt_mode.h"
#include "renderer/bi_scale/ground_truth.h"
#include "renderer/compare/reference_errors.h"
#include "renderer/plugin_host/plugin_host.h"
#include "renderer/render/animation.h"
#include "renderer/render/pixel_ids.h"
#include "renderer/render/render_loop.h"

namespace {

namespace fs = std::filesystem;

struct Options {
  std::string command_line;
  std::string scene, output, variance, env_sampling = "importance", exposure = "auto", mode;
  std::vector<std::string> references;  // one ground truth, or two at different seeds
  std::string versus;                   // another render of the scene, to measure the distance to
  std::vector<std::string> plugin_path;
  brt::BrtModeAssets brt;
  double rotate_y = 0, orbit = 0, light_orbit = 0;
  std::vector<double> eye, look_at;  // the scene camera's, replaced (brt-view's saved frames give them)
  int frames = 1;
  int spp = 16, threads = 0;
  double time_limit = 0, memory_limit = 0;
  std::uint64_t seed = 0;
  bool quiet = false, visibility_aa = false, no_votf = false;
};

std::string with_suffix(const std::string& exr, const std::string& suffix_and_extension) {
  fs::path p(exr);
  return (p.parent_path() / (p.stem().string() + suffix_and_extension)).string();
}

struct Frames {
  brt::RenderResult last;                      // the outputs' frame
  std::vector<double> seconds, frame_seconds;  // per frame: all of it, and the plugins' begin_frame
  double fps = 0;
};

Frames render_frames(const Options& o, const brt::Scene& scene, const brt::RenderScene& geometry,
                     brt::EnvironmentLight& environment, const brt::PathContext& context) {
  Frames out;
  const double base = environment.rotation_degrees();
  double total = 0;
  brt::FrameRenderer renderer;
  renderer.prepare(scene.camera, o.spp);
  for (int k = 0; k < o.frames; ++k) {
    const double t = double(k) / o.frames;
    const auto start = std::chrono::steady_clock::now();
    environment.set_rotation(base + o.light_orbit * t);
    geometry.begin_frame(brt::frame_at(k, environment.rotation_degrees()));
    const double begin = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    renderer.render(context, brt::orbited(scene.camera, o.orbit * t), {o.spp, o.time_limit, o.seed});
    out.seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    out.frame_seconds.push_back(begin);
    total += out.seconds.back();
    if (k + 1 == o.frames) out.last = renderer.take_result();
  }
  out.fps = total > 0 ? o.frames / total : 0;
  if (o.frames > 1)
    fmt::print("{} frames, {:.2f} fps ({:.1f} ms a frame, of which {:.1f} ms in the plugins' begin_frame)\n", o.frames,
               out.fps, 1e3 * total / o.frames,
               1e3 * std::accumulate(out.frame_seconds.begin(), out.frame_seconds.end(), 0.0) / o.frames);
  return out;
}

// A number of the error JSON as printed ("inf" and "nan" come as strings).
std::string number_text(const nlohmann::json& v, const char* format = "{:.6g}") {
  return v.is_number() ? fmt::format(fmt::runtime(format), v.get<double>()) : v.get<std::string>();
}

void print_errors(const std::vector<std::string>& references, const nlohmann::json& error,
                  const std::string& error_path) {
  fmt::print("against {}: RMSE {}, PSNR {} dB, relative error {} (error image {})\n", references.front(),
             number_text(error["rmse"]), number_text(error["psnr"], "{:.2f}"), number_text(error["relative"]),
             error_path);
  if (error.contains("noise_free"))
    fmt::print("against {} and {}: noise-free relative error {} (each reference's own noise {})\n", references[0],
               references[1], number_text(error["noise_free"]["relative"]),
               number_text(error["noise_free"]["reference_noise"]));
  if (!error.contains("regions")) return;
  for (const auto& [name, r] : error["regions"].items())
    fmt::print("  {:<12} {:>8} pixels: relative {:<10} mean ratio {:<10}{}\n", name, r["pixels"].get<std::size_t>(),
               number_text(r["relative"], "{:.4g}"), number_text(r["mean_ratio"], "{:.4f}"),
               r.contains("noise_free") ? " noise-free " + number_text(r["noise_free"]["relative"], "{:.4g}") : "");
}

void print_versus(const nlohmann::json& versus) {
  auto units = [](const nlohmann::json& d) {
    return d.contains("in_reference_noise") ? " (" + number_text(d["in_reference_noise"], "{:.2f}") + "x the references' noise)"
                                            : std::string();
  };
  fmt::print("versus {}: relative distance {}{}\n", versus["file"].get<std::string>(),
             number_text(versus["relative"], "{:.4g}"), units(versus));
  if (!versus.contains("regions")) return;
  for (const auto& [name, d] : versus["regions"].items())
    fmt::print("  {:<12} relative distance {}{}\n", name, number_text(d["relative"], "{:.4g}"), units(d));
}

// Scenes with bi_scale materials render with their precomputed transfer unless told otherwise.
std::string default_mode(const std::vector<brt::Material>& materials) {
  for (const brt::Material& m : materials)
    if (m.kind == brt::Material::Kind::bi_scale) return "brt";
  return "ground-truth";
}

int run(const Options& o) {
  const auto start = std::chrono::steady_clock::now();
  brt::check_output_extension(o.output, ".exr", "--output");
  if (!o.variance.empty()) brt::check_image_format(o.variance);
  brt::check_output_paths({o.scene}, {o.output});
  const std::string preview = with_suffix(o.output, ".png"), stats_path = with_suffix(o.output, ".json"),
                    error_path = with_suffix(o.output, "_error.exr");
  // Described first: the outputs are checked against every file the scene reads before any
  // mesh, tile or map is read.
  const brt::SceneDescription description = brt::describe_scene(o.scene);
  const std::string mode = o.mode.empty() ? default_mode(description.materials) : o.mode;
  brt::BrtModeAssets assets = o.brt;
  if (assets.transfer.empty()) assets.transfer = description.brt_transfer;
  if (assets.lighting.empty()) assets.lighting = description.brt_lighting;
  std::vector<std::string> inputs = brt::input_paths(description.inputs), outputs = {o.output, preview, stats_path};
  if (mode == "brt") {
    if (assets.transfer.empty() || assets.lighting.empty())
      throw brt::Error(fmt::format(
          "{}--mode brt needs a transfer (brt-compress transfer) and a lighting asset (brt-compress light): give "
          "--transfer and --lighting, or the scene's \"brt\" key{}",
          o.mode.empty() ? o.scene + " has bi_scale materials, which render in --mode brt by default; " : "",
          o.mode.empty() ? ", or --mode ground-truth or path" : ""));
    inputs.push_back(assets.transfer), inputs.push_back(assets.lighting);
    if (!assets.indirect_transfer.empty()) inputs.push_back(assets.indirect_transfer);
  } else if (o.visibility_aa) {
    throw brt::Error("--visibility-aa is for --mode brt (the other modes anti-alias by their samples)");
  }
  if (o.no_votf && mode == "ground-truth")
    throw brt::Error("--no-votf is for --mode path and brt (the ground truth's holes are real geometry)");
  for (const std::string& r : o.references) inputs.push_back(r);
  if (!o.versus.empty()) {
    if (o.references.empty()) throw brt::Error("--versus " + o.versus + ": needs --reference (the scale of the distance)");
    inputs.push_back(o.versus);
  }
  if (!o.references.empty()) outputs.push_back(error_path);
  if (!o.variance.empty()) outputs.push_back(o.variance);
  brt::check_output_paths(inputs, outputs);
  // The frame: its mean and variance, the running statistics of a pixel's samples, the
  // preview, error image and the writers' copies, about 100 bytes a pixel.
  const brt::Camera& camera = description.camera;
  const double pixels = double(camera.width) * camera.height;
  brt::check_memory(pixels * (60 + (o.spp > 1 ? 48 : 0)),
                    fmt::format("{}: the frame of {}x{} pixels", o.scene, camera.width, camera.height));
  brt::Scene scene = brt::build_scene(description);
  if (!o.eye.empty()) scene.camera.eye = {o.eye[0], o.eye[1], o.eye[2]};
  if (!o.look_at.empty()) scene.camera.look_at = {o.look_at[0], o.look_at[1], o.look_at[2]};
  if (!(brt::length(scene.camera.eye - scene.camera.look_at) > 0))
    throw brt::Error("--eye and --look-at: the camera's eye is its look_at point (no view direction)");
  const brt::ReferenceImages references =
      brt::read_references(o.references, description.camera.width, description.camera.height);
  const brt::Image versus =
      o.versus.empty() ? brt::Image{} : brt::read_versus(o.versus, description.camera.width, description.camera.height);

  nlohmann::json bi_scale = nlohmann::json::array();
  scene.environment.rotation_degrees += o.rotate_y;
  if (mode == "brt") {
    assets.votf = !o.no_votf;
    assets.pixel_angle = brt::sample_pixel_angle(scene.camera, o.spp);
    assets.visibility_aa = o.visibility_aa;
    brt::use_brt_plugin(scene, assets);
  }
  if (mode == "path") brt::use_path_plugin(scene, !o.no_votf);
  for (const brt::GroundTruthObject& g : brt::expand_ground_truth(scene)) {
    fmt::print(
        "ground truth: object '{}': {} macro triangles x tile of {} triangles ({:.1f} tiles across) -> {} "
        "triangles in {:.2f} s\n",
        g.name, g.macro_triangles, g.tile_triangles, g.tiles_across, g.triangles, g.seconds);
    bi_scale.push_back({{"object", g.name},
                        {"macro_triangles", g.macro_triangles},
                        {"tile_triangles", g.tile_triangles},
                        {"tiles_across", g.tiles_across},
                        {"triangles", g.triangles},
                        {"build_seconds", g.seconds}});
  }
  const brt::RenderScene geometry(scene, o.plugin_path.empty() ? brt::default_plugin_path() : o.plugin_path);
  brt::EnvironmentLight environment(scene.environment, o.env_sampling == "importance");
  const brt::LightSet lights(scene, environment);
  const brt::PathContext context{geometry, lights, environment, scene.integrator};
  fmt::print("rendering {}: {}x{}, {}{} spp, {} frame(s), {} mode, {} threads\n", o.output, scene.camera.width,
             scene.camera.height, o.time_limit > 0 ? "up to " : "", o.spp, o.frames, mode, omp_get_max_threads());
  std::fflush(stdout);  // what is being done, before the render
  const Frames frames = render_frames(o, scene, geometry, environment, context);
  const brt::RenderResult& result = frames.last;

  // The image, its preview, sidecar, error image and variance appear together or not at all.
  brt::OutputGroup files;
  brt::write_image_with_ids(result.mean, geometry, scene, scene.camera, files.add(o.output));
  const double exposure = o.exposure == "auto" ? brt::auto_exposure(result.mean) : std::stod(o.exposure);
  brt::write_preview(result.mean, files.add(preview), exposure);
  if (!o.variance.empty()) brt::write_image(result.variance, files.add(o.variance));
  const double rays_per_second = result.seconds > 0 ? static_cast<double>(result.rays) / result.seconds : 0;
  nlohmann::json stats = {{"tool_version", std::string("brt-render ") + BRT_VERSION},
                          {"command_line", o.command_line},
                          {"scene", o.scene},
                          {"output", o.output},
                          {"resolution", {scene.camera.width, scene.camera.height}},
                          {"camera",
                           {{"eye", {scene.camera.eye.x, scene.camera.eye.y, scene.camera.eye.z}},
                            {"look_at", {scene.camera.look_at.x, scene.camera.look_at.y, scene.camera.look_at.z}}}},
                          {"rotate_y", o.rotate_y},
                          {"samples_per_pixel", result.spp},
                          {"seed", o.seed},
                          {"mode", mode},
                          {"transfer", mode == "brt" ? assets.transfer : ""},
                          {"lighting", mode == "brt" ? assets.lighting : ""},
                          {"visibility_aa", o.visibility_aa},
                          {"votf", !o.no_votf},
                          {"bi_scale_objects", bi_scale},
                          {"max_depth", scene.integrator.max_depth},
                          {"rr_depth", scene.integrator.rr_depth},
                          {"sampling",
                           {{"environment", o.env_sampling},
                            {"lights", "next-event estimation, one light chosen uniformly"},
                            {"mis", "power heuristic"},
                            {"time_limit_seconds", o.time_limit}}},
                          {"threads", omp_get_max_threads()},
                          {"render_seconds", result.seconds},
                          {"frames",
                           {{"count", o.frames},
                            {"orbit_degrees", o.orbit},
                            {"light_orbit_degrees", o.light_orbit},
                            {"seconds", frames.seconds},
                            {"begin_frame_seconds", frames.frame_seconds},
                            {"fps", frames.fps}}},
                          {"rays", result.rays},
                          {"rays_per_second", rays_per_second},
                          {"invalid_samples", result.invalid_samples},
                          {"preview", preview},
                          {"preview_exposure", exposure}};
  fmt::print("{}: {}x{} at {} spp in {:.2f} s, {} rays ({:.2f} Mrays/s)\n", o.output, scene.camera.width,
             scene.camera.height, result.spp, result.seconds, result.rays, rays_per_second * 1e-6);
  if (result.invalid_samples > 0)
    fmt::print(stderr, "brt-render: warning: {} non-finite samples were dropped\n", result.invalid_samples);
  if (!o.references.empty()) {
    const brt::Image& reference = references.images.front();
    brt::write_image(brt::error_image(result.mean, reference), files.add(error_path));
    stats["reference"] = o.references.front();
    if (o.references.size() == 2) stats["second_reference"] = o.references[1];
    const std::vector<brt::ImageRegion> regions = brt::reference_regions(references);
    stats["error"] = brt::reference_errors(result.mean, references, regions);
    stats["error_image"] = error_path;
    print_errors(o.references, stats["error"], error_path);
    if (!o.versus.empty()) {
      stats["versus"] = brt::versus_render(result.mean, o.versus, versus, references, regions);
      print_versus(stats["versus"]);
    }
  }
  stats["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string text = stats.dump(2) + "\n";
  brt::write_file_atomically(files.add(stats_path), std::vector<std::uint8_t>(text.begin(), text.end()));
  files.commit();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  brt::restart_with_huge_page_malloc("/proc/self/exe", argv);  // before any allocation
  CLI::App app{
      "brt-render: path trace a brt scene (JSON) into a float EXR, a PNG preview and a JSON stats file;\n"
      "plugin materials are shaded by shading plugins. Writes OUT.exr, OUT.png, OUT.json\n"
      "(and OUT_error.exr with --reference)."};
  Options o;
  for (int i = 0; i < argc; ++i) o.command_line += (i ? " " : "") + std::string(argv[i]);
  app.add_option("scene", o.scene, "scene file (JSON, see schemas/scene.schema.json)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("-o,--output", o.output,
                 "output image OUT.exr; OUT.png (preview) and OUT.json (what was rendered, errors, timings) "
                 "are written beside it")
      ->required();
  app.add_option("--mode", o.mode,
                 "how bi_scale materials are rendered: ground-truth = their tiles' real geometry in the shell; "
                 "path = path traced with their BTF and VOTF (bi-scale path tracing); brt = the brt_shading "
                 "plugin from a precomputed transfer (default: brt for scenes with bi_scale materials, else "
                 "ground-truth)")
      ->check(CLI::IsMember({"ground-truth", "path", "brt"}));
  app.add_option("--transfer", o.brt.transfer,
                 "--mode brt: the scene's transfer asset (brt-compress transfer; default: the scene's \"brt\" key)")
      ->check(CLI::ExistingFile);
  app.add_option("--lighting", o.brt.lighting,
                 "--mode brt: the environment's SRBF lighting asset (brt-compress light; default: the scene's \"brt\" "
                 "key)")
      ->check(CLI::ExistingFile);
  app.add_flag("--visibility-aa", o.visibility_aa,
               "--mode brt: visibility anti-aliasing: camera rays blend the covered fraction of their pixel's "
               "footprint (from the VOTF's signed distance) with what lies behind, instead of a 0/1 test");
  app.add_option("--sharp-lights", o.brt.sharp_lights,
                 "--mode brt: the most sharp lights (lobes of the lighting far narrower than the transfer's, such as "
                 "a sun) shaded as delta lights with shadow rays traced per hit, their bounce light only with "
                 "--indirect-transfer; 0 (default): all light through the transfer")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  app.add_option("--indirect-transfer", o.brt.indirect_transfer,
                 "--mode brt with --sharp-lights: the scene's transfer of its bounces only (brt-compress transfer "
                 "--indirect, the same bounces and SRBF set), which adds the sharp lights' bounce light")
      ->check(CLI::ExistingFile);
  app.add_flag("--no-votf", o.no_votf,
               "--mode path or brt: baseline without the VOTF: bi-scale surfaces keep every hit (no holes, no "
               "silhouettes)");
  app.add_option("--rotate-y", o.rotate_y,
                 "degrees the environment (and in brt mode its lighting asset) is turned about +y, on top of the "
                 "scene's rotation: relighting without a new precompute")
      ->capture_default_str();
  app.add_option("--eye", o.eye, "X Y Z: the camera's eye instead of the scene's (its look_at, up and fov stay)")
      ->expected(3);
  app.add_option("--look-at", o.look_at, "X Y Z: the point the camera looks at instead of the scene's")->expected(3);
  app.add_option("--frames", o.frames,
                 "render N frames (timed, frames per second printed); the outputs are the last frame's")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--orbit", o.orbit, "degrees the camera turns about look_at over the frames (frame k: k/N of it)")
      ->capture_default_str();
  app.add_option("--light-orbit", o.light_orbit,
                 "degrees the environment turns about +y over the frames (relighting; frame k: k/N of it)")
      ->capture_default_str();
  app.add_option("--spp", o.spp, "samples per pixel (the most, with --time-limit)")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  app.add_option("--time-limit", o.time_limit, "seconds; stops before a sample pass that would overrun it")
      ->check(brt::kPositive);
  app.add_option("--threads", o.threads, "render threads (default: all cores); the image does not depend on it")
      ->check(CLI::Range(1, 1024));
  app.add_option("--memory-limit", o.memory_limit,
                 "GB of memory the render may use, checked before large allocations (default: what this machine has "
                 "available)")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", o.seed, "seed of the random streams")->check(brt::kWholeNumber)->capture_default_str();
  app.add_option("--reference", o.references,
                 "reference image: print RMSE, PSNR and relative error, write OUT_error.exr; given twice (two "
                 "ground truths at different seeds), also the error with the references' noise taken out; per "
                 "region when the first is a brt-render image (its object_id channel)")
      ->check(CLI::ExistingFile);
  app.add_option("--versus", o.versus,
                 "another render of the scene (a baseline): with --reference, its distance from this render, relative "
                 "to the references and in units of their noise, over the image and per region (JSON \"versus\")")
      ->check(CLI::ExistingFile);
  app.add_option("--variance", o.variance, "write the per-pixel variance of the mean to this EXR");
  app.add_option("--plugin-path", o.plugin_path,
                 "folder to look for NAME.so plugins in (repeatable; default: next to brt-render, then ../lib/brt)");
  app.add_option("--env-sampling", o.env_sampling, "environment light sampling")
      ->check(CLI::IsMember({"importance", "uniform"}))
      ->capture_default_str();
  app.add_option("--exposure", o.exposure, "PNG preview exposure: 'auto' (log-average to 0.18) or a positive factor")
      ->check([](const std::string& v) -> std::string {
        if (v == "auto") return "";
        try {
          std::size_t used = 0;
          const double x = std::stod(v, &used);
          if (used == v.size() && x > 0 && std::isfinite(x)) return "";
        } catch (const std::exception&) {
        }
        return "expected 'auto' or a positive number, got '" + v + "'";
      })
      ->capture_default_str();
  app.add_flag("-q,--quiet", o.quiet, "no progress line on stderr");
  app.set_version_flag("--version", std::string("brt-render ") + BRT_VERSION);
  brt::refuse_non_finite_numbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  brt::Progress::set_enabled(!o.quiet);
  brt::install_interrupt_cleanup("brt-render");
  if (o.threads > 0) omp_set_num_threads(o.threads);
  brt::set_memory_limit_gb(o.memory_limit);
  return brt::run_program("brt-render", [&] { return run(o); });
}
