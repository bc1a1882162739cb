// brt-render --mode brt (the brt_shading plugin) on assets made by brt-compress as a user
// makes them: a flat bi-scale plane's BRT radiance against the analytic radiance of its
// Lambert tile, holes in the roughhole plate exactly where the ground truth has them, and
// refused transfers (another mesh, another material, missing assets).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/asset/lighting_asset.h"
#include "core/asset/transfer_asset.h"
#include "core/geometry/obj_writer.h"
#include "core/geometry/procedural_meshes.h"
#include "core/image/image_io.h"
#include "core/math/constants.h"
#include "core/srbf/gaussian.h"
#include "tests/cli/tool_runs.h"
#include "tests/renderer/render_helpers.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

using test::compress;
using test::render;

class BrtMode : public testing::Test {
 protected:
  test::TempDir dir;
  // Lobes of very different widths, none on the transfer's own set; one below the plane.
  const LobeSet light = {{normalized(Vec3{0.3, 1, 0.2}), 6, {2, 1, 0.5}},
                         {normalized(Vec3{-1, 0.5, 0.3}), 150, {20, 20, 20}},
                         {normalized(Vec3{0.2, -1, 0.1}), 30, {9, 9, 9}}};

  void SetUp() override {
    LightingAsset l;
    l.basis = LobeBasis::Free;
    l.lobes = light;
    write_lighting_asset(dir.path("light.brt"), l, make_provenance(0, nullptr, {}));
    write_obj(ground_plane(2, 8), dir.path("plane.obj"), {});
  }
  // A material asset from a tile: a height-field file (flat: constant) or a procedural one.
  void make_material(const std::string& source, const std::string& name, const std::string& directions = "icosa:1") {
    ASSERT_EQ(compress("meso " + source + " --views " + directions + " --lights " + directions +
                       " --res 16 --spp 1 --bounces 0 -o " + dir.path(name + "_ds"))
                  .exit_code,
              0);
    ASSERT_EQ(compress("material " + dir.path(name + "_ds") + " -o " + dir.path(name + ".brt")).exit_code, 0);
  }
  // flat.exr: a constant height field, whose tile is a flat Lambert plate.
  Image write_flat_height() {
    Image flat(8, 8);
    for (float& v : flat.rgb) v = 0.5f;
    write_image(flat, dir.path("flat.exr"));
    return flat;
  }
  void make_holes_scene();
  std::string scene(const std::string& material, const std::string& eye = "[0.2, 2.5, 0.3]") const {
    return R"({"camera": {"eye": )" + eye + R"(, "look_at": [0, 0, 0], "fov": 30, "resolution": [32, 32]},
      "environment": {"color": [0, 0, 0]},
      "materials": {"tile": {"type": "bi_scale", "asset": ")" +
           material + R"(", "tile_size": 0.5}},
      "objects": [{"name": "plane", "mesh": "plane.obj", "material": "tile"}]})";
  }
};

