#pragma once
// A glTF 2.0 file written by hand, its bytes known (not by the library that reads it):
// two quads (four triangles) in two meshes, "cloth" at the origin and "tile" under a node
// translated by (0, 1, 0) and scaled by 2, each with normals (+y), two uv sets and its own
// material ("cloth" with base colour (0.5, 0.25, 0.125), "tile").
#include <cstdint>
#include <string>
#include <vector>

namespace brt::test {

extern const std::vector<float> kQuadPositions, kQuadNormals, kQuadUv0, kQuadUv1;  // per corner, the file's
extern const std::vector<std::uint16_t> kQuadIndices;

extern const double kCameraYfov;  // radians
// The file's text; its buffer inline (a data: URI), or written to `external_buffer` and
// named by its file name. camera_and_light: with a camera node "view" at (0, 1, 5) looking
// down -z (yfov kCameraYfov, aspect 1.5) and a directional light node "sun" pointing down
// (KHR_lights_punctual: colour (1, 0.5, 0.25), intensity 2).
std::string two_quads_gltf(const std::string& external_buffer = "", bool camera_and_light = false);

}  // namespace brt::test
