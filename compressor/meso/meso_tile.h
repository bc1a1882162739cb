#pragma once
// A meso-structure tile ready to simulate: its mesh in tile units (the tile is the cell
// [0, 1) x [0, 1) of the x-z plane, repeated with period 1; +Y is the surface normal), its
// reflectance, and its size in world units. Sources: built-in procedural generators,
// OpenVDB level sets and height fields.
#include <map>
#include <string>

#include "core/geometry/triangle_mesh.h"
#include "core/trace/bsdf.h"

namespace brt {

struct MesoTile {
  TriangleMesh mesh;
  Bsdf bsdf;
  double tile_size[2] = {1, 1};  // world units along x and z
  std::string source;            // for the manifest
};

struct Reflectance {
  double albedo = 0.8;
  Rgb tint{1, 1, 1};
  double specular = 0;  // F0 of a rough specular coat; 0: Lambert only
  double roughness = 0.3;
};

Bsdf make_bsdf(const Reflectance& r);

// name: sponge, fiber, wool or roughhole; parameters NAME=VALUE override the generator's
// defaults (documented in the README; an unknown name is an error). voxel: meshing
// resolution in tile units.
TriangleMesh procedural_tile(const std::string& name, const std::map<std::string, double>& parameters,
                             double voxel = 1.0 / 128);
// The parameters a generator takes, with defaults.
std::map<std::string, double> procedural_defaults(const std::string& name);

// A level set's bounding box in x and z becomes the tile; `tile_size` receives its extent.
TriangleMesh level_set_tile(const std::string& path, const std::string& grid, double tile_size[2]);

// A height field over the tile: vertex (i, j) of a W x H grid sits at height
// scale * luminance, wrapping at the edges so the tile is periodic.
TriangleMesh height_field_tile(const std::string& path, double scale);

}  // namespace brt
