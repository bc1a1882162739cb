// brt-compress meso, import and material as a user runs them: datasets from procedural
// tiles, level sets and height fields, compressed into materials whose reconstruction
// matches the reported error; bad input refused with the problem named.
#include <gtest/gtest.h>

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>

#include "compressor/dataset/dataset.h"
#include "core/asset/material_asset.h"
#include "core/image/image_io.h"
#include "core/tensor/clustered_tucker.h"
#include "tests/support/run_command.h"
#include "tests/support/synthetic_tensor.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

using CliRun = test::CommandRun;

CliRun run(const std::string& arguments) { return test::run_command(std::string(BRT_COMPRESS) + " -q " + arguments); }

const char* kSmall = " --lights icosa:0 --views icosa:0 --res 16 --spp 2 --bounces 1";

TEST(MesoCli, RoughholeMaterialReconstructsWithinTheReportedError) {
  test::TempDir dir;
  const CliRun meso = run("meso --procedural roughhole --param radius=0.3 -o " + dir.path("hole") + kSmall);
  ASSERT_EQ(meso.exit_code, 0) << meso.output;
  const MesoDataset d = read_dataset(dir.path("hole"));
  ASSERT_EQ(d.votf.size(), d.views.size());
  for (const char* method : {"nsvd", "cta", "kcta"}) {
    const std::string out = dir.path(std::string(method) + ".brt");
    const CliRun material = run("material " + dir.path("hole") + " -o " + out + " --method " + method +
                                " --btf-ranks 4,4,8,8,3 --votf-ranks 4,8,8 --clusters 2");
    ASSERT_EQ(material.exit_code, 0) << material.output;
    const MaterialAsset m = read_material_asset(out);
    ASSERT_TRUE(m.votf.has_value()) << "the hole is visible from above";
    EXPECT_NEAR(test::relative_error(btf_tensor(d), reconstruct(m.btf.model)), m.btf.relative_error, 1e-4) << method;
    EXPECT_NEAR(test::relative_error(votf_tensor(d), reconstruct(m.votf->model)), m.votf->relative_error, 1e-4)
        << method;
    EXPECT_LT(m.btf.relative_error, 0.5) << method;
    EXPECT_NE(material.output.find("VOTF: "), std::string::npos);
    EXPECT_EQ(m.views.size(), d.views.size());
  }
}

// A small hole seen from few views: many views are fully covered, so many VOTF slices are
// identical. The default cta and kcta materials cap their clusters at the distinct views.
TEST(MesoCli, MaterialWithRepeatedViewsCapsItsClusters) {
  test::TempDir dir;
  const CliRun meso =
      run("meso --procedural roughhole --param radius=0.08 --views icosa:1 --lights icosa:0 --res 8 "
          "--spp 1 --bounces 0 -o " +
          dir.path("hole"));
  ASSERT_EQ(meso.exit_code, 0) << meso.output;
  for (const char* method : {"cta", "kcta"}) {
    for (const char* seed : {"1", "2", "3"}) {
      const std::string out = dir.path(std::string(method) + seed + ".brt");
      const CliRun material =
          run("material " + dir.path("hole") + " -o " + out + " --method " + method + " --seed " + seed);
      ASSERT_EQ(material.exit_code, 0) << method << " seed " << seed << ": " << material.output;
      const MaterialAsset m = read_material_asset(out);
      ASSERT_TRUE(m.votf.has_value());
      EXPECT_LT(m.votf->model.clusters.size(), 8u);
      EXPECT_NE(material.output.find("distinct views"), std::string::npos) << material.output;
      EXPECT_LT(m.votf->relative_error, 1e-3) << method;
    }
  }
}

TEST(MesoCli, CompleteCoverageStoresNoVotf) {
  test::TempDir dir;
  Image bumps(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) bumps.set(x, y, {0.5 + 0.5 * std::sin(x), 0.5, 0.5});
  write_image(bumps, dir.path("height.exr"));
  ASSERT_EQ(run("meso " + dir.path("height.exr") + " --height-scale 0.05 -o " + dir.path("hf") + kSmall).exit_code, 0);
  const CliRun material = run("material " + dir.path("hf") + " -o " + dir.path("hf.brt") + " --method nsvd");
  ASSERT_EQ(material.exit_code, 0) << material.output;
  EXPECT_NE(material.output.find("not stored: coverage is complete"), std::string::npos) << material.output;
  EXPECT_FALSE(read_material_asset(dir.path("hf.brt")).votf.has_value());
}

