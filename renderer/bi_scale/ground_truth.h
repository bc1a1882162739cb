#pragma once
// --mode ground-truth: every object with a bi_scale material becomes its tile's real
// geometry in the shell over its macro mesh (core/meso/shell_mapping.h), shaded with the
// tile's own reflectance. The tile is rebuilt from the source its material asset records
// and checked against the CRC of the geometry the BTF was simulated from.
#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace brt {

struct GroundTruthObject {
  std::string name;
  std::size_t macro_triangles = 0, tile_triangles = 0, triangles = 0;
  double tiles_across = 0;  // tiles along the object's largest extent
  double seconds = 0;       // tile rebuild + shell mapping
};

// Replaces the bi_scale objects of `scene` in place. Throws brt::Error naming the scene
// file, object and material when a material has no geometry (measured data) or its
// rebuilt tile differs from the one it was simulated from.
std::vector<GroundTruthObject> expand_ground_truth(Scene& scene);

}  // namespace brt
