#pragma once
// brt-view's frames, rendered by brt-render's own host and plugin (no second renderer):
// the scene is loaded once per combination of the view's switches (BRT with or without
// the VOTF and visibility anti-aliasing, bi-scale path tracing with or without the VOTF),
// each kept once built, so a toggle costs its first build only. A frame is what
// brt-render writes for the same camera, environment turn and samples, bit for bit:
//   BRT: one sample per pixel, seed 0 (brt-render --spp 1);
//   path: 1, 2, 4, ... samples while the view rests, each a whole render of that many
//         (brt-render --mode path --spp N), up to max_spp.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/image/image.h"
#include "core/scene/scene_description.h"
#include "renderer/bi_scale/brt_mode.h"
#include "renderer/render/frame_parts.h"
#include "viewer/view_state.h"

namespace brt {

struct ViewerInputs {
  std::string scene;
  BrtModeAssets brt;  // transfer and lighting (default: the scene's "brt" key), sharp lights
  std::vector<std::string> plugin_path;
  int max_spp = 256;  // bi-scale path tracing stops accumulating here
};

struct ViewFrame {
  const Image* image = nullptr;
  int spp = 0;
  double render_seconds = 0;   // the camera rays, VOTF and shading of the frame
  double relight_seconds = 0;  // the plugins' begin_frame (an environment turn relights)
  double build_seconds = 0;    // loading the scene for a first use of its switches
};

class FrameSource {
 public:
  explicit FrameSource(ViewerInputs inputs);  // throws brt::Error naming a bad input
  ~FrameSource();

  const Camera& scene_camera() const { return description_.camera; }
  // Whether `state` has a frame to render: always in BRT mode (frames are timed
  // continuously), in path mode until max_spp samples of the same view.
  bool has_more(const ViewState& state) const;
  ViewFrame render(const ViewState& state);
  // The last frame as brt-render writes it: NAME.exr (with object_id and Z), NAME.png at
  // `exposure`, NAME.json (the camera, the turn, the switches and the brt-render command
  // that renders the same image); all three or none.
  void save(const std::string& name, double exposure) const;
  // The last frame's camera rays timed as its parts (renderer/render/frame_parts.h; the
  // scene's opaque twin is built on first use). Only for a BRT frame.
  FrameParts measure_parts();

 private:
  struct Variant;
  Variant& variant(const ViewState& state);
  const Scene& built();  // the scene as loaded, before any variant's switches

  ViewerInputs inputs_;
  SceneDescription description_;
  std::map<int, std::unique_ptr<Variant>> variants_;
  std::unique_ptr<Variant> opaque_;
  std::unique_ptr<Scene> built_;
  ViewState shown_;    // the last frame's view
  int shown_spp_ = 0;  // and its samples (0: none yet)
  std::unique_ptr<Image> image_;
  Variant* shown_variant_ = nullptr;
};

}  // namespace brt
