#include "viewer/frame_source.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>

#include "core/image/image_io.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "renderer/bi_scale/ground_truth.h"
#include "renderer/render/animation.h"
#include "renderer/render/environment_light.h"
#include "renderer/render/light_set.h"
#include "renderer/render/pixel_ids.h"
#include "renderer/render/render_loop.h"
#include "renderer/render/render_scene.h"

namespace brt {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

bool has_bi_scale(const SceneDescription& d) {
  for (const Material& m : d.materials)
    if (m.kind == Material::Kind::bi_scale) return true;
  return false;
}

int variant_key(const ViewState& s) {
  return (s.mode == ViewMode::path ? 4 : 0) + (s.votf ? 2 : 0) + (s.visibility_aa ? 1 : 0);
}

// Exactly as printed, a number brt-render reads back to the same double.
std::string exact(double v) { return fmt::format("{:.17g}", v); }

// The saved command runs from any folder.
std::string absolute(const std::string& path) { return std::filesystem::absolute(path).lexically_normal().string(); }

}  // namespace

// One combination of the switches, as brt-render builds it for its options.
struct FrameSource::Variant {
  Scene scene;
  std::unique_ptr<RenderScene> geometry;
  std::unique_ptr<EnvironmentLight> environment;
  std::unique_ptr<LightSet> lights;
  FrameRenderer renderer;
  const RenderResult* last = nullptr;
  Camera camera;  // the last frame's
  int frames = 0;
};

FrameSource::FrameSource(ViewerInputs inputs)
    : inputs_(std::move(inputs)), description_(describe_scene(inputs_.scene)) {
  if (!has_bi_scale(description_))
    throw Error(inputs_.scene +
                ": brt-view shows scenes with bi_scale materials (BRT and bi-scale path tracing); "
                "render others with brt-render");
  if (inputs_.brt.transfer.empty()) inputs_.brt.transfer = description_.brt_transfer;
  if (inputs_.brt.lighting.empty()) inputs_.brt.lighting = description_.brt_lighting;
  if (inputs_.brt.transfer.empty() || inputs_.brt.lighting.empty())
    throw Error(
        fmt::format("{}: BRT frames need a transfer (brt-compress transfer) and a lighting asset (brt-compress "
                    "light): give --transfer and --lighting, or the scene's \"brt\" key",
                    inputs_.scene));
  // Before a window opens: a scene's "brt" key may name assets not built yet.
  for (const std::string& asset : {inputs_.brt.transfer, inputs_.brt.lighting})
    if (!std::filesystem::is_regular_file(asset))
      throw Error(fmt::format("{}: no such file (the scene's \"brt\" key or --transfer/--lighting names it; "
                              "scripts/build-scenes.sh builds a committed scene's)",
                              asset));
}

FrameSource::~FrameSource() = default;

FrameSource::Variant& FrameSource::variant(const ViewState& state) {
  std::unique_ptr<Variant>& v = variants_[variant_key(state)];
  if (v) return *v;
  v = std::make_unique<Variant>();
  v->scene = built();
  if (state.mode == ViewMode::brt) {
    BrtModeAssets assets = inputs_.brt;
    assets.votf = state.votf;
    assets.visibility_aa = state.visibility_aa;
    assets.pixel_angle = sample_pixel_angle(v->scene.camera, 1);
    use_brt_plugin(v->scene, assets);
  } else {
    use_path_plugin(v->scene, state.votf);
  }
  expand_ground_truth(v->scene);  // (nothing is left to expand: every bi_scale material is the plugin's)
  v->geometry = std::make_unique<RenderScene>(v->scene, inputs_.plugin_path);
  v->environment = std::make_unique<EnvironmentLight>(v->scene.environment, true);
  v->lights = std::make_unique<LightSet>(v->scene, *v->environment);
  return *v;
}

const Scene& FrameSource::built() {
  if (!built_) built_ = std::make_unique<Scene>(build_scene(description_));  // meshes and maps read once
  return *built_;
}

bool FrameSource::has_more(const ViewState& state) const {
  return state.mode == ViewMode::brt || !state.same_image(shown_) || shown_spp_ < inputs_.max_spp;
}

