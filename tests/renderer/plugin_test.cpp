// The shading-plugin ABI end to end with the test plugins in tests/plugins: a cut-out
// checkerboard makes holes for camera rays and for shadow rays; bad plugins are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "core/math/constants.h"
#include "renderer/plugin_host/plugin_host.h"
#include "renderer/render/camera_rays.h"
#include "tests/renderer/render_helpers.h"
#include "tests/support/error_of.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

const std::vector<std::string> kPluginPath = {TEST_PLUGIN_DIR};

class Plugin : public testing::Test {
 protected:
  test::TempDir dir;
  void SetUp() override {
    test::write_quad_obj(dir.path("checker.obj"), 1, 1);
    test::write_quad_obj(dir.path("ground.obj"), 20, 0);
  }
  // Checker plane (4x4 squares of 0.5) at y = 1 over the ground; light straight down.
  std::string scene(const std::string& camera) {
    return R"({"camera": )" + camera + R"(,
      "lights": [{"type": "directional", "direction": [0, 1, 0], "irradiance": [3.14159265358979, 3.14159265358979, 3.14159265358979]}],
      "materials": {"checker": {"type": "plugin", "plugin": "test_checker", "parameters": {"color": [0.25, 0.5, 0.75], "checks": 4}},
                    "ground": {"type": "lambert", "albedo": [1, 1, 1]}},
      "objects": [{"name": "checker", "mesh": "checker.obj", "material": "checker"},
                  {"name": "ground", "mesh": "ground.obj", "material": "ground"}],
      "integrator": {"max_depth": 2}})";
  }
};

bool is_plugin_colour(Rgb v) { return std::fabs(v.r - 0.25) < 1e-6 && std::fabs(v.g - 0.5) < 1e-6; }

// Seen from far above, half the checker plane is plugin colour and the other half shows
// the ground through the holes, lit (radiance 1) because shadow rays pass the same holes.
// The view spans the plane exactly, so each square covers 8x8 whole pixels.
TEST_F(Plugin, RejectedHitsAreHolesForCameraRays) {
  const RenderResult r = test::render_text(
      scene(
          R"({"eye": [0, 1000, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 0.114591559, "resolution": [32, 32]})"),
      dir.path(""), {4, 1, true, kPluginPath});
  int plugin = 0, lit = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const Rgb v = r.mean.at(x, y);
      if (is_plugin_colour(v))
        ++plugin;
      else if (v.r > 0.98)
        ++lit;  // 1 direct, plus what the plane's underside sends back
    }
  EXPECT_NEAR(plugin, 512, 16);
  // A few samples may straddle a square's edge (perspective makes squares 0.1 % smaller).
  EXPECT_GE(plugin + lit, 32 * 32 - 4) << "every pixel is the plugin colour or lit ground";
}

// From below the plane, the ground under it is lit in a checkerboard: shadow rays see the
// holes too. (Were shadow rays blind to the filter, it would be all dark.)
TEST_F(Plugin, RejectedHitsAreHolesForShadowRays) {
  const RenderResult r =
      test::render_text(scene(R"({"eye": [0, 0.5, 2.5], "look_at": [0, 0, 0], "fov": 60, "resolution": [48, 48]})"),
                        dir.path(""), {4, 2, true, kPluginPath});
  Camera cam;
  cam.eye = {0, 0.5, 2.5};
  cam.fov_degrees = 60;
  cam.width = cam.height = 48;
  const CameraRays rays(cam);
  int lit = 0, dark = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 48; ++x) {
      const Vec3 d = rays.direction(x + 0.5, y + 0.5);
      if (d.y >= 0) continue;
      const Vec3 q = cam.eye + (-cam.eye.y / d.y) * d;
      if (std::fabs(q.x) > 0.9 || std::fabs(q.z) > 0.9) continue;  // ground not under the plane
      const double v = r.mean.at(x, y).r;
      if (v > 0.99)
        ++lit;  // direct light 1 (+ light from the plane's underside)
      else if (v < 0.5)
        ++dark;  // only light from the underside
    }
  ASSERT_GT(lit + dark, 150);
  EXPECT_GT(lit, (lit + dark) / 3);
  EXPECT_GT(dark, (lit + dark) / 3);
}

