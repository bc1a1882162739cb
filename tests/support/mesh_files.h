#pragma once
// Small files for tests: text, and OBJ meshes with known geometry.
#include <string>

namespace brt::test {

void write_text(const std::string& path, const std::string& text);
// Axis-aligned quad y = height over x, z in [-half, half], uvs (x, z) mapped to [0, 1],
// facing +y.
void write_quad_obj(const std::string& path, double half, double height);
// The cube [-1, 1]^3 with faces wound to face inwards (normals point into the box).
void write_inward_box_obj(const std::string& path);
// A UV sphere of radius 1 at the origin, smooth normals.
void write_sphere_obj(const std::string& path, int segments, int rings);

}  // namespace brt::test