// A sphere level set: its bounding box is the tile, so from straight above the corners
// outside the inscribed circle are holes (a fraction 1 - pi/4).
TEST(MesoCli, LevelSetTileCoverageMatchesItsShape) {
  test::TempDir dir;
  openvdb::initialize();
  auto sphere = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(1.0f, {0, 0, 0}, 0.02f);
  sphere->setName("ball");
  openvdb::io::File(dir.path("ball.vdb")).write({sphere});
  const CliRun meso = run("meso " + dir.path("ball.vdb") + " --grid ball -o " + dir.path("ball") +
                          " --lights icosa:0 --views bonn81 --res 32 --spp 1 --bounces 0");
  ASSERT_EQ(meso.exit_code, 0) << meso.output;
  const MesoDataset d = read_dataset(dir.path("ball"));
  EXPECT_NEAR(d.tile_size[0], 2.0, 0.05);
  std::size_t top = 0;
  for (std::size_t v = 0; v < d.views.size(); ++v)
    if (d.views[v].theta_degrees < d.views[top].theta_degrees) top = v;
  ASSERT_LT(d.views[top].theta_degrees, 1.0);
  double open = 0;
  for (float sd : d.votf[top]) open += sd < 0;
  EXPECT_NEAR(open / d.votf[top].size(), 1 - M_PI / 4, 0.03);
  const CliRun wrong = run("meso " + dir.path("ball.vdb") + " --grid density -o " + dir.path("x"));
  EXPECT_NE(wrong.output.find("no grid named 'density' (grids: ball)"), std::string::npos) << wrong.output;
}

TEST(MesoCli, BadInputIsRefused) {
  test::TempDir dir;
  std::filesystem::create_directories(dir.path("exists"));
  std::filesystem::create_directories(dir.path("empty"));
  for (const char* name : {"broken", "strings", "typed", "unknown", "wide"})
    std::filesystem::create_directories(dir.path(name));
  const std::string header = "{\"format\": \"brt-meso-dataset\", \"version\": 1";
  std::ofstream(dir.path("broken/manifest.json")) << header << "}";
  std::ofstream(dir.path("strings/manifest.json")) << header << ", \"resolution\": [\"64\", 64]}";
  std::ofstream(dir.path("typed/manifest.json")) << header << ", \"resolution\": [4, 4], \"units\": 5}";
  std::ofstream(dir.path("unknown/manifest.json"))
      << header
      << R"(, "resolution": [4, 4], "colour": 1, "views": [{"theta": 0, "phi": 0}], "lights": [{"theta": 0, "phi": 0}]})";
  std::ofstream(dir.path("wide/manifest.json")) << header << ", \"resolution\": [4294967312, 4]}";
  struct Case {
    std::string arguments, expected;
  };
  const std::vector<Case> cases = {
      {"meso --procedural sponge " + dir.path("h.exr") + " -o " + dir.path("a"), "exactly one of SOURCE"},
      {"meso -o " + dir.path("a"), "exactly one of SOURCE"},
      {"meso --procedural sponge --param holes=3 -o " + dir.path("a"), "--param holes: 'sponge' takes"},
      {"meso --procedural sponge --param height -o " + dir.path("a"), "--param height: expected NAME=NUMBER"},
      {"meso --procedural fiber -o " + dir.path("exists"), "already exists"},
      {"meso --procedural fiber --views icosa:9 -o " + dir.path("a"), "--views icosa:9"},
      {"meso --procedural fiber --lights sphere -o " + dir.path("a"),
       "--lights sphere: expected bonn81, bonn162, icosa:N or icosa-both:N"},
      {"meso " + dir.path("nope.exr") + " -o " + dir.path("a"), "nope.exr"},
      {"meso --procedural fiber --tile-size 1 2 -o " + dir.path("a"), "--tile-size 1 2: expected two equal positive"},
      {"meso --procedural fiber --tile-size nan nan -o " + dir.path("a"), "--tile-size: expected a finite number"},
      {"material " + dir.path("empty") + " -o " + dir.path("m.brt"), "manifest.json: no such file"},
      {"material " + dir.path("broken") + " -o " + dir.path("m.brt"), "manifest.json: resolution"},
      {"material " + dir.path("strings") + " -o " + dir.path("m.brt"), "manifest.json: resolution: expected"},
      {"material " + dir.path("typed") + " -o " + dir.path("m.brt"), "manifest.json: units: expected a string"},
      {"material " + dir.path("unknown") + " -o " + dir.path("m.brt"), "manifest.json: colour: unknown key"},
      {"material " + dir.path("wide") + " -o " + dir.path("m.brt"),
       "manifest.json: resolution: expected an array of 2"},
      {"import " + dir.path("nothing") + " -o " + dir.path("b"), "nothing: no such file or folder"},
      {"import " + dir.path("empty") + " -o " + dir.path("b"), "no view folders"},
  };
  for (const Case& c : cases) {
    const CliRun r = run(c.arguments);
    EXPECT_NE(r.exit_code, 0) << c.arguments;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << "got: " << r.output << "\nfor: " << c.arguments;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path("a")));
  EXPECT_FALSE(std::filesystem::exists(dir.path("m.brt")));
}

