#pragma once
// What each pixel's centre ray meets first: the object's index in the scene (-1 where the
// ray leaves it) and the distance along the ray. brt-render writes them as the channels
// `object_id` and `Z` of its image, from which errors are given per region
// (core/image/regions.h). Traced as camera rays, so through plugin surfaces' holes.
#include <string>
#include <vector>

#include "core/image/image.h"

#include "renderer/render/render_scene.h"

namespace brt {

struct PixelIds {
  std::vector<float> object, depth;  // per pixel, row-major; depth 0 where none
};
PixelIds pixel_ids(const RenderScene& geometry, const Camera& camera);

// The image with the object each pixel's centre ray meets and its distance as channels
// `object_id` and `Z`, the objects' names in the attribute brt:objects: a later render
// given this one as --reference reports its errors per region.
void write_image_with_ids(const Image& image, const RenderScene& geometry, const Scene& scene, const Camera& camera,
                          const std::string& path);

}  // namespace brt