// Visibility anti-aliasing's layers (ABI 1.3): a camera ray continued behind a partly
// covering surface reports its distance from the camera, so the footprint behind grows as
// it does in front. Two half-covering planes at distances 2 and 3 below the camera, a
// black environment: each pixel is 0.5 x 2 + 0.25 x 3 = 1.75 times 1/cos of its ray's
// tilt (0.25 x 1, the segment behind the first plane, would give 1.25).
TEST(PluginLayers, DistanceBehindAPartlyCoveringSurfaceIsFromTheCamera) {
  test::TempDir dir;
  test::write_quad_obj(dir.path("near.obj"), 10, 0);
  test::write_quad_obj(dir.path("far.obj"), 10, -1);
  const RenderResult r = test::render_text(
      R"({"camera": {"eye": [0, 2, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 10, "resolution": [8, 8]},
          "materials": {"half": {"type": "plugin", "plugin": "test_layers", "parameters": {}}},
          "objects": [{"name": "near", "mesh": "near.obj", "material": "half"},
                      {"name": "far", "mesh": "far.obj", "material": "half"}],
          "integrator": {"max_depth": 2}})",
      dir.path(""), {4, 1, true, kPluginPath});
  const double widest = 1 / std::cos(std::sqrt(2.0) * 5 * kPi / 180);  // 1/cos at the image's corners
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const double v = r.mean.at(x, y).g;
      EXPECT_GE(v, 1.75 * (1 - 1e-4)) << x << " " << y;
      EXPECT_LE(v, 1.75 * widest * (1 + 1e-4)) << x << " " << y;
    }
}

// ABI 1.4 accept_needs and 1.5 shade_needs: the host keeps to what a plugin declares its
// accept_hit and its shade read. The test plugin keeps a hit, and shades it 1, only when
// the host did (see tests/plugins/needs_plugin.cpp), so each declaration's plane renders 1
// at every pixel (a black environment) only if the host never asked about a mesh declared
// to keep every hit, left position and normal 0 when only uv was asked for, and filled all
// three when all were.
TEST(PluginNeeds, TheHostFillsAndAsksOnlyWhatThePluginDeclares) {
  test::TempDir dir;
  test::write_quad_obj(dir.path("plane.obj"), 10, 0.5);
  for (const std::string needs : {"keeps", "uv", "all"})
    for (const std::string shade : {"uv", "all"}) {
      const RenderResult r = test::render_text(
          R"({"camera": {"eye": [0, 3, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 20, "resolution": [8, 8]},
              "materials": {"m": {"type": "plugin", "plugin": "test_needs",
                                  "parameters": {"needs": ")" +
              needs + R"(", "shade": ")" + shade + R"("}}},
              "objects": [{"name": "plane", "mesh": "plane.obj", "material": "m"}],
              "integrator": {"max_depth": 2}})",
          dir.path(""), {1, 1, true, kPluginPath});
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) ASSERT_EQ(r.mean.at(x, y).r, 1.0f) << needs << " " << shade << " " << x << " " << y;
    }
}