ViewFrame FrameSource::render(const ViewState& state) {
  const auto built = Clock::now();
  const bool first = !variants_.count(variant_key(state));
  Variant& v = variant(state);
  const double build_seconds = first ? seconds_since(built) : 0;
  const bool resting = shown_spp_ > 0 && state.same_image(shown_);
  const int spp = state.mode == ViewMode::brt ? 1 : resting ? std::min(2 * shown_spp_, inputs_.max_spp) : 1;
  ViewFrame frame;
  frame.build_seconds = build_seconds;
  auto start = Clock::now();
  const double degrees = description_.environment.rotation_degrees + state.turn_degrees;
  v.environment->set_rotation(degrees);
  v.geometry->begin_frame(frame_at(v.frames++, degrees));
  frame.relight_seconds = seconds_since(start);
  v.camera = v.scene.camera;
  v.camera.eye = state.camera.eye, v.camera.look_at = state.camera.look_at;
  const PathContext context{*v.geometry, *v.lights, *v.environment, v.scene.integrator};
  start = Clock::now();
  v.last = &v.renderer.render(context, v.camera, {spp, 0, 0});
  frame.render_seconds = seconds_since(start);
  frame.image = &v.last->mean;
  frame.spp = spp;
  shown_ = state, shown_spp_ = spp, shown_variant_ = &v;
  return frame;
}

FrameParts FrameSource::measure_parts() {
  if (!shown_variant_ || shown_.mode != ViewMode::brt) throw Error("the frame's parts are measured on a BRT frame");
  if (!opaque_) {
    opaque_ = std::make_unique<Variant>();
    opaque_->scene = opaque_twin(built());
    opaque_->geometry = std::make_unique<RenderScene>(opaque_->scene, inputs_.plugin_path);
  }
  return time_frame_parts(*opaque_->geometry, *shown_variant_->geometry, shown_variant_->camera);
}

void FrameSource::save(const std::string& name, double exposure) const {
  if (!shown_variant_) throw Error("save " + name + ": no frame has been rendered yet");
  const Variant& v = *shown_variant_;
  const std::string exr = name + ".exr", png = name + ".png", json = name + ".json";
  std::vector<std::string> inputs = input_paths(description_.inputs);
  inputs.push_back(inputs_.brt.transfer), inputs.push_back(inputs_.brt.lighting);
  if (!inputs_.brt.indirect_transfer.empty()) inputs.push_back(inputs_.brt.indirect_transfer);
  check_output_paths(inputs, {exr, png, json});
  const bool brt = shown_.mode == ViewMode::brt;
  const Camera& c = v.camera;
  std::vector<std::string> command = {"brt-render", absolute(inputs_.scene), "--mode", brt ? "brt" : "path"};
  if (brt) {
    command.insert(command.end(),
                   {"--transfer", absolute(inputs_.brt.transfer), "--lighting", absolute(inputs_.brt.lighting)});
    if (!inputs_.brt.indirect_transfer.empty())
      command.insert(command.end(), {"--indirect-transfer", absolute(inputs_.brt.indirect_transfer)});
    if (inputs_.brt.sharp_lights > 0)
      command.insert(command.end(), {"--sharp-lights", std::to_string(inputs_.brt.sharp_lights)});
    if (shown_.visibility_aa) command.push_back("--visibility-aa");
  }
  if (!shown_.votf) command.push_back("--no-votf");
  command.insert(command.end(),
                 {"--spp", std::to_string(shown_spp_), "--eye", exact(c.eye.x), exact(c.eye.y), exact(c.eye.z),
                  "--look-at", exact(c.look_at.x), exact(c.look_at.y), exact(c.look_at.z), "--rotate-y",
                  exact(shown_.turn_degrees), "--exposure", exact(exposure), "-o", absolute(exr)});
  const nlohmann::json facts = {
      {"tool_version", std::string("brt-view ") + BRT_VERSION},
      {"scene", inputs_.scene},
      {"output", exr},
      {"resolution", {c.width, c.height}},
      {"mode", brt ? "brt" : "path"},
      {"transfer", brt ? inputs_.brt.transfer : ""},
      {"lighting", brt ? inputs_.brt.lighting : ""},
      {"votf", shown_.votf},
      {"visibility_aa", brt && shown_.visibility_aa},
      {"samples_per_pixel", shown_spp_},
      {"seed", 0},
      {"camera", {{"eye", {c.eye.x, c.eye.y, c.eye.z}}, {"look_at", {c.look_at.x, c.look_at.y, c.look_at.z}}}},
      {"rotate_y", shown_.turn_degrees},
      {"preview", png},
      {"preview_exposure", exposure},
      {"brt_render_command", command}};
  OutputGroup files;
  write_image_with_ids(v.last->mean, *v.geometry, v.scene, c, files.add(exr));
  write_preview(v.last->mean, files.add(png), exposure);
  const std::string text = facts.dump(2) + "\n";
  write_file_atomically(files.add(json), std::vector<std::uint8_t>(text.begin(), text.end()));
  files.commit();
}

}  // namespace brt
