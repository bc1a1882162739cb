#pragma once
// Meso-structure materials: what `brt-compress material` writes and the plugin reads. The
// BTF is a tensor light x view x x x y x rgb, the VOTF (absent when coverage is complete)
// view x x x y, both clustered along the view mode.
#include <optional>
#include <string>
#include <vector>

#include "core/asset/tensor_asset.h"
#include "core/math/vec3.h"
#include "core/meso/tile_source.h"

namespace brt {

struct MaterialAsset {
  TensorAsset btf;
  std::optional<TensorAsset> votf;
  bool dataset_had_votf = true;     // without votf: false = the dataset had none, true = complete coverage
  std::vector<Vec3> lights, views;  // unit vectors in the tile frame (+Y the normal)
  int width = 0, height = 0;
  double tile_size[2] = {1, 1};
  std::string units;
  bool cosine_included = true;
  TileSource tile;  // what the tile geometry was built from (kind measured: nothing)
};

void write_material_asset(const std::string& path, const MaterialAsset& material, const Provenance& provenance);

// Throws brt::Error naming the file and field when the models disagree with the directions
// and resolution, or a model is inconsistent.
MaterialAsset read_material_asset(const std::string& path, Provenance* provenance = nullptr);

}  // namespace brt
