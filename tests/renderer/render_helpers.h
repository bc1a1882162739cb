#pragma once
// Helpers for renderer tests: small meshes written as OBJ files, and rendering a scene
// given as JSON text through the library (as brt-render does, without the command line).
#include <string>

#include "renderer/render/render_loop.h"

namespace brt::test {

void write_text(const std::string& path, const std::string& text);
// Axis-aligned quad y = height over x, z in [-half, half], uvs (x, z) mapped to [0, 1],
// facing +y.
void write_quad_obj(const std::string& path, double half, double height);
// The cube [-1, 1]^3 with faces wound to face inwards (normals point into the box).
void write_inward_box_obj(const std::string& path);
// A UV sphere of radius 1 at the origin, smooth normals.
void write_sphere_obj(const std::string& path, int segments, int rings);

struct RenderSettings {
  int spp = 16;
  std::uint64_t seed = 1;
  bool env_importance = true;
  std::vector<std::string> plugin_path;
};

// dir: the folder relative paths in the scene refer to.
RenderResult render_text(const std::string& json, const std::string& dir, const RenderSettings& settings);

}  // namespace brt::test