// A camera packet's hits on a surface whose plugin shades it from the uv alone are
// partial; complete() makes each the record intersect() gives for the same ray, field by
// field (what trace_path goes on from when the path does not end there).
TEST(PluginNeeds, CompletedPartialCameraHitsAreIntersectsRecords) {
  test::TempDir dir;
  test::write_quad_obj(dir.path("plane.obj"), 10, 0.5);
  const Scene scene = parse_scene(
      R"({"camera": {"eye": [0.2, 3, 0.1], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 40, "resolution": [8, 1]},
          "materials": {"m": {"type": "plugin", "plugin": "test_needs", "parameters": {"shade": "uv"}}},
          "objects": [{"name": "plane", "mesh": "plane.obj", "material": "m"}]})",
      "test.json", dir.path(""));
  const RenderScene geometry(scene, kPluginPath);
  const CameraRays camera(scene.camera);
  Vec3 d[8];
  for (int x = 0; x < 8; ++x) d[x] = camera.direction(x + 0.5, 0.5);
  bool found[8];
  SurfaceHit packet[8];
  geometry.intersect_camera_packet(camera.origin(), d, 8, found, packet);
  for (int x = 0; x < 8; ++x) {
    ASSERT_TRUE(found[x]) << x;
    EXPECT_TRUE(packet[x].partial) << x;
    EXPECT_EQ(length(packet[x].position), 0) << x;
    geometry.complete(packet[x]);
    SurfaceHit single;
    ASSERT_TRUE(geometry.intersect(camera.origin(), d[x], 1e30, BRT_RAY_CAMERA, single));
    const SurfaceHit& p = packet[x];
    EXPECT_FALSE(p.partial) << x;
    EXPECT_EQ(p.distance, single.distance) << x;
    for (const auto& [a, b] : {std::pair{p.position, single.position},
                               {p.geometric_normal, single.geometric_normal},
                               {p.shading_normal, single.shading_normal}}) {
      EXPECT_EQ(a.x, b.x) << x;
      EXPECT_EQ(a.y, b.y) << x;
      EXPECT_EQ(a.z, b.z) << x;
    }
    EXPECT_EQ(p.uv[0], single.uv[0]) << x;
    EXPECT_EQ(p.uv[1], single.uv[1]) << x;
    EXPECT_EQ(p.triangle, single.triangle) << x;
    EXPECT_EQ(p.material, single.material) << x;
  }
}

TEST(PluginHost, RefusesBadPluginsWithClearMessages) {
  const std::string abi = test::error_of([] { PluginLibrary::load("test_bad_abi", kPluginPath); });
  EXPECT_NE(abi.find("ABI 2.0"), std::string::npos) << abi;
  EXPECT_NE(abi.find("major versions must match"), std::string::npos) << abi;
  const std::string old = test::error_of([] { PluginLibrary::load("test_old_abi", kPluginPath); });
  const std::string own = std::to_string(BRT_SHADING_ABI_MAJOR) + "." + std::to_string(BRT_SHADING_ABI_MINOR);
  EXPECT_NE(old.find("built for shading ABI 0.9, this brt-render speaks ABI " + own), std::string::npos) << old;
  const std::string entry = test::error_of([] { PluginLibrary::load("test_no_entry", kPluginPath); });
  EXPECT_NE(entry.find("brt_shading_plugin_entry"), std::string::npos) << entry;
  EXPECT_NE(entry.find("undefined symbol"), std::string::npos) << "dlerror() quoted: " << entry;
  const std::string missing = test::error_of([] { PluginLibrary::load("no_such_plugin", kPluginPath); });
  EXPECT_NE(missing.find("no_such_plugin.so"), std::string::npos) << missing;
  test::TempDir dir;
  test::write_text(dir.path("fake.so"), "not a shared object");
  const std::string not_elf = test::error_of([&] { PluginLibrary::load("fake", {dir.path("")}); });
  EXPECT_NE(not_elf.find("cannot load"), std::string::npos) << not_elf;
  // Never by path: a scene must not choose which library is loaded.
  const std::string by_path = test::error_of([&] { PluginLibrary::load(dir.path("fake.so"), {dir.path("")}); });
  EXPECT_NE(by_path.find("expected a bare name"), std::string::npos) << by_path;
}

