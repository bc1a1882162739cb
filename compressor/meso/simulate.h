#pragma once
// Simulating a meso-structure tile into a BTF and a VOTF (docs/design.md, "Meso-structure").
//  BTF(l, v, x, y): radiance leaving towards view v from the tile seen orthographically,
//    the view ray entering the top of the shell at texel (x, y) in direction -v, lit by a
//    directional light from l of unit irradiance (on a surface facing it), with global
//    illumination inside the structure (`bounces` indirect bounces, periodic boundary).
//    A texel is the mean of those of its `spp` jittered rays that hit the structure (the
//    VOTF says where rays fall through); one none of whose rays hit holds its neighbours'.
//  VOTF(v, x, y): whether the ray through the texel centre hits the structure before it
//    leaves the shell, stored as a periodic 2D signed distance in texels (positive covered).
// Random streams are keyed by (seed, view, light, texel, sample): the result does not
// depend on the thread count.
#include <cstdint>

#include "compressor/dataset/dataset.h"
#include "core/meso/tile_geometry.h"

namespace brt {

struct SimulationOptions {
  std::vector<Direction> lights, views;
  int resolution = 64;
  int spp = 16;
  int bounces = 3;
  std::uint64_t seed = 1;
};

MesoDataset simulate(const MesoTile& tile, const SimulationOptions& options);

}  // namespace brt