// The flat tile's BTF is albedo cos(theta_l) / pi, so the plane's radiance towards any view
// is albedo / pi times the irradiance, sum_j w_j (clamped cosine integral of lobe j). BRT
// mode gets it through the transfer (lobe projection, compression), the BTF's light basis
// (interpolated between the material's light directions) and its light weights; the bound
// is the transfer's reported errors plus 3 % for the light-basis interpolation between the
// 73 light directions of icosa:2 (measured 1 % in all; 6 % at icosa:1's 17). A material
// tabulated on both sides (bonn162) seen from below is its underside lit from below: the
// transfer gathers the light under the plane too (without it that side is black).
TEST_F(BrtMode, FlatTileUnderSrbfLightIsAlbedoOverPiTimesIrradiance) {
  write_flat_height();
  make_material(dir.path("flat.exr"), "flat", "icosa:2");
  make_material(dir.path("flat.exr"), "flat2", "bonn162");
  for (const auto& [material, below] : {std::pair{"flat", false}, {"flat2", false}, {"flat2", true}}) {
    const std::string name = std::string(material) + (below ? " from below" : "");
    test::write_text(dir.path("scene.json"),
                     scene(std::string(material) + ".brt", below ? "[0.2, -2.5, 0.3]" : "[0.2, 2.5, 0.3]"));
    const test::CommandRun t = compress("transfer " + dir.path("scene.json") +
                                        " --bounces 0 --srbf 642 --directions 8192 -o " + dir.path("t.brt"));
    ASSERT_EQ(t.exit_code, 0) << t.output;
    const test::CommandRun r = render(dir.path("scene.json") + " --mode brt --transfer " + dir.path("t.brt") +
                                      " --lighting " + dir.path("light.brt") + " --spp 1 -o " + dir.path("brt.exr"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const TransferAsset transfer = read_transfer_asset(dir.path("t.brt"));
    EXPECT_LT(transfer.objects[0].compression_error, 1e-4) << name;  // every vertex the same: rank 1
    const double bound = transfer.objects[0].projection_error + transfer.objects[0].compression_error + 0.03;
    Rgb irradiance{0, 0, 0};
    for (const Lobe& l : light)
      irradiance =
          irradiance + gaussian_srbf_clamped_cosine_integral(below ? -l.centre.y : l.centre.y, l.bandwidth) * l.weight;
    const Rgb expected = (0.8 / kPi) * irradiance;  // meso's default albedo
    const Image image = read_image(dir.path("brt.exr"));
    double worst = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const Rgb c = image.at(x, y);
        worst = std::max(
            {worst, std::fabs(c.r / expected.r - 1), std::fabs(c.g / expected.g - 1), std::fabs(c.b / expected.b - 1)});
      }
    std::printf("%s: worst relative error %.4f (bound %.4f)\n", name.c_str(), worst, bound);
    EXPECT_LT(worst, bound) << name;
  }
}

// Light at 85 and 89 degrees from the normal, beyond the material's lowest light ring
// (icosa:2 stops at about 81 degrees): a flat Lambert tile must reflect albedo cos theta /
// pi times the light's integral, within 2 %, in bi-scale path tracing (the map's sun,
// sampled by the host) and in BRT (the same sun as a sharp light). Held at the ring's
// value, the tile lit at 89 degrees would reflect as at 72, 17 times too much.
TEST_F(BrtMode, GrazingLightOnAFlatTileIsAlbedoCosineOverPiInPathTracingAndBrt) {
  write_flat_height();
  make_material(dir.path("flat.exr"), "flat", "icosa:2");
  for (const double theta : {85.0, 89.0}) {
    const double t = theta * kPi / 180;
    const Lobe sun{{std::sin(t), std::cos(t), 0}, 1e5, {2e5, 2e5, 2e5}};
    LightingAsset l;
    l.basis = LobeBasis::Free;
    l.lobes = {sun};
    write_lighting_asset(dir.path("sun.brt"), l, make_provenance(0, nullptr, {}));
    write_image(render_latlong_average({sun}, 2048, 1024), dir.path("sun.exr"));
    nlohmann::json s = nlohmann::json::parse(scene("flat.brt"));
    s["environment"] = {{"map", "sun.exr"}};
    s["camera"]["resolution"] = {16, 16};
    test::write_text(dir.path("scene.json"), s.dump());
    ASSERT_EQ(compress("transfer " + dir.path("scene.json") + " --bounces 0 -o " + dir.path("t.brt")).exit_code, 0);
    const double expected = 0.8 / kPi * 2e5 * gaussian_srbf_clamped_cosine_integral(std::cos(t), 1e5);
    auto mean = [&](const std::string& options) {
      const test::CommandRun r = render(dir.path("scene.json") + " -o " + dir.path("grazing.exr") + options);
      EXPECT_EQ(r.exit_code, 0) << r.output;
      const Image image = read_image(dir.path("grazing.exr"));
      double sum = 0;
      for (std::size_t i = 0; i < image.rgb.size(); i += 3) sum += image.rgb[i];
      return sum / double(image.rgb.size() / 3);
    };
    const double path = mean(" --mode path --spp 64");
    const double brt = mean(" --mode brt --spp 1 --sharp-lights 1 --transfer " + dir.path("t.brt") + " --lighting " +
                            dir.path("sun.brt"));
    std::printf("light at %.0f degrees: expected %.5g, bi-scale path tracing %.5g, BRT %.5g\n", theta, expected, path,
                brt);
    EXPECT_NEAR(path, expected, 0.02 * expected) << theta;
    EXPECT_NEAR(brt, expected, 0.02 * expected) << theta;
  }
}

// One height image, two surfaces (issue "fidelity", one height-field convention): a plane
// displaced by it (displacement.height, path traced as explicit geometry) and a plane
// carrying the meso tile made from it (bi-scale path tracing with its BTF) reflect the same
// light under an oblique sun and view, both tabulated directions of the material (bonn81:
// light 60 degrees towards +z, view 45 degrees towards +x), direct light only. The field
// is asymmetric along the image's rows (steep faces one way), so the same file read
// upside down (rows reversed) gives a clearly different mean: the check that would catch a
// mirrored convention.
TEST_F(BrtMode, ADisplacedPlaneReflectsAsTheMesoTileOfTheSameHeightImage) {
  constexpr int kTexels = 16;
  constexpr double kTile = 0.25, kHeightScale = 0.5;
  auto field = [&](bool upside_down) {
    Image h(kTexels, kTexels);
    for (int j = 0; j < kTexels; ++j)
      for (int i = 0; i < kTexels; ++i) {
        const double z = (j + 0.5) / kTexels, x = (i + 0.5) / kTexels;
        const double v = 0.5 + 0.3 * std::sin(kTwoPi * z) + 0.15 * std::sin(2 * kTwoPi * z + 1) + 0.1 * std::sin(kTwoPi * x);
        h.set(i, upside_down ? kTexels - 1 - j : j, {v, v, v});
      }
    return h;
  };
  write_image(field(false), dir.path("h.exr"));
  write_image(field(true), dir.path("h_flipped.exr"));
  ASSERT_EQ(compress("meso " + dir.path("h.exr") + " --height-scale " + std::to_string(kHeightScale) +
                     " --views bonn81 --lights bonn81 --res 16 --spp 16 --bounces 0 -o " + dir.path("h_ds"))
                .exit_code,
            0);
  ASSERT_EQ(compress("material " + dir.path("h_ds") + " -o " + dir.path("h.brt")).exit_code, 0);
  const double size = 6;
  TriangleMesh plane = ground_plane(size, 24);  // uvs in world lengths: tiles of kTile
  write_obj(plane, dir.path("tiled.obj"), {});
  for (float& uv : plane.uvs) uv = static_cast<float>(uv / kTile);  // one image per tile
  write_obj(plane, dir.path("plane_uv.obj"), {});
  const double lt = 60 * kPi / 180, vt = 45 * kPi / 180;
  const Lobe sun{{0, std::cos(lt), std::sin(lt)}, 1e5, {2e5, 2e5, 2e5}};
  write_image(render_latlong_average({sun}, 2048, 1024), dir.path("sun.exr"));
  const std::string eye = "[" + std::to_string(20 * std::sin(vt)) + ", " + std::to_string(20 * std::cos(vt)) + ", 0]";
  const std::string common = R"({"camera": {"eye": )" + eye +
                             R"(, "look_at": [0, 0, 0], "fov": 6, "resolution": [48, 48]},
      "environment": {"map": "sun.exr"}, "integrator": {"max_depth": 2}, )";
  auto mean = [&](const std::string& scene, const std::string& options) {
    test::write_text(dir.path("scene.json"), scene);
    const test::CommandRun r = render(dir.path("scene.json") + " -o " + dir.path("out.exr") + " --spp 64" + options);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const Image image = read_image(dir.path("out.exr"));
    double sum = 0;
    for (std::size_t i = 0; i < image.rgb.size(); i += 3) sum += image.rgb[i];
    return sum / double(image.rgb.size() / 3);
  };
  const double meso = mean(common + R"("materials": {"tile": {"type": "bi_scale", "asset": "h.brt", "tile_size": )" +
                               std::to_string(kTile) + R"(}},
      "objects": [{"name": "plane", "mesh": "tiled.obj", "material": "tile"}]})",
                           " --mode path");
  auto displaced = [&](const std::string& height) {
    return mean(common + R"("materials": {"white": {"type": "lambert", "albedo": [0.8, 0.8, 0.8]}},
      "objects": [{"name": "plane", "mesh": "plane_uv.obj", "material": "white", "displacement": {"height": ")" +
                    height + R"(", "scale": )" + std::to_string(kHeightScale * kTile) + R"(, "subdivisions": 32}}]})",
                "");
  };
  const double same = displaced("h.exr"), flipped = displaced("h_flipped.exr");
  std::printf("mean radiance: meso tile %.5g, displaced plane %.5g, displaced by the rows reversed %.5g\n", meso, same,
              flipped);
  EXPECT_NEAR(same, meso, 0.01 * meso);
  EXPECT_GT(std::fabs(flipped - meso), 0.05 * meso) << "the test would not see a mirrored reading";
}

// A Lambert plane in BRT mode (the transfer's flat rank-1 object, shaded by the plugin)
// under the SRBF light: albedo / pi times the analytic irradiance at every pixel, within
// the transfer's reported projection and compression errors.
TEST_F(BrtMode, LambertPlaneIsTheAnalyticRadiance) {
  test::write_text(dir.path("scene.json"), R"({"camera": {"eye": [0.2, 2.5, 0.3], "look_at": [0, 0, 0], "fov": 30,
      "resolution": [24, 24]}, "environment": {"color": [0, 0, 0]},
      "materials": {"white": {"type": "lambert", "albedo": [0.7, 0.6, 0.5]}},
      "objects": [{"name": "plane", "mesh": "plane.obj", "material": "white"}]})");
  ASSERT_EQ(compress("transfer " + dir.path("scene.json") + " --bounces 0 -o " + dir.path("t.brt")).exit_code, 0);
  const test::CommandRun r = render(dir.path("scene.json") + " --mode brt --transfer " + dir.path("t.brt") +
                                    " --lighting " + dir.path("light.brt") + " --spp 1 -o " + dir.path("brt.exr"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const TransferAsset transfer = read_transfer_asset(dir.path("t.brt"));
  EXPECT_LT(transfer.objects[0].compression_error, 1e-4);
  const double bound = transfer.objects[0].projection_error + transfer.objects[0].compression_error + 1e-3;
  Rgb irradiance{0, 0, 0};
  for (const Lobe& l : light)
    irradiance = irradiance + gaussian_srbf_clamped_cosine_integral(l.centre.y, l.bandwidth) * l.weight;
  const Rgb expected = (1 / kPi) * (Rgb{0.7, 0.6, 0.5} * irradiance);
  const Image image = read_image(dir.path("brt.exr"));
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const Rgb c = image.at(x, y);
      ASSERT_NEAR(c.r, expected.r, bound * expected.r) << x << " " << y;
      ASSERT_NEAR(c.g, expected.g, bound * expected.g) << x << " " << y;
      ASSERT_NEAR(c.b, expected.b, bound * expected.b) << x << " " << y;
    }
}

