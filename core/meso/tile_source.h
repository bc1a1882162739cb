#pragma once
// What a meso-structure tile was built from, recorded in datasets and material assets so
// that its geometry can be rebuilt exactly (explicit-geometry ground truth) and checked
// against the geometry the BTF was simulated from. Plain data: the plugin reads it too.
#include <cstdint>
#include <map>
#include <string>

#include "core/math/vec3.h"

namespace brt {

// The tile's reflectance: Lambert albedo x tint, and an optional rough specular coat.
struct Reflectance {
  double albedo = 0.8;
  Rgb tint{1, 1, 1};
  double specular = 0;  // F0 of a rough specular coat; 0: Lambert only
  double roughness = 0.3;
};

struct TileSource {
  enum class Kind { measured, procedural, level_set, height_field };
  Kind kind = Kind::measured;                // measured: imported data, no geometry to rebuild
  std::string name;                          // procedural: sponge, fiber, wool or roughhole
  std::map<std::string, double> parameters;  // procedural: every parameter, defaults included
  double voxel = 1.0 / 128;                  // procedural: meshing resolution in tile units
  // level_set / height_field: the file, relative to the folder of the file recording it
  // (dataset folder or material asset), or absolute.
  std::string path;
  std::string grid;           // level_set: the float grid ("" = the first)
  double height_scale = 0.1;  // height_field: tile units per unit of luminance
  Reflectance reflectance;
  // The tile's shell in tile units: the lowest and highest points of its geometry. The
  // macro surface is the shell's top; depth below it is top - y.
  double shell_bottom = 0, shell_top = 0;
  std::uint32_t mesh_crc = 0;  // CRC-32 of the tile mesh (core/meso/tile_geometry.h)
};

inline const char* kind_name(TileSource::Kind k) {
  switch (k) {
    case TileSource::Kind::procedural:
      return "procedural";
    case TileSource::Kind::level_set:
      return "level_set";
    case TileSource::Kind::height_field:
      return "height_field";
    case TileSource::Kind::measured:
      break;
  }
  return "measured";
}

}  // namespace brt
