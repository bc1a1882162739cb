#pragma once
// The regions of an image that errors are reported over, from a reference render's object
// id per pixel (brt-render writes it as the channel `object_id`, -1 where the camera ray
// leaves the scene):
//  - "silhouette": the pixels whose 3x3 neighbourhood holds more than one id, where objects
//    meet each other or the background (a one-pixel band on each side of an edge);
//  - one region per object, named as the object, of its pixels outside that band;
//  - "shadow": the pixels of the objects named "ground" outside the band that the reference
//    shows darker than 0.7 times the ground's unshadowed level, taken as the 90th
//    percentile of their luminance.
#include <string>
#include <vector>

#include "core/image/image.h"

namespace brt {

struct ImageRegion {
  std::string name;
  std::vector<bool> mask;  // per pixel
  std::size_t pixels = 0;
};

// `ids`: width x height object ids (index into `names`, -1 for none). Regions without a
// pixel are left out.
std::vector<ImageRegion> image_regions(const std::vector<float>& ids, int width, int height,
                                       const std::vector<std::string>& names, const Image& reference);

}  // namespace brt
