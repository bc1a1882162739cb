#pragma once
// Meso-structure tile geometry: the tile's mesh in tile units (the tile is the cell
// [0, 1) x [0, 1) of the x-z plane, repeated with period 1; +Y is the surface normal; see
// core/meso/tile_coordinates.h), built from a TileSource: the built-in procedural
// generators, OpenVDB level sets and height fields. The simulator and the ground-truth
// renderer build tiles through build_tile_mesh only, so both see the same geometry.
#include <cstdint>
#include <map>
#include <string>

#include "core/geometry/triangle_mesh.h"
#include "core/meso/tile_source.h"
#include "core/trace/bsdf.h"

namespace brt {

struct MesoTile {
  TriangleMesh mesh;
  Bsdf bsdf;
  double tile_size[2] = {1, 1};  // world units along x and z
  TileSource source;
};

Bsdf make_bsdf(const Reflectance& r);

// name: sponge, fiber, wool or roughhole; `parameters` override the generator's defaults
// (documented in the README). Returns every parameter; an unknown name or key is an error.
std::map<std::string, double> procedural_parameters(const std::string& name,
                                                    const std::map<std::string, double>& parameters);
// The generator's mesh for a full parameter set; voxel: meshing resolution in tile units.
TriangleMesh procedural_tile(const std::string& name, const std::map<std::string, double>& parameters,
                             double voxel = 1.0 / 128);

// A level set's bounding box in x and z becomes the tile; `tile_size` receives its extent.
TriangleMesh level_set_tile(const std::string& path, const std::string& grid, double tile_size[2]);

// A height field over the tile: texel (i, j) of a W x H image (row j counted from the top)
// is a vertex at tile coordinates ((i + 0.5) / W, (j + 0.5) / H) and height
// scale * luminance; the grid wraps, so the tile is periodic.
TriangleMesh height_field_tile(const std::string& path, double scale);

// The mesh `source` describes (level set and height field paths relative to base_dir).
// level_set: `tile_size` receives the level set's extent; untouched otherwise. Throws
// brt::Error for a measured source, which has no geometry.
TriangleMesh build_tile_mesh(const TileSource& source, const std::string& base_dir, double tile_size[2]);

// A tile source path relative to folder `from_dir` ("" = the working directory), made
// relative to folder `to_dir` (absolute paths stay absolute): how datasets and materials
// keep finding the file when they are moved together with it.
std::string rebase_tile_path(const std::string& path, const std::string& from_dir, const std::string& to_dir);

// CRC-32 (zlib) of the mesh's positions and indices as stored (little-endian floats):
// equal for the same geometry, built the same way.
std::uint32_t mesh_crc(const TriangleMesh& mesh);

// Sets the shell (lowest and highest point) and the CRC of the tile mesh in `source`.
void record_geometry(TileSource& source, const TriangleMesh& mesh);

}  // namespace brt
