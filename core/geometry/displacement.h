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

// Bilinear, wrapping, luminance; uv (0,0) is the image's bottom-left corner (OBJ's convention).
double sample_height(const Image& height, double u, double v);

}  // namespace brt