// A roughhole plate over an emitting backdrop (radiance 10, far above anything the plate
// reflects): a pixel is a hole where it sees the backdrop. Writes scene.json and the
// plate's transfer t.brt.
void BrtMode::make_holes_scene() {
  make_material("--procedural roughhole --param radius=0.3", "holes");
  write_obj(ground_plane(6, 1), dir.path("backdrop.obj"), {});
  nlohmann::json s = nlohmann::json::parse(scene("holes.brt", "[0.05, 2.5, 0.1]"));
  s["materials"]["glow"] = {{"type", "emitter"}, {"radiance", {10, 10, 10}}};
  s["lights"] = {{{"type", "directional"}, {"direction", {0.3, 1, 0.2}}, {"irradiance", {2, 2, 2}}}};
  s["objects"].push_back({{"name", "backdrop"},
                          {"mesh", "backdrop.obj"},
                          {"material", "glow"},
                          {"transform", {{"translate", {0, -0.5, 0}}}}});
  test::write_text(dir.path("scene.json"), s.dump());
  // The transfer of the plate alone (the backdrop is an emitter, not part of it).
  nlohmann::json plate = s;
  plate["objects"].erase(1);
  plate["materials"].erase("glow");
  test::write_text(dir.path("plate.json"), plate.dump());
  ASSERT_EQ(compress("transfer " + dir.path("plate.json") + " --bounces 0 --srbf 42 --directions 1024 -o " +
                     dir.path("t.brt"))
                .exit_code,
            0);
}

