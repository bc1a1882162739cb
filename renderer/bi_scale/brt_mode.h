#pragma once
// --mode brt: every bi_scale material of the scene, and every plain non-emitting Lambert
// material on mesh objects (the transfer's flat rank-1 objects), becomes a material of
// the brt_shading plugin (plugin/brt_shading/shading_instance.h), which renders it from a
// precomputed transfer and an SRBF lighting asset: a frame is camera rays and per-vertex
// products. The host path traces anything else as before (emitters, other materials;
// paths end at the plugin's surfaces, which do their own lighting).
#include <string>

#include "core/scene/scene.h"

namespace brt {

struct BrtModeAssets {
  std::string transfer, lighting;  // paths as given (made absolute here)
  std::string indirect_transfer;   // with sharp lights: the transfer of the bounces only (optional)
  double pixel_angle = 0;          // radians a camera pixel spans (shading footprints); 0: none
  bool visibility_aa = false;      // visibility anti-aliasing (needs pixel_angle)
  bool votf = true;                // false: baseline without the VOTF (no holes, no silhouettes)
  int sharp_lights = 0;            // the most sharp lights shaded with traced visibility (0: all through the transfer)
};

// The footprint angle of one camera sample: the angle a pixel spans at the image centre
// (the camera's fov is vertical) at 1 sample per pixel, shrinking as 1 / sqrt(spp) so that
// many jittered samples converge to the supersampled coverage and texture instead of
// blurred ones.
double sample_pixel_angle(const Camera& camera, int spp);

// The lighting asset is turned as the scene's environment is (environment.rotation).
// Returns the number of materials handed to the plugin; throws brt::Error naming the scene
// file when there is none.
int use_brt_plugin(Scene& scene, const BrtModeAssets& assets);

// --mode path (bi-scale path tracing): every bi_scale material becomes a brt_shading
// surface model (ABI 1.2) that the host path traces with its BTF and VOTF; everything else
// stays the host's. Returns the number of materials handed over; throws when there is none.
// votf false: the baseline without the VOTF (every hit kept).
int use_path_plugin(Scene& scene, bool votf = true);

}  // namespace brt
