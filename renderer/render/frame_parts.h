#pragma once
// What a BRT frame is made of, timed by tracing the frame's camera rays (one per pixel
// centre) three ways: as plain Embree packets of the opaque macro meshes (traversal); through
// the host with the hit records of paths that end there, as a BRT frame fills them (the
// host's records); and through the BRT scene, whose plugin surfaces run the occlusion
// filter (the VOTF). A whole frame's time less these is shading and the rest.
// brt_fps_bench and brt-view's overlay both use them.
#include <embree3/rtcore.h>

#include "core/scene/scene.h"
#include "renderer/render/render_scene.h"

namespace brt {

// The scene with its bi-scale materials made plain surfaces: the same macro meshes, no plugins.
Scene opaque_twin(Scene scene);

// One frame of camera rays straight into Embree: coherent packets (kPacketWidth rays over
// packet_pixels' blocks, as the frame loop's), no filter
// functions, no hit records.
void plain_camera_packets(RTCScene scene, const Camera& camera);
// One frame of camera packets through the render scene: hit records, and on plugin
// surfaces the occlusion filter, but no shading (records of paths that end at their hits:
// brt_shading's shade reads none of the optional fields).
void host_camera_packets(const RenderScene& geometry, const Camera& camera);

struct FrameParts {
  double traversal = 0, records = 0, votf = 0;  // seconds, each the median of 3
};
// opaque: the render scene of opaque_twin(the scene as loaded); brt: its BRT scene.
FrameParts time_frame_parts(const RenderScene& opaque, const RenderScene& brt, const Camera& camera);

}  // namespace brt