// BRT mode (the VOTF's occlusion rule on camera rays) and the explicit-geometry ground
// truth agree on every pixel except where the ground truth's own 3 x 3 neighbourhood has
// both (the boundary: one texel of the VOTF is about one pixel here).
TEST_F(BrtMode, HolesAreWhereTheGroundTruthHasThem) {
  make_holes_scene();
  const test::CommandRun b = render(dir.path("scene.json") + " --mode brt --transfer " + dir.path("t.brt") +
                                    " --lighting " + dir.path("light.brt") + " --spp 1 -o " + dir.path("brt.exr"));
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const test::CommandRun g = render(dir.path("scene.json") + " --mode ground-truth --spp 4 -o " + dir.path("gt.exr"));
  ASSERT_EQ(g.exit_code, 0) << g.output;
  const Image brt = read_image(dir.path("brt.exr")), gt = read_image(dir.path("gt.exr"));
  auto hole = [](const Image& im, int x, int y) { return im.at(x, y).g > 5; };
  int holes = 0, plate_pixels = 0, disagree = 0;
  for (int y = 1; y + 1 < gt.height; ++y)
    for (int x = 1; x + 1 < gt.width; ++x) {
      bool mixed = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) mixed = mixed || hole(gt, x + dx, y + dy) != hole(gt, x, y);
      if (mixed) continue;
      (hole(gt, x, y) ? holes : plate_pixels) += 1;
      disagree += hole(brt, x, y) != hole(gt, x, y);
    }
  EXPECT_GT(holes, 50);
  EXPECT_GT(plate_pixels, 100);
  EXPECT_EQ(disagree, 0);
  const std::string brt_options =
      " --mode brt --transfer " + dir.path("t.brt") + " --lighting " + dir.path("light.brt");
  // The same image at one and two threads: the plugin's per-thread reuse of the hits it
  // kept changes nothing but the work.
  for (const std::string threads : {"1", "2"}) {
    const test::CommandRun r = render(dir.path("scene.json") + brt_options + " --spp 4 --threads " + threads + " -o " +
                                      dir.path(threads + ".exr"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  EXPECT_EQ(read_image(dir.path("1.exr")).rgb, read_image(dir.path("2.exr")).rgb);
  // The baseline without the VOTF (--no-votf): a solid plate, in BRT and in path mode.
  for (const std::string& mode : {brt_options, std::string(" --mode path")}) {
    const test::CommandRun r = render(dir.path("scene.json") + mode + " --no-votf --spp 1 -o " + dir.path("solid.exr"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Image solid = read_image(dir.path("solid.exr"));
    int seen = 0;
    for (int y = 0; y < solid.height; ++y)
      for (int x = 0; x < solid.width; ++x) seen += hole(solid, x, y);
    EXPECT_EQ(seen, 0) << mode;
  }
}

// The baseline transfer without meso-scale visibility (--no-meso-visibility): the holes
// plate shadows the ground below it exactly as a solid Lambert plate of the same mesh does
// (the ground's compressed transfer is identical); with the VOTF light comes through the
// holes, and the ground's transfer differs.
TEST_F(BrtMode, TransferWithoutMesoVisibilityTreatsThePlateAsSolid) {
  make_material("--procedural roughhole --param radius=0.3", "holes");
  write_obj(ground_plane(4, 12), dir.path("ground.obj"), {});
  auto transfer = [&](const std::string& plate_material, const std::string& options, const std::string& name) {
    test::write_text(dir.path(name + ".json"), R"({"camera": {"eye": [0, 2, 3], "look_at": [0, 0, 0], "resolution": [64, 64]},
      "materials": {"tile": {"type": "bi_scale", "asset": "holes.brt", "tile_size": 0.5},
                    "solid": {"type": "lambert"}, "grey": {"type": "lambert"}},
      "objects": [{"name": "plate", "mesh": "plane.obj", "material": ")" +
                                                   plate_material +
                                                   R"(", "transform": {"translate": [0, 0.3, 0]}},
                  {"name": "ground", "mesh": "ground.obj", "material": "grey"}]})");
    const test::CommandRun r =
        compress("transfer " + dir.path(name + ".json") + " --bounces 0 --srbf 42 --directions 1024 " + options +
                 " -o " + dir.path(name + ".brt"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return read_transfer_asset(dir.path(name + ".brt")).objects.at(1).model.model;
  };
  const ClusteredTucker without = transfer("tile", "--no-meso-visibility", "without"),
                        lambert = transfer("solid", "", "lambert"), with = transfer("tile", "", "with");
  auto same = [](const ClusteredTucker& a, const ClusteredTucker& b) {
    if (a.clusters.size() != b.clusters.size() || a.coefficients != b.coefficients) return false;
    for (std::size_t c = 0; c < a.clusters.size(); ++c) {
      const Tensor &x = a.clusters[c].core, &y = b.clusters[c].core;
      if (x.size() != y.size() || !std::equal(x.data(), x.data() + x.size(), y.data())) return false;
      for (std::size_t m = 0; m < a.clusters[c].factors.size(); ++m)
        if (a.clusters[c].factors[m].values != b.clusters[c].factors[m].values) return false;
    }
    return true;
  };
  EXPECT_TRUE(same(without, lambert));
  const bool differs = !same(with, lambert);
  EXPECT_TRUE(differs) << "the holes should let light through to the ground";
  EXPECT_FALSE(read_transfer_asset(dir.path("without.brt")).meso_visibility);
  EXPECT_TRUE(read_transfer_asset(dir.path("with.brt")).meso_visibility);

  // A sun traced as a sharp light follows the transfer's rule: its shadow rays pass the
  // holes with meso-scale visibility and stop at the plate without. The sun is 60 degrees
  // from the zenith behind the plate, so its shadow reaches the ground in view.
  LightingAsset sun;
  sun.basis = LobeBasis::Free;
  sun.lobes = {{normalized(Vec3{0, 0.5, -0.866}), 1e5, {3e5, 3e5, 3e5}}};
  write_lighting_asset(dir.path("sun.brt"), sun, make_provenance(0, nullptr, {}));
  auto sunlit = [&](const std::string& name) {
    const test::CommandRun r = render(dir.path(name + ".json") + " --mode brt --transfer " + dir.path(name + ".brt") +
                                      " --lighting " + dir.path("sun.brt") + " --sharp-lights 1 --spp 1 -o " +
                                      dir.path(name + "_sun.exr"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return read_image(dir.path(name + "_sun.exr"));
  };
  const Image solid = sunlit("lambert"), no_meso = sunlit("without"), meso = sunlit("with");
  // Ground pixels away from the plate's outline in the solid plate's image (object 1).
  const std::vector<float> ids = read_channel(dir.path("lambert_sun.exr"), "object_id");
  int compared = 0, different = 0, lit_through_holes = 0;
  for (int y = 1; y + 1 < solid.height; ++y)
    for (int x = 1; x + 1 < solid.width; ++x) {
      bool ground = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) ground = ground && ids[std::size_t((y + dy) * solid.width + x + dx)] == 1;
      if (!ground) continue;
      const std::size_t i = 3 * std::size_t(y * solid.width + x) + 1;
      ++compared;
      different += std::fabs(no_meso.rgb[i] - solid.rgb[i]) > 1e-5 * (1 + solid.rgb[i]);
      lit_through_holes += meso.rgb[i] > 1.05 * no_meso.rgb[i] + 1e-3;
    }
  EXPECT_GT(compared, 500);
  EXPECT_EQ(different, 0) << "without meso-scale visibility the plate should shadow the ground as a solid one does";
  EXPECT_GT(lit_through_holes, 10) << "the sun should come through the holes onto the ground";
}

// Visibility anti-aliasing on the same plate: a pixel's hole fraction (its radiance over
// the backdrop's 10) is fractional along the holes' rims, all hole or all plate where the
// supersampled 0/1 rule (256 samples per pixel, no anti-aliasing) is so in the pixel and
// its neighbours (at 1 sample per pixel the footprint is a pixel around a jittered
// sample), closer to the supersampled coverage than as many 0/1 samples, and converging
// to it as samples are added (the footprint shrinks as 1 / sqrt(spp)).
TEST_F(BrtMode, VisibilityAntiAliasingConvergesToTheSupersampledCoverage) {
  make_holes_scene();
  const std::string brt = " --mode brt --transfer " + dir.path("t.brt") + " --lighting " + dir.path("light.brt");
  auto hole_fraction = [&](const std::string& options, const std::string& name) {
    const test::CommandRun r = render(dir.path("scene.json") + brt + options + " -o " + dir.path(name + ".exr"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    Image image = read_image(dir.path(name + ".exr"));
    for (float& v : image.rgb) v /= 10;
    return image;
  };
  const Image ref = hole_fraction(" --spp 256", "ref");
  auto rmse = [&](const Image& im) {
    double sum = 0;
    for (std::size_t i = 1; i < im.rgb.size(); i += 3) sum += std::pow(im.rgb[i] - ref.rgb[i], 2);
    return std::sqrt(sum / (im.rgb.size() / 3));
  };
  const Image aa1 = hole_fraction(" --visibility-aa --spp 1", "aa1"), binary1 = hole_fraction(" --spp 1", "b1");
  const Image aa16 = hole_fraction(" --visibility-aa --spp 16", "aa16"), binary16 = hole_fraction(" --spp 16", "b16");
  int fractional = 0, solid = 0;
  for (int y = 1; y + 1 < ref.height; ++y)
    for (int x = 1; x + 1 < ref.width; ++x) {
      const double got = aa1.at(x, y).g;
      ASSERT_GE(got, -1e-6);
      ASSERT_LE(got, 1 + 1e-6);
      fractional += got > 0.2 && got < 0.8;
      bool all_hole = true, all_plate = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          all_hole = all_hole && ref.at(x + dx, y + dy).g > 0.99;
          all_plate = all_plate && ref.at(x + dx, y + dy).g < 0.15;  // the plate's own radiance is below 1.5
        }
      solid += all_hole || all_plate;
      if (all_hole) {
        EXPECT_GT(got, 0.99) << x << " " << y;
      }
      if (all_plate) {
        EXPECT_LT(got, 0.15) << x << " " << y;
      }
    }
  std::printf(
      "hole fraction RMSE against 256 spp: 1 spp 0/1 %.4f, anti-aliased %.4f; 16 spp 0/1 %.4f, "
      "anti-aliased %.4f; %d fractional pixels\n",
      rmse(binary1), rmse(aa1), rmse(binary16), rmse(aa16), fractional);
  EXPECT_GT(fractional, 20);
  EXPECT_GT(solid, 150);
  EXPECT_LT(rmse(aa1), 0.8 * rmse(binary1));
  EXPECT_LT(rmse(aa16), rmse(binary16));
  EXPECT_LT(rmse(aa16), 0.5 * rmse(aa1));
  // Anti-aliasing is for brt mode's camera rays: elsewhere refused.
  const test::CommandRun other =
      render(dir.path("scene.json") + " --mode ground-truth --visibility-aa -o " + dir.path("x.exr"));
  EXPECT_NE(other.exit_code, 0);
  EXPECT_NE(other.output.find("--visibility-aa is for --mode brt"), std::string::npos) << other.output;
}

// A tile_size that is a typo (1e-30: 1e30 tiles across the plane; 1e30: the plane is a
// sliver of one texel) is refused naming the material and its ratio to the object's size,
// in every mode (the loader checks it).
TEST_F(BrtMode, TileSizesFarFromTheObjectsSizeAreRefused) {
  write_flat_height();
  make_material(dir.path("flat.exr"), "flat");
  for (const auto& [tile, shown] : {std::pair{"1e-30", "1e-30"}, {"1e30", "1e+30"}}) {
    std::string text = scene("flat.brt");
    const std::string key = "\"tile_size\": 0.5";
    text.replace(text.find(key), key.size(), "\"tile_size\": " + std::string(tile));
    test::write_text(dir.path("scene.json"), text);
    const test::CommandRun r = render(dir.path("scene.json") + " --mode ground-truth --spp 1 -o " + dir.path("x.exr"));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("objects[0].material: material 'tile': tile_size " + std::string(shown)), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("expected 1e-6 to 1e3 times it"), std::string::npos) << r.output;
  }
}

// A transfer only renders the scene it was made for: another mesh, another material or
// another tile size is refused naming the transfer, and so is brt mode without its assets.
TEST_F(BrtMode, RefusesATransferOfAnotherMeshMaterialOrTileSize) {
  const Image flat = write_flat_height();
  make_material(dir.path("flat.exr"), "flat");
  Image bumpy = flat;
  bumpy.rgb[0] = 0.9f;
  write_image(bumpy, dir.path("bumpy.exr"));
  make_material(dir.path("bumpy.exr"), "bumpy");
  test::write_text(dir.path("scene.json"), scene("flat.brt"));
  ASSERT_EQ(
      compress("transfer " + dir.path("scene.json") + " --bounces 0 --srbf 42 --directions 512 -o " + dir.path("t.brt"))
          .exit_code,
      0);
  const std::string assets = " --mode brt --transfer " + dir.path("t.brt") + " --lighting " + dir.path("light.brt") +
                             " --spp 1 -o " + dir.path("out.exr");
  auto refused = [&](const std::string& scene_text, const std::string& expected) {
    test::write_text(dir.path("other.json"), scene_text);
    const test::CommandRun r = render(dir.path("other.json") + assets);
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir.path("out.exr")));
  };
  write_obj(ground_plane(2, 6), dir.path("plane.obj"), {});  // another mesh under the same name
  refused(scene("flat.brt"), "t.brt: object 'plane': the transfer was made for another mesh (81 vertices");
  write_obj(ground_plane(2, 8), dir.path("plane.obj"), {});
  refused(scene("bumpy.brt"), "t.brt: object 'plane': the transfer was made for another material");
  std::string other_tile = scene("flat.brt");
  other_tile.replace(other_tile.find("\"tile_size\": 0.5"), 16, "\"tile_size\": 0.25");
  refused(other_tile, "t.brt: object 'plane': the transfer was made with tile_size 0.5, the material has 0.25");
  const test::CommandRun r = render(dir.path("scene.json") + " --mode brt --spp 1 -o " + dir.path("out.exr"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--mode brt needs a transfer"), std::string::npos) << r.output;
  // A bi-scale scene renders in brt mode by default: without its assets that is an error
  // naming the way out; with the scene's "brt" key it renders the same image as the options.
  const test::CommandRun by_default = render(dir.path("scene.json") + " --spp 1 -o " + dir.path("out.exr"));
  EXPECT_NE(by_default.exit_code, 0);
  EXPECT_NE(by_default.output.find("has bi_scale materials, which render in --mode brt by default"), std::string::npos)
      << by_default.output;
  EXPECT_NE(by_default.output.find("or --mode ground-truth or path"), std::string::npos) << by_default.output;
  const test::CommandRun good = render(dir.path("scene.json") + assets);
  EXPECT_EQ(good.exit_code, 0) << good.output;
  nlohmann::json keyed = nlohmann::json::parse(scene("flat.brt"));
  keyed["brt"] = {{"transfer", "t.brt"}, {"lighting", "light.brt"}};
  test::write_text(dir.path("keyed.json"), keyed.dump());
  const test::CommandRun from_key = render(dir.path("keyed.json") + " --spp 1 -o " + dir.path("from_key.exr"));
  ASSERT_EQ(from_key.exit_code, 0) << from_key.output;
  EXPECT_EQ(read_image(dir.path("from_key.exr")).rgb, read_image(dir.path("out.exr")).rgb);
  std::ifstream sidecar(dir.path("from_key.json"));
  EXPECT_EQ(nlohmann::json::parse(sidecar)["mode"], "brt");
}

// Everything else a transfer depends on is checked too, each refusal naming what differs:
// the uvs (scaled on the same positions), the normals, a Lambert albedo, a moved object,
// an object removed from the scene or added to it. The environment's scale scales BRT's
// lighting as it scales the map, and a lighting asset fitted to another map than the
// scene's is used with a warning naming both.
TEST_F(BrtMode, RefusesATransferOfAnotherSceneNamingWhatDiffers) {
  write_flat_height();
  make_material(dir.path("flat.exr"), "flat");
  write_obj(uv_sphere(0.3, 12, 6), dir.path("ball.obj"), {});
  auto two = [&](const std::string& ball, const std::string& extra = "",
                 const std::string& environment = R"({"color": [0, 0, 0]})") {
    return R"({"camera": {"eye": [0.2, 2.5, 0.3], "look_at": [0, 0, 0], "fov": 30, "resolution": [24, 24]},
      "environment": )" +
           environment + R"(,
      "materials": {"tile": {"type": "bi_scale", "asset": "flat.brt", "tile_size": 0.5},
                    "white": {"type": "lambert", "albedo": [0.6, 0.6, 0.6]}, "lamp": {"type": "emitter"}},
      "objects": [{"name": "plane", "mesh": "plane.obj", "material": "tile"})" +
           (ball.empty() ? "" : ", " + ball) + extra + "]}";
  };
  const std::string ball =
      R"({"name": "ball", "mesh": "ball.obj", "material": "white", "transform": {"translate": [0, 0.5, 0]}})";
  test::write_text(dir.path("scene.json"), two(ball));
  ASSERT_EQ(
      compress("transfer " + dir.path("scene.json") + " --bounces 0 --srbf 42 --directions 512 -o " + dir.path("t.brt"))
          .exit_code,
      0);
  const std::string assets = " --mode brt --transfer " + dir.path("t.brt") + " --lighting " + dir.path("light.brt") +
                             " --spp 1 -o " + dir.path("out.exr");
  auto refused = [&](const std::string& scene_text, const std::string& expected) {
    test::write_text(dir.path("other.json"), scene_text);
    const test::CommandRun r = render(dir.path("other.json") + assets);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir.path("out.exr")));
  };
  auto replaced = [&](std::string text, const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  refused(replaced(two(ball), "[0.6, 0.6, 0.6]", "[0.6, 0.6, 0.5]"),
          "t.brt: object 'ball': the transfer was made with Lambert albedo [0.6, 0.6, 0.6], the scene gives it [0.6, "
          "0.6, 0.5]");
  refused(two(replaced(ball, "[0, 0.5, 0]", "[0, 0.6, 0]")), "object 'ball': the transfer was made for another mesh");
  refused(two(replaced(ball, "\"material\"", "\"smooth_normals\": true, \"material\"")),
          "object 'ball': the transfer was made with other normals");
  refused(two(""), "t.brt: the transfer has object 'ball', which the scene does not");
  refused(two(ball, R"(, {"name": "extra", "mesh": "ball.obj", "material": "white"})"),
          "t.brt: the scene has object 'extra', which the transfer was not made with");
  TriangleMesh stretched = ground_plane(2, 8);
  for (float& uv : stretched.uvs) uv *= 2;
  write_obj(stretched, dir.path("stretched.obj"), {});
  refused(replaced(two(ball), "plane.obj", "stretched.obj"), "object 'plane': the transfer was made with other uvs");

  // The environment's scale scales the lighting, as it scales the map the host shows.
  ASSERT_EQ(render(dir.path("scene.json") + assets).exit_code, 0);
  test::write_text(dir.path("brighter.json"), two(ball, "", R"({"color": [0, 0, 0], "scale": 2})"));
  const test::CommandRun bright =
      render(dir.path("brighter.json") + assets.substr(0, assets.size() - 7) + "bright.exr");
  ASSERT_EQ(bright.exit_code, 0) << bright.output;
  const Image one = read_image(dir.path("out.exr")), twice = read_image(dir.path("bright.exr"));
  double sum = 0;
  for (std::size_t i = 0; i < one.rgb.size(); ++i) {
    EXPECT_NEAR(twice.rgb[i], 2 * one.rgb[i], 1e-5 * (1 + one.rgb[i])) << i;
    sum += one.rgb[i];
  }
  EXPECT_GT(sum, 1.0);

  // A lighting fitted to one map, a scene showing another: rendered, with a warning.
  ASSERT_EQ(compress("sky -o " + dir.path("a.exr") + " --size 32 16 --sun-elevation 20").exit_code, 0);
  ASSERT_EQ(compress("sky -o " + dir.path("b.exr") + " --size 32 16 --sun-elevation 50").exit_code, 0);
  ASSERT_EQ(compress("light " + dir.path("a.exr") + " --set 42 --free 0 -o " + dir.path("la.brt")).exit_code, 0);
  const std::string lit = " --mode brt --transfer " + dir.path("t.brt") + " --lighting " + dir.path("la.brt") +
                          " --spp 1 -o " + dir.path("lit.exr");
  for (const char* map : {"a.exr", "b.exr"}) {
    test::write_text(dir.path("mapped.json"), two(ball, "", std::string(R"({"map": ")") + map + "\"}"));
    const test::CommandRun r = render(dir.path("mapped.json") + lit);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const bool warned = r.output.find("la.brt was fitted to " + dir.path("a.exr")) != std::string::npos &&
                        r.output.find("but the scene's environment map is " + dir.path("b.exr")) != std::string::npos;
    EXPECT_EQ(warned, std::string(map) == "b.exr") << r.output;
  }
}

// Relighting without a new precompute: the lighting turned by --rotate-y, the last of two
// --light-orbit frames (relit by the ABI 1.1 begin_frame) and a lighting asset whose lobes
// were turned before it was written all give the same image.
TEST_F(BrtMode, TurningTheEnvironmentEqualsLightingFromATurnedMap) {
  make_material("--procedural roughhole --param radius=0.3", "holes");
  test::write_text(dir.path("scene.json"), scene("holes.brt", "[0.8, 1.6, 0.9]"));
  ASSERT_EQ(compress("transfer " + dir.path("scene.json") + " --bounces 0 --srbf 162 --directions 2048 -o " +
                     dir.path("t.brt"))
                .exit_code,
            0);
  LightingAsset turned;
  turned.basis = LobeBasis::Free;
  turned.lobes = rotated(light, Rotation::axis_angle({0, 1, 0}, 40 * kPi / 180));
  write_lighting_asset(dir.path("turned.brt"), turned, make_provenance(0, nullptr, {}));
  const std::string common = dir.path("scene.json") + " --mode brt --transfer " + dir.path("t.brt") + " --spp 1";
  const test::CommandRun a = render(common + " --lighting " + dir.path("turned.brt") + " -o " + dir.path("a.exr"));
  const test::CommandRun b =
      render(common + " --lighting " + dir.path("light.brt") + " --rotate-y 40 -o " + dir.path("b.exr"));
  const test::CommandRun c =
      test::run_command(std::string(BRT_RENDER) + " " + common + " --lighting " + dir.path("light.brt") +
                        " --frames 2 --light-orbit 80 -o " + dir.path("c.exr"));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_EQ(b.exit_code, 0) << b.output;
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_NE(c.output.find("2 frames, "), std::string::npos) << c.output;
  const Image ia = read_image(dir.path("a.exr")), ib = read_image(dir.path("b.exr")),
              ic = read_image(dir.path("c.exr"));
  double peak = 0, ab = 0, ac = 0;
  for (std::size_t i = 0; i < ia.rgb.size(); ++i) {
    peak = std::max(peak, double(ia.rgb[i]));
    ab = std::max(ab, std::fabs(double(ia.rgb[i]) - ib.rgb[i]));
    ac = std::max(ac, std::fabs(double(ia.rgb[i]) - ic.rgb[i]));
  }
  EXPECT_GT(peak, 0.1);
  EXPECT_LT(ab, 1e-4 * peak);
  EXPECT_LT(ac, 1e-4 * peak);
  // Not the unturned lighting (the test would pass with rotation ignored otherwise).
  const test::CommandRun d = render(common + " --lighting " + dir.path("light.brt") + " -o " + dir.path("d.exr"));
  ASSERT_EQ(d.exit_code, 0) << d.output;
  const Image id = read_image(dir.path("d.exr"));
  double ad = 0;
  for (std::size_t i = 0; i < ia.rgb.size(); ++i) ad = std::max(ad, std::fabs(double(ia.rgb[i]) - id.rgb[i]));
  EXPECT_GT(ad, 0.05 * peak);
}

// Bi-scale path tracing (--mode path: the plugin as a surface model, ABI 1.2): the flat
// tile's plane, lit by a sky colour and a sun, against the host's own Lambert plane of the
// tile's albedo, per pixel: within 4 sigma of both renders plus 2 % (the BTF's light side
// interpolated between 73 directions; measured 1 % for BRT above). Seen from above and lit
// from above, and seen and lit from below: the back side is the tile mirrored through the
// surface (the flat tile's mirror image is itself), not black; a material tabulated on both
// sides (bonn162) is looked up there as it is, and the sun on the far side does not shine
// through the opaque tile.
TEST_F(BrtMode, PathModeOfAFlatTileIsTheHostsLambertPlaneOnBothSides) {
  write_flat_height();
  make_material(dir.path("flat.exr"), "flat", "icosa:2");
  make_material(dir.path("flat.exr"), "flat2", "bonn162");
  for (const std::string material : {"flat", "flat2"})
    for (const std::string side : {"", "-"}) {  // the sign of y for the eye and the sun
      auto lit = [&](const std::string& material) {
        return R"({"camera": {"eye": [0.2, )" + side + R"(2.5, 0.3], "look_at": [0, 0, 0], "fov": 30,
        "resolution": [16, 16]}, "environment": {"color": [0.4, 0.5, 0.6]},
        "lights": [{"type": "directional", "direction": [0.4, )" +
               side + R"(1, 0.2], "irradiance": [3, 3, 3]}],
        "materials": {"tile": )" +
               material + R"(},
        "objects": [{"name": "plane", "mesh": "plane.obj", "material": "tile"}]})";
      };
      test::write_text(dir.path("path.json"),
                       lit(R"({"type": "bi_scale", "asset": ")" + material + R"(.brt", "tile_size": 0.5})"));
      test::write_text(dir.path("host.json"), lit(R"({"type": "lambert", "albedo": [0.8, 0.8, 0.8]})"));
      const test::CommandRun a = render(dir.path("path.json") + " --mode path --spp 64 -o " + dir.path("a.exr") +
                                        " --variance " + dir.path("va.exr"));
      const test::CommandRun b =
          render(dir.path("host.json") + " --spp 64 -o " + dir.path("b.exr") + " --variance " + dir.path("vb.exr"));
      ASSERT_EQ(a.exit_code, 0) << a.output;
      ASSERT_EQ(b.exit_code, 0) << b.output;
      const Image ia = read_image(dir.path("a.exr")), ib = read_image(dir.path("b.exr"));
      const Image va = read_image(dir.path("va.exr")), vb = read_image(dir.path("vb.exr"));
      double largest = 0;
      for (std::size_t i = 0; i < ia.rgb.size(); ++i) {
        const double d = std::fabs(double(ia.rgb[i]) - ib.rgb[i]);
        const double allowed = 4 * std::sqrt(double(va.rgb[i]) + vb.rgb[i]) + 0.02 * ib.rgb[i];
        ASSERT_LT(d, allowed) << material << ", side " << side << "1, value " << i << ": path " << ia.rgb[i]
                              << ", host " << ib.rgb[i];
        largest = std::max(largest, double(ib.rgb[i]));
      }
      EXPECT_GT(largest, 0.5) << material << ", side " << side << "1";  // lit
    }
}

// One object with two bi-scale materials (`regions`: the plane's usemtl groups x < 0 and
// x > 0, flat tiles of albedo 0.8 and 0.4): its transfer, the plugin and the ground truth
// treat each region as an object of its own, so every pixel is that of the same plane made
// whole of the one material or of the other (the plane has no self-shadowing to change
// between them), and each material covers a good part of the image. BRT at 1 spp: every
// pixel within 1 %; the ground truth (16 spp under a constant sky): within 3 % but for the
// pixels straddling the boundary.
TEST_F(BrtMode, RegionsOfOneObjectShadeAsTheirOwnMaterials) {
  write_flat_height();
  make_material(dir.path("flat.exr"), "bright", "icosa:2");
  make_material(dir.path("flat.exr") + " --albedo 0.4", "dim", "icosa:2");
  const TriangleMesh plane = ground_plane(2, 8);
  std::string obj = "mtllib halves.mtl\n", faces[2];
  for (std::size_t v = 0; v < plane.vertex_count(); ++v)
    obj += "v " + std::to_string(plane.positions[3 * v]) + " " + std::to_string(plane.positions[3 * v + 1]) + " " +
           std::to_string(plane.positions[3 * v + 2]) + "\nvt " + std::to_string(plane.uvs[2 * v]) + " " +
           std::to_string(plane.uvs[2 * v + 1]) + "\n";
  for (std::size_t t = 0; t < plane.triangle_count(); ++t) {
    const std::uint32_t* i = &plane.indices[3 * t];
    const double x = plane.position(i[0]).x + plane.position(i[1]).x + plane.position(i[2]).x;
    std::string& f = faces[x < 0 ? 0 : 1];
    f += "f";
    for (int k = 0; k < 3; ++k) f += " " + std::to_string(i[k] + 1) + "/" + std::to_string(i[k] + 1);
    f += "\n";
  }
  test::write_text(dir.path("halves.obj"), obj + "usemtl left\n" + faces[0] + "usemtl right\n" + faces[1]);
  test::write_text(dir.path("halves.mtl"), "newmtl left\nnewmtl right\n");
  auto write_scene = [&](const std::string& name, const std::string& object, const std::string& sky) {
    test::write_text(dir.path(name + ".json"), R"({"camera": {"eye": [0.2, 2.5, 0.3], "look_at": [0, 0, 0], "fov": 30,
      "resolution": [32, 32]}, "environment": {"color": )" + sky + R"(},
      "materials": {"a": {"type": "bi_scale", "asset": "bright.brt", "tile_size": 0.5},
                    "b": {"type": "bi_scale", "asset": "dim.brt", "tile_size": 0.5}},
      "objects": [)" + object + "]}");
  };
  for (const bool truth : {false, true}) {
    const std::string sky = truth ? "[0.5, 0.5, 0.5]" : "[0, 0, 0]";
    write_scene("two", R"({"name": "plane", "mesh": "halves.obj", "regions": {"left": "a", "right": "b"}})", sky);
    write_scene("all_a", R"({"name": "plane", "mesh": "plane.obj", "material": "a"})", sky);
    write_scene("all_b", R"({"name": "plane", "mesh": "plane.obj", "material": "b"})", sky);
    for (const std::string name : {"two", "all_a", "all_b"}) {
      std::string options = " --mode ground-truth --spp 16";
      if (!truth) {
        const test::CommandRun t = compress("transfer " + dir.path(name + ".json") + " --bounces 0 -o " +
                                            dir.path(name + ".brt"));
        ASSERT_EQ(t.exit_code, 0) << t.output;
        options = " --mode brt --spp 1 --transfer " + dir.path(name + ".brt") + " --lighting " + dir.path("light.brt");
      }
      const test::CommandRun r = render(dir.path(name + ".json") + options + " -o " + dir.path(name + "_image.exr"));
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    const Image two = read_image(dir.path("two_image.exr")), a = read_image(dir.path("all_a_image.exr")),
                b = read_image(dir.path("all_b_image.exr"));
    const double tolerance = truth ? 0.03 : 0.01;
    std::size_t as_a = 0, as_b = 0;
    for (std::size_t p = 0; p < two.rgb.size() / 3; ++p) {
      auto matches = [&](const Image& whole) {
        bool all = true;
        for (int c = 0; c < 3; ++c)
          all = all && std::fabs(two.rgb[3 * p + c] - whole.rgb[3 * p + c]) <= tolerance * whole.rgb[3 * p + c];
        return all;
      };
      ASSERT_GT(a.rgb[3 * p], 1.6 * b.rgb[3 * p]) << "pixel " << p;  // the materials differ there
      as_a += matches(a), as_b += matches(b);
    }
    const std::size_t pixels = two.rgb.size() / 3, boundary = truth ? 2 * 32 : 0;
    std::printf("%s: %zu pixels as material a, %zu as b, of %zu\n", truth ? "ground truth" : "brt", as_a, as_b, pixels);
    EXPECT_GE(as_a + as_b + boundary, pixels) << (truth ? "ground truth" : "brt");
    EXPECT_GT(as_a, pixels / 4);
    EXPECT_GT(as_b, pixels / 4);
  }
}

// BRT against bi-scale path tracing, direct light only, on a convex object (a ball with
// the flat tile, so the transfer sees no occlusion but its own horizon): the host's
// environment is the lighting's lobes drawn into a lat-long map, so both renders see the
// same light. The transfer is kept whole (one cluster of full rank: compression error
// ~1e-7), so what is left is the SRBF projection and the per-vertex interpolation. Per
// pixel within 4 sigma of both renders plus the transfer's reported errors (of the peak:
// they are L2 figures over the sphere); measured 4e-4 of the peak against 0.12 allowed.
TEST_F(BrtMode, BrtAgreesWithPathTracingOnAConvexObject) {
  write_flat_height();
  make_material(dir.path("flat.exr"), "flat", "icosa:2");
  write_obj(uv_sphere(0.5, 32, 16), dir.path("ball.obj"), {});
  write_image(render_latlong_average(light, 1024, 512), dir.path("env.exr"));
  test::write_text(dir.path("scene.json"), R"({"camera": {"eye": [0.3, 0.8, 2.2], "look_at": [0, 0, 0], "fov": 30,
      "resolution": [32, 32]}, "environment": {"map": "env.exr"},
      "materials": {"tile": {"type": "bi_scale", "asset": "flat.brt", "tile_size": 0.25}},
      "objects": [{"name": "ball", "mesh": "ball.obj", "material": "tile"}], "integrator": {"max_depth": 2}})");
  const test::CommandRun t = compress("transfer " + dir.path("scene.json") +
                                      " --bounces 0 --clusters 1 --ranks 642,559 -o " + dir.path("t.brt"));
  ASSERT_EQ(t.exit_code, 0) << t.output;
  const test::CommandRun a = render(dir.path("scene.json") + " --mode path --spp 256 -o " + dir.path("path.exr") +
                                    " --variance " + dir.path("var.exr"));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const test::CommandRun b =
      render(dir.path("scene.json") + " --mode brt --transfer " + dir.path("t.brt") + " --lighting " +
             dir.path("light.brt") + " --spp 256 -o " + dir.path("brt.exr") + " --variance " + dir.path("brt_var.exr"));
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const TransferAsset transfer = read_transfer_asset(dir.path("t.brt"));
  const double reported = transfer.objects[0].projection_error + transfer.objects[0].compression_error;
  // The same seed: both renders take the same sub-pixel positions, so silhouette pixels
  // are covered alike.
  const Image path = read_image(dir.path("path.exr")), var = read_image(dir.path("var.exr")),
              brt = read_image(dir.path("brt.exr")), brt_var = read_image(dir.path("brt_var.exr"));
  double peak = 0, worst = 0;
  for (float v : path.rgb) peak = std::max(peak, double(v));
  int ball = 0;
  for (std::size_t i = 0; i < path.rgb.size(); ++i) {
    if (brt.rgb[i] == 0 && path.rgb[i] < 0.02 * peak) continue;  // background: black lobes
    ++ball;
    const double d = std::fabs(double(brt.rgb[i]) - path.rgb[i]) - 4 * std::sqrt(double(var.rgb[i]) + brt_var.rgb[i]);
    worst = std::max(worst, d / peak);
  }
  std::printf("convex ball: worst |BRT - path| beyond 4 sigma %.4f of the peak; reported errors %.4f\n", worst,
              reported);
  EXPECT_GT(ball, 300);
  EXPECT_LT(worst, reported);
}

