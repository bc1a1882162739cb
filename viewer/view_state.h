#pragma once
// What brt-view shows: the camera (orbited, panned and dollied about its look_at point),
// the environment's turn and the rendering switches. Mouse, widgets and --script events
// all change it through these functions, so that a scripted session and a user's hands
// reach the same cameras, which brt-render reproduces from --eye, --look-at and --rotate-y.
#include "core/scene/scene.h"

namespace brt {

enum class ViewMode { brt, path };  // BRT frames, or bi-scale path tracing accumulated while the view rests

struct ViewState {
  Camera camera;
  double turn_degrees = 0;  // the environment's turn about +y on top of the scene's own
  ViewMode mode = ViewMode::brt;
  bool votf = true, visibility_aa = false;
  double exposure = 1;  // the window's display scale (not part of a saved frame's EXR)

  // What a frame's image depends on (the exposure is only how it is shown).
  bool same_image(const ViewState& o) const;
};

// Turns the eye about look_at: `yaw` degrees about the camera's up axis, `pitch` degrees
// about its right axis, the pitch stopped 1 degree short of the poles (where up and the
// view direction would align).
void orbit(Camera& camera, double yaw, double pitch);
// Moves eye and look_at together across the view: dx, dy in fractions of the image height
// at the look_at distance (dx to the right, dy up).
void pan(Camera& camera, double dx, double dy);
// Moves the eye towards look_at: the distance times `factor` (> 0; < 1 is closer).
void dolly(Camera& camera, double factor);

}  // namespace brt
