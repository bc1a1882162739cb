#pragma once
// Writing a TriangleMesh as Wavefront OBJ (v, vt, vn per vertex; f v/vt/vn), atomically:
// the file appears whole or not at all. Floats are written with 9 significant digits, so
// reading the file back gives the same float values.
#include <string>
#include <vector>

#include "core/geometry/mesh_io.h"
#include "core/geometry/triangle_mesh.h"

namespace brt {

// `comments` become leading "# " lines (provenance, statistics). With `mtllib` (an MTL file
// name beside `path`) and material names in the mesh, the file names the library and
// writes each triangle under its material's usemtl (material regions survive a rewrite).
void write_obj(const TriangleMesh& mesh, const std::string& path, const std::vector<std::string>& comments,
               const std::string& mtllib = "");

// The MTL library of `materials`: newmtl, Kd and Ke of each (an unnamed one as "default",
// as write_obj names it).
void write_mtl(const std::vector<MtlMaterial>& materials, const std::string& path);

}  // namespace brt