// With bounces: the flat ball on a bright Lambert ground, so the ball's underside is lit
// mostly by the ground and the ground under it is shaded by the ball. BRT with two bounce
// orders against bi-scale path tracing of the same orders (max_depth 4: camera, first
// hit, two bounces, the light). The documented bound (README, "Bi-scale objects: BRT"): beyond
// 4 sigma, per pixel, the transfer's reported errors of the peak plus a quarter of the
// bounce orders' own radiance there (BRT with bounces minus BRT without), for the bounce
// orders' quadrature (lattice directions) and their hits' per-vertex interpolation. And
// where the bounce orders are over a third of a pixel, BRT must be within a quarter of
// their mean with them and off by three quarters without them, or the test saw no bounces.
TEST_F(BrtMode, BrtWithBouncesAgreesWithPathTracingWithinTheDocumentedBound) {
  write_flat_height();
  make_material(dir.path("flat.exr"), "flat", "icosa:2");
  write_obj(uv_sphere(0.4, 20, 10), dir.path("ball.obj"), {});  // 182 vertices: kept whole
  write_obj(ground_plane(3, 16), dir.path("ground.obj"), {});
  write_image(render_latlong_average(light, 1024, 512), dir.path("env.exr"));
  test::write_text(dir.path("scene.json"), R"({"camera": {"eye": [0.5, 0.9, 2.4], "look_at": [0, 0.35, 0], "fov": 40,
      "resolution": [32, 32]}, "environment": {"map": "env.exr"},
      "materials": {"tile": {"type": "bi_scale", "asset": "flat.brt", "tile_size": 0.25},
                    "ground": {"type": "lambert", "albedo": [0.8, 0.8, 0.8]}},
      "objects": [{"name": "ball", "mesh": "ball.obj", "material": "tile", "transform": {"translate": [0, 0.41, 0]}},
                  {"name": "ground", "mesh": "ground.obj", "material": "ground"}],
      "integrator": {"max_depth": 4, "rr_depth": 8}})");
  auto transfer = [&](int bounces, const std::string& name) {
    const test::CommandRun t = compress("transfer " + dir.path("scene.json") + " --bounces " + std::to_string(bounces) +
                                        " --clusters 1 --ranks 256,182 -o " + dir.path(name));
    EXPECT_EQ(t.exit_code, 0) << t.output;
  };
  transfer(2, "t2.brt");
  transfer(0, "t0.brt");
  auto brt_render = [&](const std::string& t, const std::string& out) {
    const test::CommandRun b =
        render(dir.path("scene.json") + " --mode brt --transfer " + dir.path(t) + " --lighting " +
               dir.path("light.brt") + " --spp 64 -o " + dir.path(out) + " --variance " + dir.path("var_" + out));
    EXPECT_EQ(b.exit_code, 0) << b.output;
  };
  brt_render("t2.brt", "brt2.exr");
  brt_render("t0.brt", "brt0.exr");
  const test::CommandRun a = render(dir.path("scene.json") + " --mode path --spp 512 -o " + dir.path("path.exr") +
                                    " --variance " + dir.path("var.exr"));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  double reported = 0;
  for (const TransferObjectAsset& o : read_transfer_asset(dir.path("t2.brt")).objects)
    reported = std::max(reported, o.projection_error + o.compression_error);
  const Image path = read_image(dir.path("path.exr")), var = read_image(dir.path("var.exr")),
              brt2 = read_image(dir.path("brt2.exr")), brt0 = read_image(dir.path("brt0.exr")),
              brt_var = read_image(dir.path("var_brt2.exr"));
  double peak = 0;
  for (float v : path.rgb) peak = std::max(peak, double(v));
  // Per pixel against the bound; where the bounce orders are over a third of the pixel,
  // the mean differences with and without them against the bounce orders' mean.
  int failed = 0, lit = 0, indirect = 0;
  double worst = 0, bounce_sum = 0, with_sum = 0, without_sum = 0;
  for (std::size_t i = 0; i < path.rgb.size(); ++i) {
    if (brt2.rgb[i] == 0 && path.rgb[i] < 0.02 * peak) continue;  // background: black lobes
    ++lit;
    const double bounce = std::max(0.0, double(brt2.rgb[i]) - brt0.rgb[i]);
    const double allowed = reported * peak + 0.25 * bounce + 4 * std::sqrt(double(var.rgb[i]) + brt_var.rgb[i]);
    const double excess = std::fabs(double(brt2.rgb[i]) - path.rgb[i]) - allowed;
    failed += excess > 0;
    worst = std::max(worst, excess / peak);
    if (bounce > brt2.rgb[i] / 3.0) {
      ++indirect;
      bounce_sum += bounce;
      with_sum += std::fabs(double(brt2.rgb[i]) - path.rgb[i]);
      without_sum += std::fabs(double(brt0.rgb[i]) - path.rgb[i]);
    }
  }
  std::printf(
      "ball on ground, %d lit values (reported errors %.4f): beyond the bound %d, worst %.4f of the peak; "
      "%d values over a third indirect: mean |BRT - path| %.3f of the bounce orders' mean with them, %.3f "
      "without\n",
      lit, reported, failed, worst, indirect, with_sum / bounce_sum, without_sum / bounce_sum);
  EXPECT_GT(lit, 1500);
  EXPECT_EQ(failed, 0);
  EXPECT_GT(indirect, 200);
  EXPECT_LT(with_sum, 0.25 * bounce_sum);
  EXPECT_GT(without_sum, 0.75 * bounce_sum);
}

