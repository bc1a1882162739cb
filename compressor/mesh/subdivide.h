#pragma once
// Loop subdivision (OpenSubdiv, scheme Loop, boundaries interpolated): positions, and uvs
// as a face-varying channel so that uv seams stay seams.
#include "core/geometry/triangle_mesh.h"

namespace brt {

// A welded triangle mesh (one vertex per position) refined `levels` (>= 1) times; `uv_index`
// (3 per triangle, into `uvs`, 2 floats each) may be empty. The result is welded again:
// with uvs, vertices are split only where the face-varying uvs differ.
struct SubdivisionInput {
  TriangleMesh mesh;                    // positions and indices; normals and uvs ignored
  std::vector<float> uvs;               // face-varying uv values
  std::vector<std::uint32_t> uv_index;  // per triangle corner into uvs, or empty
};

// Throws brt::Error naming `source` when OpenSubdiv cannot take the topology.
TriangleMesh loop_subdivide(const SubdivisionInput& input, int levels, const std::string& source);

}  // namespace brt
