#pragma once
// brt-compress and brt-render run quietly as a user runs them, for the command-line tests
// (the test program defines BRT_COMPRESS and, where it renders, BRT_RENDER).
#include <filesystem>
#include <string>

#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

namespace brt::test {

#ifdef BRT_COMPRESS
inline CommandRun compress(const std::string& arguments) {
  return run_command(std::string(BRT_COMPRESS) + " -q " + arguments);
}
#endif
#if defined(BRT_COMPRESS) && defined(BRT_SOURCE_DIR)
// The committed scenes/SCENE.json copied into `dir` as `as`, beside links to the committed
// meshes and environment maps and a copy of the recipes; returns the command that builds
// its assets there (scripts/build-scenes.sh): with `brt` also its "brt" key's lighting and
// transfer (whose recipes name the scene by its own name: then `as` must be SCENE.json).
inline std::string copy_scene(const TempDir& dir, const std::string& scene, const std::string& as, bool brt = false) {
  const std::string source = BRT_SOURCE_DIR;
  std::filesystem::create_directory_symlink(source + "/scenes/meshes", dir.path("meshes"));
  std::filesystem::create_directory_symlink(source + "/scenes/env", dir.path("env"));
  std::filesystem::copy_file(source + "/scenes/" + scene + ".json", dir.path(as));
  std::filesystem::copy_file(source + "/scenes/recipes.json", dir.path("recipes.json"));
  return "BRT_COMPRESS=" + std::string(BRT_COMPRESS) + " bash " + source + "/scripts/build-scenes.sh " +
         (brt ? "" : "--no-brt ") + dir.path(as);
}
#endif
#ifdef BRT_RENDER
inline CommandRun render(const std::string& arguments) {
  return run_command(std::string(BRT_RENDER) + " -q " + arguments);
}
#endif

}  // namespace brt::test