// A ball's shadow under a low sun (brt-compress sky, the sun a few pixels of the map): the
// transfer's 17-degree lobes smear it, the sharp lights trace it. Two ground truths at
// other seeds give the noise-free error per region (brt-render --reference twice): in the
// ground's shadow BRT with sharp lights and the indirect transfer must keep the mean within
// 5 % and have under half the transfer's error there (measured: 0.065 against 0.255, both
// means within 2 %: the smeared shadow is too light at its core and too dark at its rim).
TEST_F(BrtMode, SharpLightsCastTheSunsShadowAsTheGroundTruthDoes) {
  write_flat_height();
  make_material(dir.path("flat.exr"), "flat", "icosa:2");
  write_obj(uv_sphere(0.3, 24, 12), dir.path("ball.obj"), {});
  write_obj(graded_ground_plane(20, 2, 40), dir.path("ground.obj"), {});
  ASSERT_EQ(compress("sky -o " + dir.path("sky.exr") +
                     " --size 256 128 --sun-elevation 15 --sun-azimuth 250 --sun-radius 1")
                .exit_code,
            0);
  const test::CommandRun fit = compress("light " + dir.path("sky.exr") + " -o " + dir.path("sky.brt"));
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  test::write_text(dir.path("scene.json"), R"({"camera": {"eye": [0.9, 1.3, 2.4], "look_at": [0, 0, -0.3], "fov": 40,
      "resolution": [48, 48]}, "environment": {"map": "sky.exr"},
      "materials": {"tile": {"type": "bi_scale", "asset": "flat.brt", "tile_size": 0.25},
                    "ground": {"type": "lambert", "albedo": [0.5, 0.5, 0.5]}},
      "objects": [{"name": "ball", "mesh": "ball.obj", "material": "tile", "transform": {"translate": [0, 0.32, 0]}},
                  {"name": "ground", "mesh": "ground.obj", "material": "ground"}],
      "integrator": {"max_depth": 3}})");
  const test::CommandRun t = compress("transfer " + dir.path("scene.json") + " --bounces 1 -o " + dir.path("t.brt") +
                                      " --indirect " + dir.path("ti.brt"));
  ASSERT_EQ(t.exit_code, 0) << t.output;
  EXPECT_EQ(read_transfer_asset(dir.path("ti.brt")).first_order, 1);
  for (const char* seed : {"1", "2"})
    ASSERT_EQ(render(dir.path("scene.json") + " --mode ground-truth --spp 256 --seed " + seed + " -o " +
                     dir.path(std::string("gt") + seed + ".exr"))
                  .exit_code,
              0);
  const std::string references = " --reference " + dir.path("gt1.exr") + " --reference " + dir.path("gt2.exr");
  auto shadow = [&](const std::string& name, const std::string& options) {
    const test::CommandRun r = render(dir.path("scene.json") + " --mode brt --transfer " + dir.path("t.brt") +
                                      " --lighting " + dir.path("sky.brt") + " --spp 16 --seed 3 -o " +
                                      dir.path(name + ".exr") + references + options);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(dir.path(name + ".json"));
    return nlohmann::json::parse(in)["error"]["regions"]["shadow"];
  };
  const nlohmann::json smooth = shadow("transfer", ""),
                       sharp = shadow("sharp", " --sharp-lights 4 --indirect-transfer " + dir.path("ti.brt"));
  const double smooth_error = smooth["noise_free"]["relative"], sharp_error = sharp["noise_free"]["relative"];
  std::printf("shadow (%d pixels): transfer only %.4f (mean ratio %.3f), sharp lights %.4f (%.3f)\n",
              smooth["pixels"].get<int>(), smooth_error, smooth["mean_ratio"].get<double>(), sharp_error,
              sharp["mean_ratio"].get<double>());
  EXPECT_GT(smooth["pixels"].get<int>(), 30);
  EXPECT_NEAR(sharp["mean_ratio"].get<double>(), 1.0, 0.05);
  EXPECT_LT(sharp_error, 0.5 * smooth_error);
  // The two files are not interchangeable: each is refused in the other's place, naming it.
  const std::string lighting = " --mode brt --lighting " + dir.path("sky.brt") + " --spp 1 -o " + dir.path("x.exr");
  const test::CommandRun swapped = render(dir.path("scene.json") + lighting + " --transfer " + dir.path("ti.brt"));
  EXPECT_NE(swapped.exit_code, 0);
  EXPECT_NE(swapped.output.find("ti.brt: a transfer of the bounces only"), std::string::npos) << swapped.output;
  const test::CommandRun whole = render(dir.path("scene.json") + lighting + " --transfer " + dir.path("t.brt") +
                                        " --sharp-lights 4 --indirect-transfer " + dir.path("t.brt"));
  EXPECT_NE(whole.exit_code, 0);
  EXPECT_NE(whole.output.find("t.brt: expected the bounces only"), std::string::npos) << whole.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path("x.exr")));
}

}  // namespace
}  // namespace brt
