#pragma once
// What changes from frame to frame of brt-render --frames: the camera turned about the
// vertical through look_at (--orbit), the environment turned about +y (--light-orbit), the
// latter told to plugins as a brt_frame (ABI 1.1).
#include "brt/shading_plugin.h"
#include "core/scene/scene.h"

namespace brt {

// The camera turned by `degrees` about its up axis through look_at.
Camera orbited(const Camera& camera, double degrees);

// Frame `index` with the environment turned by `environment_degrees` about +y.
brt_frame frame_at(int index, double environment_degrees);

}  // namespace brt
