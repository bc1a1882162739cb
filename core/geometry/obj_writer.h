#pragma once
// Writing a TriangleMesh as Wavefront OBJ (v, vt, vn per vertex; f v/vt/vn), atomically:
// the file appears whole or not at all. Floats are written with 9 significant digits, so
// reading the file back gives the same float values.
#include <string>
#include <vector>

#include "core/geometry/triangle_mesh.h"

namespace brt {

// `comments` become leading "# " lines (provenance, statistics).
void write_obj(const TriangleMesh& mesh, const std::string& path, const std::vector<std::string>& comments);

}  // namespace brt
