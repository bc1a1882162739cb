#pragma once
// Height-field displacement of a mesh with uvs: every triangle is split into
// subdivisions^2 triangles and each vertex moves along its interpolated normal by
// scale * height(uv), the height image sampled bilinearly with wrap-around (luminance of
// its RGB). Normals are recomputed from the displaced surface.
#include "core/geometry/triangle_mesh.h"
#include "core/image/image.h"

namespace brt {

// Throws brt::Error (naming `source`) when the mesh has no uvs or subdivisions < 1.
TriangleMesh displace(const TriangleMesh& mesh, const Image& height, double scale, int subdivisions,
                      const std::string& source);

// Bilinear, wrapping, luminance; texel (i, j), row j counted from the image's top, is
// centred at uv ((i + 0.5) / W, (j + 0.5) / H): the tile convention of meso height tiles
// (core/meso/tile_coordinates.h), so one height image displaces a plane and makes a tile
// of the same surface.
double sample_height(const Image& height, double u, double v);

}  // namespace brt
