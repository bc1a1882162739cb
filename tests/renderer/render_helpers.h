#pragma once
// Helpers for renderer tests: rendering a scene given as JSON text through the library
// (as brt-render does, without the command line); the mesh files too.
#include <string>

#include "renderer/render/render_loop.h"
#include "tests/support/mesh_files.h"

namespace brt::test {

struct RenderSettings {
  int spp = 16;
  std::uint64_t seed = 1;
  bool env_importance = true;
  std::vector<std::string> plugin_path;
};

// dir: the folder relative paths in the scene refer to.
RenderResult render_text(const std::string& json, const std::string& dir, const RenderSettings& settings);

}  // namespace brt::test
