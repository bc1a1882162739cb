#pragma once
// Meshes generated in code, with uvs in world lengths (docs/design.md, tile coordinates):
// the ground plane and draped cloth of brt-compress mesh --procedural, and the UV sphere
// the tests map tiles over.
#include "core/geometry/triangle_mesh.h"

namespace brt {

// A square of side `size` in the x-z plane centred at the origin, normal +Y, n x n quads;
// uv = (x, z) + size / 2 (so u runs along +x and v along +z: handedness -1, and tile space
// maps onto world space without a mirror).
TriangleMesh ground_plane(double size, int n);

// The same square, graded: the central `fine` x `fine` square has n x n quads, and beyond
// it each ring of quads is 1.3 times wider than the one inside, out to the edge. For a
// ground under an object with precomputed transfer, whose shadows live at its vertices
// (fine where the contact shadows fall, few vertices further out). fine < size.
TriangleMesh graded_ground_plane(double size, double fine, int n);

// A sphere of radius r centred at the origin, `segments` around and `rings` from pole to
// pole, u = r * phi (phi from +x towards +z... around +Y) and v = r * theta (from +Y):
// uv are arc lengths along the parallels' equator and the meridians. The seam at phi = 0
// and the poles have duplicated vertices.
TriangleMesh uv_sphere(double r, int segments, int rings);

// A sheet of `n` x `n` quads (side 2 units before draping) draped over a sphere of radius
// 0.5 with folds hanging from it; uv from the undraped sheet (world lengths before
// draping). About 55k vertices at n = 234.
TriangleMesh draped_cloth(int n);

}  // namespace brt
