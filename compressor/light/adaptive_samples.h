#pragma once
// A lat-long map reduced to a few thousand weighted samples for nonlinear fitting: a
// quadtree over 32 x 32 pixel root blocks, always splitting the node whose merging loses the
// most energy (sum of solid angle x |f - mean|^2), until the budget is used. Smooth sky
// becomes a few large samples; a sun or a sharp horizon stays at full resolution.
#include <vector>

#include "core/image/image.h"
#include "core/math/vec3.h"

namespace brt {

struct SphereSample {
  Vec3 direction;      // solid-angle weighted centroid of its pixels
  double solid_angle;  // of its pixels together
  Rgb value;           // solid-angle weighted mean of its pixels
  double radius;       // angular radius of the area it stands for
};

// Deterministic; samples come in depth-first quadtree order, so neighbours in the list are
// neighbours on the sphere. Never more than max(budget, number of root blocks) samples.
std::vector<SphereSample> adaptive_samples(const Image& map, int budget);

}  // namespace brt
