#pragma once
// A BTF (+ VOTF) dataset in memory and on disk. The disk layout is the one measured image
// sets use, so simulated and measured data go through the same reader:
//   DATASET/manifest.json                       directions, resolution, tile size, units, provenance
//   DATASET/tvTTT_pvPPP/tlTTT_plPPP_tvTTT_pvPPP.exr   one RGB image per (light, view)
//   DATASET/votf/tvTTT_pvPPP.exr                 signed distance in texels (all channels equal)
#include <string>
#include <utility>
#include <vector>

#include "compressor/dataset/directions.h"
#include "core/image/image.h"
#include "core/meso/tile_source.h"
#include "core/tensor/tensor.h"

namespace brt {

struct MesoDataset {
  int width = 0, height = 0;
  std::vector<Direction> lights, views;
  std::vector<Image> btf;                // index view * lights.size() + light
  std::vector<std::vector<float>> votf;  // per view, width * height row-major; empty: none
  double tile_size[2] = {1, 1};
  std::string units;                                            // what a BTF value is
  bool cosine_included = true;                                  // values include cos(theta_light)
  std::vector<std::pair<std::string, std::string>> generation;  // how it was made
  TileSource tile;  // the geometry it was simulated from; path relative to the dataset folder

  const Image& image(std::size_t view, std::size_t light) const { return btf[view * lights.size() + light]; }
};

// Refuses an existing destination before any work; the dataset appears whole or not at all
// (written into a temporary folder next to it, renamed when complete).
void check_dataset_destination(const std::string& dir);
void write_dataset(const MesoDataset& dataset, const std::string& dir);
// Throws brt::Error naming the file and field on a missing, malformed or inconsistent part.
MesoDataset read_dataset(const std::string& dir);

// BTF as light x view x x x y x rgb; VOTF as view x x x y.
Tensor btf_tensor(const MesoDataset& d);
Tensor votf_tensor(const MesoDataset& d);

}  // namespace brt