// material into its own dataset, and an interrupted simulation: the dataset stays as it
// was, and an interrupted meso run leaves no partial folder.
TEST(MesoCli, DatasetsAreNeverDamagedOrLeftHalfWritten) {
  test::TempDir dir;
  ASSERT_EQ(run("meso --procedural fiber -o " + dir.path("d") + kSmall).exit_code, 0);
  const std::vector<std::string> before = dir.files();
  const CliRun into = run("material " + dir.path("d") + " -o " + dir.path("d/manifest.json"));
  EXPECT_EQ(into.exit_code, 1);
  EXPECT_NE(into.output.find("lies inside the input folder"), std::string::npos) << into.output;
  EXPECT_NO_THROW(read_dataset(dir.path("d")));
  // At once (starting), and once it says what it simulates (its temporary folder exists).
  for (const char* ready : {"", "tile: procedural sponge"}) {
    const test::SignalledRun r = test::signal_when_ready(
        std::string(BRT_COMPRESS) + " -q meso --procedural sponge --res 64 --spp 16 -o " + dir.path("big"), ready,
        SIGINT);
    EXPECT_EQ(r.exit_code, 130) << r.output;
    if (*ready) {
      EXPECT_NE(r.output.find("interrupted"), std::string::npos) << r.output;
    }
    EXPECT_EQ(dir.files(), before) << "interrupted at '" << ready << "'";
  }
}

// A NaN in a dataset image is refused by material, naming the image and the pixel, and no
// asset is written.
TEST(MesoCli, MaterialRefusesNonFiniteImages) {
  test::TempDir dir;
  ASSERT_EQ(run("meso --procedural fiber -o " + dir.path("d") + kSmall).exit_code, 0);
  const MesoDataset d = read_dataset(dir.path("d"));
  Image image = d.image(0, 0);
  image.rgb[3 * 5 + 1] = std::numeric_limits<float>::quiet_NaN();
  const std::string name = dir.path("d/" + angle_name(d.views[0], 'v') + "/" + angle_name(d.lights[0], 'l') + "_" +
                                    angle_name(d.views[0], 'v') + ".exr");
  ASSERT_TRUE(std::filesystem::exists(name)) << name;
  write_image(image, name);
  const CliRun r = run("material " + dir.path("d") + " -o " + dir.path("m.brt"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("pixel (x=5, y=0) channel G is NaN"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path("m.brt")));
}

// Two runs with the same inputs and settings write byte-identical files (no times inside),
// whatever the thread count of the simulation.
TEST(MesoCli, OutputsAreByteIdenticalAcrossRuns) {
  test::TempDir dir;
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  std::vector<std::string> first;
  for (const char* threads : {"1", "2"}) {
    std::filesystem::remove_all(dir.path("d"));
    std::filesystem::remove(dir.path("m.brt"));
    ASSERT_EQ(test::run_command(std::string(BRT_COMPRESS) + " -q --threads " + threads +
                                " meso --procedural roughhole -o " + dir.path("d") + kSmall)
                  .exit_code,
              0);
    ASSERT_EQ(run("material " + dir.path("d") + " -o " + dir.path("m.brt")).exit_code, 0);
    const MesoDataset d = read_dataset(dir.path("d"));
    const std::string image = "d/" + angle_name(d.views[0], 'v') + "/" + angle_name(d.lights[0], 'l') + "_" +
                              angle_name(d.views[0], 'v') + ".exr";
    const std::vector<std::string> files = {dir.path("d/manifest.json"), dir.path(image), dir.path("m.brt")};
    std::vector<std::string> contents;
    for (const std::string& f : files) {
      ASSERT_TRUE(std::filesystem::exists(f)) << f;
      contents.push_back(bytes(f));
    }
    if (first.empty()) {
      first = contents;
    } else {
      for (std::size_t i = 0; i < files.size(); ++i) EXPECT_TRUE(contents[i] == first[i]) << files[i] << " differs";
    }
  }
}

}  // namespace
}  // namespace brt