// A plane (x, z in [-5, 5], y = 0) of a test_abi_1_N plugin seen from below, a black
// background; `blocker`: a host surface one unit above it over z < 0.
RenderResult render_versioned(int minor, const std::string& parameters, bool blocker, test::TempDir& dir) {
  test::write_quad_obj(dir.path("plane.obj"), 5, 0);
  test::write_quad_obj(dir.path("blocker.obj"), 5, 1);
  const std::string objects = R"([{"name": "plane", "mesh": "plane.obj", "material": "m"})" +
                              std::string(blocker ? R"(, {"name": "blocker", "mesh": "blocker.obj", "material": "host",
                                  "transform": {"translate": [0, 0, -5]}})"
                                                  : "") +
                              "]";
  return test::render_text(
      R"({"camera": {"eye": [0, -20, 0], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov": 28.0724869, "resolution": [16, 16]},
          "materials": {"m": {"type": "plugin", "plugin": "test_abi_1_)" +
          std::to_string(minor) + R"(", "parameters": )" + parameters + R"(},
                        "host": {"type": "lambert", "albedo": [0.5, 0.5, 0.5]}},
          "objects": )" +
          objects + R"(, "integrator": {"max_depth": 2}})",
      dir.path(""), {1, 1, true, kPluginPath});
}

// The world x of a pixel's column, z of its row, on the plane (the view spans it exactly:
// tan(fov / 2) = 5 / 20).
double column_x(int x) { return -5 + 10 * (x + 0.5) / 16; }
double row_z(int y) { return 5 - 10 * (y + 0.5) / 16; }

// Every minor version of the ABI loads and renders with exactly the functions its table
// has: each field past it aborts (tests/plugins/versioned_plugin.cpp), and each function
// the host must call leaves a mark the shading shows. x < 0 is the plugin's hole (1.0
// accept_hit, or 1.6 accept_hits); 1.1 shades 1 only after begin_frame; from 1.3 on a
// camera hit covers half its pixel; 1.6 shades 1 only with the ray state its accept_hits
// wrote for the hit and sized structs.
TEST(PluginVersions, EveryMinorVersionLoadsAndIsCalledOnlyWithinItsTable) {
  for (int minor = 0; minor <= BRT_SHADING_ABI_MINOR; ++minor) {
    auto library = PluginLibrary::load("test_abi_1_" + std::to_string(minor), kPluginPath);
    EXPECT_EQ(library->table().abi_minor, minor);
    for (int m = 0; m <= BRT_SHADING_ABI_MINOR; ++m) EXPECT_EQ(library->has(m), m <= minor) << minor << " " << m;
    test::TempDir dir;
    const RenderResult r = render_versioned(minor, "{}", false, dir);
    const double covered = minor >= 3 ? 0.5 : 1;
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x)
        ASSERT_FLOAT_EQ(r.mean.at(x, y).r, column_x(x) < 0 ? 0 : covered) << "ABI 1." << minor << " " << x << " " << y;
  }
}

// ABI 1.6: filters_hits alone says a mesh needs no filter; the BRT_KEEPS_EVERY_HIT bit in
// accept_needs' answer means nothing from a 1.6 plugin (the plugin sets it the other way
// round, and the hole stays where filters_hits asks for the filter).
TEST(PluginVersions, Abi16FiltersHitsAloneDecidesWhetherAMeshIsFiltered) {
  test::TempDir dir;
  const RenderResult kept = render_versioned(6, R"({"keeps": true})", false, dir);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) ASSERT_FLOAT_EQ(kept.mean.at(x, y).r, 0.5f) << "no hole: " << x << " " << y;
}

// ABI 1.7 shade_hits: the camera rays of a packet that end on a surface covering their
// pixels are shaded in one call (the plugin's shade gives 0.4, its shade_hits 1 when given
// more than one hit), as neighbouring pixels: 8 of a row here.
TEST(PluginVersions, Abi17ShadeHitsShadesACameraPacketsHitsTogether) {
  test::TempDir dir;
  const RenderResult r = render_versioned(7, R"({"batched": true})", false, dir);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) ASSERT_FLOAT_EQ(r.mean.at(x, y).r, column_x(x) < 0 ? 0 : 1) << x << " " << y;
}

