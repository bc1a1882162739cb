// Bi-scale scenes rendered as explicit-geometry ground truth (brt-render --mode
// ground-truth), from materials made by brt-compress as a user makes them: the shell
// mapping agrees with the meso instancing of the same tile, and bad input is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/geometry/obj_writer.h"
#include "core/geometry/procedural_meshes.h"
#include "core/image/image_io.h"
#include "core/math/constants.h"
#include "core/meso/tile_geometry.h"
#include "renderer/bi_scale/ground_truth.h"
#include "tests/cli/tool_runs.h"
#include "tests/renderer/render_helpers.h"
#include "tests/support/dfmf_file.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

using test::compress;
using test::render;

class GroundTruth : public testing::Test {
 protected:
  test::TempDir dir;
  static constexpr int kTexels = 8;
  static constexpr double kScale = 0.3;

  void SetUp() override {
    // An asymmetric height field: ridges along x, a bump off the diagonal.
    Image height(kTexels, kTexels);
    for (int j = 0; j < kTexels; ++j)
      for (int i = 0; i < kTexels; ++i) {
        const double v = 0.5 + 0.4 * std::sin(kTwoPi * (i + 0.5) / kTexels) + (i == 2 && j == 5 ? 0.6 : 0.0);
        height.set(i, j, {v, v, v});
      }
    write_image(height, dir.path("height.exr"));
    ASSERT_EQ(compress("meso " + dir.path("height.exr") + " --height-scale " + std::to_string(kScale) +
                       " --views icosa:0 --lights icosa:0 --res 4 --spp 1 --bounces 0 -o " + dir.path("ds"))
                  .exit_code,
              0);
    ASSERT_EQ(compress("material " + dir.path("ds") + " -o " + dir.path("hf.brt")).exit_code, 0);
    write_obj(ground_plane(4, 4), dir.path("plane.obj"), {});
  }

  std::string scene(const std::string& object, const std::string& tile_size = "0.25") const {
    return R"({
      "camera": {"eye": [0.1, 0.9, 0.7], "look_at": [0.05, 0, 0.05], "fov": 40, "resolution": [64, 48]},
      "environment": {"color": [0.3, 0.3, 0.3]},
      "lights": [{"type": "directional", "direction": [1, 0.6, 0.3], "irradiance": [3, 3, 3]}],
      "materials": {"bumps": {"type": "bi_scale", "asset": "hf.brt", "tile_size": )" +
           tile_size + R"(},
                    "plaster": {"type": "lambert", "albedo": [0.8, 0.8, 0.8]}},
      "objects": [)" +
           object + R"(],
      "integrator": {"max_depth": 3}
    })";
  }
};

// Two independent constructions of the same geometry: the tile mapped through a plane's
// uvs, and the tile mesh instanced 16 x 16 times by the scene's meso key. Their renders
// (different seeds) agree pixel by pixel within their Monte Carlo noise.
TEST_F(GroundTruth, PlaneShellMatchesMesoInstancingOfTheSameTile) {
  const TriangleMesh tile = height_field_tile(dir.path("height.exr"), kScale);
  write_obj(tile, dir.path("tile.obj"), {});
  TileSource source;
  record_geometry(source, tile);
  const double ts = 0.25, margin = 0.5 / kTexels;  // the tile mesh starts half a texel before the cell
  const std::string shell = scene(R"({"name": "shell", "mesh": "plane.obj", "material": "bumps"})");
  // Instances start at the tile's lowest x and z: shift them back by the margin, and down
  // so that the shell's top lies on the plane (y = 0).
  const std::string instanced = scene(
      R"({"name": "instanced", "meso": {"tile": "tile.obj", "period": [1, 1], "repeat": [16, 16]},
          "material": "plaster", "transform": {"scale": 0.25, "translate": [)" +
      std::to_string(-margin * ts) + ", " + std::to_string(-source.shell_top * ts) + ", " +
      std::to_string(-margin * ts) + "]}}");
  const RenderResult a = test::render_text(shell, dir.path(""), {64, 1, true, {}});
  const RenderResult b = test::render_text(instanced, dir.path(""), {64, 2, true, {}});
  int outliers = 0;
  double mean_a = 0, mean_b = 0;
  const std::size_t n = a.mean.rgb.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double z = (a.mean.rgb[i] - b.mean.rgb[i]) / std::sqrt(a.variance.rgb[i] + b.variance.rgb[i] + 1e-12);
    outliers += std::fabs(z) > 4;
    mean_a += a.mean.rgb[i], mean_b += b.mean.rgb[i];
  }
  EXPECT_LE(outliers, static_cast<int>(n / 100)) << "values disagreeing beyond 4 sigma";
  EXPECT_NEAR(mean_a / mean_b, 1.0, 0.01);
  EXPECT_GT(mean_a / n, 0.1);  // lit, not an empty image
}

