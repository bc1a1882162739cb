#pragma once
// What each pixel's centre ray meets first: the object's index in the scene (-1 where the
// ray leaves it) and the distance along the ray. brt-render writes them as the channels
// `object_id` and `Z` of its image, from which errors are given per region
// (core/image/regions.h). Traced as camera rays, so through plugin surfaces' holes.
#include <vector>

#include "renderer/render/render_scene.h"

namespace brt {

struct PixelIds {
  std::vector<float> object, depth;  // per pixel, row-major; depth 0 where none
};
PixelIds pixel_ids(const RenderScene& geometry, const Camera& camera);

}  // namespace brt