// ABI 1.6 services: the plugin's shade asks the host's occluded and intersect about a ray
// from its hit straight up; they agree with the scene (blocked by object 1 one unit up
// over z < 0, free elsewhere) at every pixel, and its log line reaches stderr naming the
// plugin and material.
TEST(PluginVersions, Abi16ServicesTraceTheHostsSceneAndLogNamingThePlugin) {
  test::TempDir dir;
  testing::internal::CaptureStderr();
  const RenderResult r = render_versioned(6, R"({"occlusion": true})", true, dir);
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find("plugin 'test_abi_1_6' (material 'm'): created by a host of ABI 1.6 or later"), std::string::npos)
      << log;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      if (column_x(x) < 0) continue;  // the hole: the unlit blocker or nothing behind it
      ASSERT_FLOAT_EQ(r.mean.at(x, y).r, row_z(y) < 0 ? 0 : 0.5f) << x << " " << y;
    }
}

// ABI 1.6 sample_weighted: the host takes the weight from it (the plugin's (0.25, 0.5,
// 0.75), which its sample, eval and pdf cannot give); a 1.2 plugin's weight is eval / pdf.
TEST(PluginVersions, Abi16SampleWeightedGivesTheWeightOlderPluginsComputeByEvalOverPdf) {
  for (const int minor : {2, 6}) {
    auto library = PluginLibrary::load("test_abi_1_" + std::to_string(minor), kPluginPath);
    const PluginInstance instance(library, R"({"surface": true})", ".", "m");
    ASSERT_TRUE(instance.surface_model());
    brt_hit hit{};
    Vec3 wi;
    Rgb weight;
    double pdf = 0;
    ASSERT_TRUE(instance.sample(hit, {0, 1, 0}, 0.3, 0.7, wi, weight, pdf));
    EXPECT_NEAR(pdf, std::sqrt(0.7) / kPi, 1e-6);
    EXPECT_NEAR(wi.y, std::sqrt(0.7), 1e-6);
    const Rgb expected = minor == 6 ? Rgb{0.25, 0.5, 0.75} : Rgb{1, 1, 1};
    EXPECT_NEAR(weight.r, expected.r, 1e-6) << minor;
    EXPECT_NEAR(weight.g, expected.g, 1e-6) << minor;
    EXPECT_NEAR(weight.b, expected.b, 1e-6) << minor;
  }
}

// A 1.5 table's 1.6 fields are never read: its ray_state_size there is 0xFFFFFFFF (read,
// the plugin would be refused) and its filters_hits aborts; what 1.4 and 1.5 declared holds.
TEST(PluginVersions, AnOlderTablesFieldsPastItsEndAreNeverRead) {
  auto library = PluginLibrary::load("test_abi_1_5", kPluginPath);
  const PluginInstance instance(library, "{}", ".", "m");
  EXPECT_EQ(instance.ray_state_size(), 0u);
  EXPECT_TRUE(instance.filters_hits(0));
  EXPECT_EQ(instance.accept_needs(0), static_cast<std::uint32_t>(BRT_HIT_UV));
  EXPECT_EQ(instance.shade_needs(0), 0u);
}

TEST(PluginHost, PluginErrorsNameTheMaterial) {
  auto library = PluginLibrary::load("test_checker", kPluginPath);
  const std::string bad = test::error_of([&] { PluginInstance(library, R"({"colour": [1, 1, 1]})", ".", "tiles"); });
  EXPECT_NE(bad.find("material 'tiles'"), std::string::npos) << bad;
  EXPECT_NE(bad.find("parameters.colour"), std::string::npos) << bad;
  PluginInstance instance(library, "{}", ".", "tiles");
  const float p[3] = {0, 0, 0};
  const std::uint32_t tri[3] = {0, 0, 0};
  const brt_mesh_view no_uvs{1, 1, p, p, nullptr, p, tri, "flat", sizeof(brt_mesh_view)};
  const std::string bind = test::error_of([&] { instance.bind_mesh(0, no_uvs); });
  EXPECT_NE(bind.find("needs a mesh with uvs"), std::string::npos) << bind;
}

}  // namespace
}  // namespace brt