TEST_F(GroundTruth, RefusesBadTileSizesMissingUvsAndChangedSources) {
  const std::string plane = R"({"name": "p", "mesh": "plane.obj", "material": "bumps"})";
  for (const char* bad : {"0", "-1", "\"nan\""}) {
    test::write_text(dir.path("bad.json"), scene(plane, bad));
    const test::CommandRun r = render(dir.path("bad.json") + " --mode ground-truth -o " + dir.path("bad_render.exr"));
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.output.find("materials.bumps.tile_size"), std::string::npos) << r.output;
    EXPECT_FALSE(std::ifstream(dir.path("bad_render.exr")).good());
  }
  TriangleMesh no_uvs = ground_plane(4, 4);
  no_uvs.uvs.clear();
  write_obj(no_uvs, dir.path("bare.obj"), {});
  test::write_text(dir.path("bare.json"), scene(R"({"name": "p", "mesh": "bare.obj", "material": "bumps"})"));
  const test::CommandRun bare =
      render(dir.path("bare.json") + " --mode ground-truth -o " + dir.path("bare_render.exr"));
  EXPECT_NE(bare.exit_code, 0);
  EXPECT_NE(bare.output.find("objects[0].mesh: the mesh has no uvs"), std::string::npos) << bare.output;
  // The height field changed after the material was made: not the geometry of its BTF.
  Image flat(kTexels, kTexels);
  write_image(flat, dir.path("height.exr"));
  test::write_text(dir.path("changed.json"), scene(plane));
  const test::CommandRun changed =
      render(dir.path("changed.json") + " --mode ground-truth -o " + dir.path("changed_render.exr"));
  EXPECT_NE(changed.exit_code, 0);
  EXPECT_NE(changed.output.find("is not the one the BTF was simulated from"), std::string::npos) << changed.output;
}

TEST_F(GroundTruth, MeasuredMaterialsHaveNoGroundTruth) {
  std::vector<std::vector<float>> u, sxv;
  const std::string bytes = test::dfmf_file(4, u, sxv);
  std::ofstream(dir.path("measured.btf"), std::ios::binary) << bytes;
  ASSERT_EQ(compress("import " + dir.path("measured.btf") + " -o " + dir.path("measured_ds")).exit_code, 0);
  ASSERT_EQ(compress("material " + dir.path("measured_ds") + " -o " + dir.path("measured.brt")).exit_code, 0);
  std::string text = scene(R"({"name": "cloth", "mesh": "plane.obj", "material": "bumps"})");
  text.replace(text.find("hf.brt"), 6, "measured.brt");
  test::write_text(dir.path("measured.json"), text);
  const test::CommandRun r = render(dir.path("measured.json") + " --mode ground-truth -o " + dir.path("m.exr"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("object 'cloth', material 'bumps'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("measured (imported) data and has no tile geometry"), std::string::npos) << r.output;
}

// The small committed scene end to end in a copy of the scenes folder: its assets built
// by scripts/build-scenes.sh from recipes.json, its "brt" key's lighting and transfer
// included (and all reused when built again), rendered as ground truth and, as the scene
// names its assets, in BRT mode with no options.
TEST(GroundTruthScenes, SmallBunnySpongeSceneBuildsAndRenders) {
  test::TempDir dir;
  const std::string build = test::copy_scene(dir, "bunny_sponge_small", "bunny_sponge_small.json", true);
  const std::string scene = dir.path("bunny_sponge_small.json");
  const test::CommandRun first = test::run_command(build);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  for (const char* asset : {"assets/sponge_small.brt", "assets/bunny_sponge_small_transfer.brt", "assets/sky_642.brt"})
    EXPECT_NE(first.output.find("building " + dir.path(asset)), std::string::npos) << asset << "\n" << first.output;
  const test::CommandRun again = test::run_command(build);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find(dir.path("assets/bunny_sponge_small_transfer.brt") + " is up to date"), std::string::npos)
      << again.output;
  EXPECT_EQ(again.output.find("building"), std::string::npos) << again.output;
  const test::CommandRun brt = render(scene + " --spp 1 -o " + dir.path("brt.exr"));
  ASSERT_EQ(brt.exit_code, 0) << brt.output;
  const nlohmann::json brt_stats = nlohmann::json::parse(std::ifstream(dir.path("brt.json")));
  EXPECT_EQ(brt_stats["mode"], "brt");
  EXPECT_EQ(brt_stats["transfer"], dir.path("assets/bunny_sponge_small_transfer.brt"));
  const test::CommandRun r = render(scene + " --mode ground-truth --spp 4 -o " + dir.path("gt.exr"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream sidecar(dir.path("gt.json"));
  const nlohmann::json stats = nlohmann::json::parse(sidecar);
  ASSERT_EQ(stats["bi_scale_objects"].size(), 1u);
  EXPECT_GT(stats["bi_scale_objects"][0]["triangles"].get<double>(), 1e5);
  EXPECT_NEAR(stats["bi_scale_objects"][0]["tiles_across"].get<double>(), 9.7, 0.5);
  const Image image = read_image(dir.path("gt.exr"));
  double sum = 0;
  for (float v : image.rgb) sum += v;
  EXPECT_GT(sum / image.rgb.size(), 0.1);
  // BRT's frame is the ground truth's scene: within a fair distance of it at 4 spp.
  const Image frame = read_image(dir.path("brt.exr"));
  double brt_sum = 0;
  for (float v : frame.rgb) brt_sum += v;
  EXPECT_NEAR(brt_sum / sum, 1.0, 0.2);
}

}  // namespace
}  // namespace brt
