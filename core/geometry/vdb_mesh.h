#pragma once
// Meshing an OpenVDB level set with OpenVDB's own volume-to-mesh (the only file that
// includes OpenVDB, whose headers are heavy).
#include <functional>
#include <string>

#include "core/geometry/triangle_mesh.h"

namespace brt {

// Reads float grid `grid_name` (empty: the first float grid) from `path` and extracts its
// zero crossing (isovalue 0, no adaptivity) in world units, quads split into triangles.
// Throws brt::Error naming the file and grid when the file, the grid, or its type is wrong
// (listing the grids the file has).
TriangleMesh mesh_level_set(const std::string& path, const std::string& grid_name);

// Meshes the zero crossing of an implicit function (negative inside) sampled on a grid of
// cubic voxels of size `voxel` covering [lo, hi]: a narrow band of 3 voxels goes into an
// OpenVDB level set, meshed as above.
TriangleMesh mesh_implicit(const std::function<double(Vec3)>& f, Vec3 lo, Vec3 hi, double voxel);

}  // namespace brt
