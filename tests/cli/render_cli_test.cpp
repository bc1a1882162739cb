// brt-render as a user runs it: outputs, comparison with a reference, and bad input
// refused with a message naming the problem, a non-zero exit and no output left behind.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/image/image_io.h"
#include "core/image/metrics.h"
#include "core/util/crc.h"
#include "tests/renderer/render_helpers.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

using CliRun = test::CommandRun;

CliRun run(const std::string& arguments) { return test::run_command(std::string(BRT_RENDER) + " -q " + arguments); }

bool exists(const std::string& path) { return std::filesystem::exists(path); }

class RenderCli : public testing::Test {
 protected:
  test::TempDir dir;
  void SetUp() override {
    test::write_quad_obj(dir.path("floor.obj"), 2, 0);
    test::write_quad_obj(dir.path("card.obj"), 0.5, 0.5);
    write_scene("scene.json", R"("material": "white")");
  }
  // A lit floor with a floating card; `extra` goes into the card's object.
  void write_scene(const std::string& name, const std::string& extra, const std::string& materials = "") {
    test::write_text(dir.path(name), R"({
      "camera": {"eye": [0, 2, 2], "look_at": [0, 0, 0], "resolution": [24, 16]},
      "environment": {"color": [0.2, 0.2, 0.2]},
      "lights": [{"type": "directional", "direction": [0.3, 1, 0.2], "irradiance": [2, 2, 2]}],
      "materials": {"white": {"type": "lambert"})" +
                                         materials + R"(},
      "objects": [{"mesh": "floor.obj", "material": "white"}, {"mesh": "card.obj", )" +
                                         extra + R"(}]})");
  }
};

TEST_F(RenderCli, WritesImagePreviewAndStats) {
  const CliRun r =
      run(dir.path("scene.json") + " -o " + dir.path("out.exr") + " --spp 4 --variance " + dir.path("var.exr"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("24x16 at 4 spp"), std::string::npos) << r.output;
  const Image image = read_image(dir.path("out.exr"));
  EXPECT_EQ(image.width, 24);
  EXPECT_EQ(read_image(dir.path("out.png")).height, 16);
  EXPECT_EQ(read_image(dir.path("var.exr")).width, 24);
  std::ifstream stats_file(dir.path("out.json"));
  const nlohmann::json stats = nlohmann::json::parse(stats_file);
  EXPECT_EQ(stats["samples_per_pixel"], 4);
  EXPECT_GT(stats["rays"].get<double>(), 24 * 16 * 4);
  EXPECT_GT(stats["rays_per_second"].get<double>(), 0);
  EXPECT_GT(stats["wall_seconds"].get<double>(), 0);
  // The sidecar says how the image was made.
  EXPECT_EQ(stats["tool_version"].get<std::string>().rfind("brt-render ", 0), 0u);
  EXPECT_NE(stats["command_line"].get<std::string>().find("--spp 4 --variance"), std::string::npos);
  EXPECT_EQ(stats["max_depth"], 8);
  EXPECT_EQ(stats["rr_depth"], 4);
  EXPECT_EQ(stats["sampling"]["environment"], "importance");
}

TEST_F(RenderCli, ComparesWithAReference) {
  ASSERT_EQ(run(dir.path("scene.json") + " -o " + dir.path("a.exr") + " --spp 4 --seed 1").exit_code, 0);
  const CliRun same = run(dir.path("scene.json") + " -o " + dir.path("b.exr") +
                          " --spp 4 --seed 1 --threads 1 --reference " + dir.path("a.exr"));
  ASSERT_EQ(same.exit_code, 0) << same.output;
  EXPECT_NE(same.output.find("RMSE 0, PSNR inf dB"), std::string::npos)
      << "same seed, other thread count: " << same.output;
  const CliRun other =
      run(dir.path("scene.json") + " -o " + dir.path("c.exr") + " --spp 4 --seed 2 --reference " + dir.path("a.exr"));
  ASSERT_EQ(other.exit_code, 0) << other.output;
  const Image a = read_image(dir.path("a.exr")), c = read_image(dir.path("c.exr")),
              e = read_image(dir.path("c_error.exr"));
  double diff2 = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    ASSERT_FLOAT_EQ(e.rgb[i], std::fabs(c.rgb[i] - a.rgb[i]));
    diff2 += (c.rgb[i] - a.rgb[i]) * (c.rgb[i] - a.rgb[i]);
  }
  std::ifstream stats_file(dir.path("c.json"));
  const nlohmann::json stats = nlohmann::json::parse(stats_file);
  EXPECT_NEAR(stats["error"]["rmse"].get<double>(), std::sqrt(diff2 / a.rgb.size()), 1e-6);
  EXPECT_GT(stats["error"]["rmse"].get<double>(), 0);
}

// Two ground truths at different seeds: the error with their noise taken out is what
// noise_free_error gives for the three files, below the plain error against one (which
// counts that reference's noise), and per region from the first reference's object ids
// (written as its object_id channel, with the objects' names).
TEST_F(RenderCli, ComparesWithTwoReferencesWithoutTheirNoiseAndPerRegion) {
  for (const std::string seed : {"1", "2"})
    ASSERT_EQ(
        run(dir.path("scene.json") + " -o " + dir.path("g" + seed + ".exr") + " --spp 16 --seed " + seed).exit_code, 0);
  const std::vector<float> ids = read_channel(dir.path("g1.exr"), "object_id");
  ASSERT_EQ(ids.size(), 24u * 16u);
  const CliRun r = run(dir.path("scene.json") + " -o " + dir.path("c.exr") + " --spp 2 --seed 3 --reference " +
                       dir.path("g1.exr") + " --reference " + dir.path("g2.exr"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("noise-free relative error"), std::string::npos) << r.output;
  std::ifstream stats_file(dir.path("c.json"));
  const nlohmann::json stats = nlohmann::json::parse(stats_file);
  const nlohmann::json& error = stats["error"];
  const NoiseFreeError e =
      noise_free_error(read_image(dir.path("c.exr")), read_image(dir.path("g1.exr")), read_image(dir.path("g2.exr")));
  EXPECT_DOUBLE_EQ(error["noise_free"]["relative"].get<double>(), e.relative);
  EXPECT_DOUBLE_EQ(error["noise_free"]["reference_noise"].get<double>(), e.reference_noise);
  EXPECT_GT(e.reference_noise, 0);
  EXPECT_LT(e.relative, error["relative"].get<double>());
  ASSERT_TRUE(error.contains("regions")) << error.dump();
  EXPECT_TRUE(error["regions"].contains("silhouette"));
  EXPECT_GT(error["regions"]["silhouette"]["pixels"].get<int>(), 0);
  EXPECT_EQ(stats["second_reference"], dir.path("g2.exr"));
}

// --versus: a render's distance from another render of the scene (a baseline), relative to
// the two references and in units of their noise, over the image and per region; computed
// here from the files. Without a reference, or of another size, it is refused.
TEST_F(RenderCli, MeasuresTheDistanceFromAnotherRenderInUnitsOfTheReferencesNoise) {
  for (const std::string seed : {"1", "2", "3"})
    ASSERT_EQ(
        run(dir.path("scene.json") + " -o " + dir.path("g" + seed + ".exr") + " --spp 8 --seed " + seed).exit_code, 0);
  const std::string refs = " --reference " + dir.path("g1.exr") + " --reference " + dir.path("g2.exr");
  const CliRun r = run(dir.path("scene.json") + " -o " + dir.path("c.exr") + " --spp 2 --seed 4" + refs +
                       " --versus " + dir.path("g3.exr"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("versus " + dir.path("g3.exr") + ": relative distance"), std::string::npos) << r.output;
  std::ifstream stats_file(dir.path("c.json"));
  const nlohmann::json stats = nlohmann::json::parse(stats_file);
  const nlohmann::json& versus = stats["versus"];
  const Image c = read_image(dir.path("c.exr")), g1 = read_image(dir.path("g1.exr")), g2 = read_image(dir.path("g2.exr")),
              other = read_image(dir.path("g3.exr"));
  double d2 = 0, norm = 0;
  for (std::size_t i = 0; i < c.rgb.size(); ++i) {
    d2 += (double(c.rgb[i]) - other.rgb[i]) * (double(c.rgb[i]) - other.rgb[i]);
    norm += double(g1.rgb[i]) * g2.rgb[i];
  }
  EXPECT_NEAR(versus["relative"].get<double>(), std::sqrt(d2 / norm), 1e-9);
  EXPECT_NEAR(versus["in_reference_noise"].get<double>(),
              std::sqrt(d2 / norm) / noise_free_error(c, g1, g2).reference_noise, 1e-9);
  EXPECT_EQ(versus["file"], dir.path("g3.exr"));
  ASSERT_TRUE(versus.contains("regions")) << versus.dump();
  EXPECT_EQ(versus["regions"].size(), stats["error"]["regions"].size());
  EXPECT_GT(versus["regions"]["silhouette"]["relative"].get<double>(), 0);

  const CliRun alone = run(dir.path("scene.json") + " -o " + dir.path("d.exr") + " --versus " + dir.path("g3.exr"));
  EXPECT_NE(alone.exit_code, 0);
  EXPECT_NE(alone.output.find("--versus " + dir.path("g3.exr") + ": needs --reference"), std::string::npos)
      << alone.output;
  write_image(Image(4, 4), dir.path("small.exr"));
  const CliRun small = run(dir.path("scene.json") + " -o " + dir.path("d.exr") + refs + " --versus " + dir.path("small.exr"));
  EXPECT_NE(small.exit_code, 0);
  EXPECT_NE(small.output.find(dir.path("small.exr") + ": --versus image is 4x4, the scene renders 24x16"),
            std::string::npos)
      << small.output;
  EXPECT_FALSE(exists(dir.path("d.exr")));
}

TEST_F(RenderCli, BadInputIsRefusedAndLeavesNoOutput) {
  write_scene("typo.json", R"("material": "white", "colour": [1, 0, 0])");
  write_scene("missing.json", R"("material": "white", "transform": {"scale": "big"})");
  write_scene("plugin.json", R"("material": "p")", R"(, "p": {"type": "plugin", "plugin": "no_such_plugin"})");
  write_scene("abi.json", R"("material": "p")", R"(, "p": {"type": "plugin", "plugin": "test_bad_abi"})");
  // A scene must not make brt-render load a library by path (dlopen runs its constructors).
  write_scene("by_path.json", R"("material": "p")",
              R"(, "p": {"type": "plugin", "plugin": ")" + std::string(TEST_PLUGIN_DIR) + R"(/test_checker.so"})");
  write_scene("up.json", R"("material": "p")", R"(, "p": {"type": "plugin", "plugin": "../plugins/test_checker"})");
  write_scene("backslash.json", R"("material": "p")", R"(, "p": {"type": "plugin", "plugin": "x\\test_checker"})");
  write_scene("symbol.json", R"("material": "p")", R"(, "p": {"type": "plugin", "plugin": "test_no_entry"})");
  write_scene("params.json", R"("material": "p")",
              R"(, "p": {"type": "plugin", "plugin": "test_checker", "parameters": {"checks": -1}})");
  test::write_text(dir.path("broken.json"), R"({"camera": )");
  const std::string plugins = std::string(" --plugin-path ") + TEST_PLUGIN_DIR;
  struct Case {
    std::string arguments, expected;
  };
  const std::vector<Case> cases = {
      {dir.path("typo.json"), "typo.json: objects[1].colour: unknown key"},
      {dir.path("missing.json"), "objects[1].transform.scale: expected an array of 3 numbers"},
      {dir.path("broken.json"), "broken.json: not valid JSON"},
      {dir.path("plugin.json"), "plugin 'no_such_plugin' not found"},
      {dir.path("abi.json") + plugins, "major versions must match"},
      {dir.path("by_path.json") + plugins, "/test_checker.so': expected a bare name"},
      {dir.path("up.json") + plugins, "plugin '../plugins/test_checker': expected a bare name"},
      {dir.path("backslash.json") + plugins, "test_checker': expected a bare name"},
      {dir.path("symbol.json") + plugins, "undefined symbol: brt_shading_plugin_entry"},
      {dir.path("params.json") + plugins,
       "material 'p': plugin 'test_checker' refused its parameters: parameters.checks"},
      {dir.path("nope.json"), "nope.json"},
      {dir.path("scene.json") + " --spp 0", "--spp"},
      {dir.path("scene.json") + " --reference " + dir.path("floor.obj"), "floor.obj"},
  };
  for (const Case& c : cases) {
    const CliRun r = run(c.arguments + " -o " + dir.path("out.exr"));
    EXPECT_NE(r.exit_code, 0) << c.arguments;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << "got: " << r.output;
    EXPECT_FALSE(exists(dir.path("out.exr")) || exists(dir.path("out.json"))) << c.arguments;
  }
  const CliRun png = run(dir.path("scene.json") + " -o " + dir.path("out.png"));
  EXPECT_NE(png.output.find("--output must end in .exr"), std::string::npos) << png.output;
  const CliRun folder = run(dir.path("scene.json") + " -o " + dir.path("no/such/out.exr"));
  EXPECT_NE(folder.exit_code, 0);
  Image small(4, 4);
  write_image(small, dir.path("small.exr"));
  const CliRun size =
      run(dir.path("scene.json") + " -o " + dir.path("out.exr") + " --reference " + dir.path("small.exr"));
  EXPECT_NE(size.output.find("reference is 4x4, the scene renders 24x16"), std::string::npos) << size.output;
  EXPECT_TRUE(dir.files().size() > 0 && !exists(dir.path("out.exr")));
}

// No failure escapes main or a worker thread (see the brt-compress test of the same name).
TEST_F(RenderCli, EveryFailureBecomesAMessageAndAnExitCode) {
  struct Case {
    std::string fault, expected;
    int code;
  };
  for (const Case& c :
       std::vector<Case>{{"error", "brt-render: error: BRT_TEST_FAULT: an input error", 1},
                         {"bad_alloc", "brt-render: error: out of memory", 1},
                         {"exception", "brt-render: internal error: BRT_TEST_FAULT", 2},
                         {"worker", "internal error: BRT_TEST_FAULT: a failure in worker iteration 37", 2}}) {
    const CliRun r = test::run_command("BRT_TEST_FAULT=" + c.fault + " " + BRT_RENDER + " " + dir.path("scene.json") +
                                       " -o " + dir.path("out.exr"));
    EXPECT_EQ(r.exit_code, c.code) << c.fault << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.fault << ": " << r.output;
    EXPECT_FALSE(exists(dir.path("out.exr")));
  }
}

TEST_F(RenderCli, TimeLimitStopsEarly) {
  const CliRun r = run(dir.path("scene.json") + " -o " + dir.path("t.exr") + " --spp 1000000 --time-limit 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream stats_file(dir.path("t.json"));
  const nlohmann::json stats = nlohmann::json::parse(stats_file);
  EXPECT_LT(stats["samples_per_pixel"].get<int>(), 1000000);
  EXPECT_GE(stats["samples_per_pixel"].get<int>(), 1);
  EXPECT_LT(stats["render_seconds"].get<double>(), 5.0);
}

// Outputs never overwrite inputs or each other; the refusal comes before any work and
// leaves the folder as it was.
TEST_F(RenderCli, OutputsThatWouldOverwriteAnInputAreRefused) {
  ASSERT_EQ(run(dir.path("scene.json") + " -o " + dir.path("ref.exr") + " --spp 1").exit_code, 0);
  const std::vector<std::string> before = dir.files();
  struct Case {
    std::string arguments, expected;
  };
  const std::vector<Case> cases = {
      {" -o " + dir.path("scene.exr"), "scene.json: is also an input"},
      {" -o " + dir.path("v.exr") + " --variance " + dir.path("v.exr"), "v.exr: is the same file as the output"},
      {" -o " + dir.path("ref.exr") + " --reference " + dir.path("ref.exr"), "ref.exr: is also an input"},
      {" -o " + dir.path("x.exr") + " --reference " + dir.path("ref.exr") + " --variance " + dir.path("x_error.exr"),
       "x_error.exr: is the same file as the output"},
  };
  for (const Case& c : cases) {
    const CliRun r = run(dir.path("scene.json") + c.arguments);
    EXPECT_EQ(r.exit_code, 1) << c.arguments;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << r.output;
    EXPECT_EQ(dir.files(), before) << c.arguments;
  }
}

// No output replaces a file the scene reads: its environment map, a displacement's height
// image, a mesh, its MTL file. An unknown image extension of --variance is refused naming
// the user's path, and an existing folder as an output at once.
TEST_F(RenderCli, OutputsThatWouldReplaceAFileTheSceneReadsAreRefused) {
  Image sky(8, 4), height(4, 4);
  for (float& v : sky.rgb) v = 0.5f;
  write_image(sky, dir.path("sky.exr"));
  write_image(height, dir.path("height.exr"));
  test::write_text(dir.path("lit.mtl"), "newmtl lit\nKd 0.5 0.5 0.5\n");
  test::write_text(dir.path("card.obj"),
                   "mtllib lit.mtl\nv -1 0 -1\nv 1 0 -1\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\n"
                   "usemtl lit\nf 1/1 3/3 2/2\n");
  test::write_text(dir.path("reads.json"), R"({"camera": {"eye": [0, 2, 2], "look_at": [0, 0, 0], "resolution": [8, 8]},
      "environment": {"map": "sky.exr"},
      "materials": {"white": {"type": "lambert"}},
      "objects": [{"mesh": "floor.obj", "material": "white",
                   "displacement": {"height": "height.exr", "scale": 0.1, "subdivisions": 1}},
                  {"mesh": "card.obj"}]})");
  std::filesystem::create_directory(dir.path("folder.exr"));
  const std::vector<std::string> before = dir.files();
  struct Case {
    std::string arguments, expected;
  };
  const std::vector<Case> cases = {
      {" -o " + dir.path("sky.exr"), "sky.exr: is also an input"},
      {" -o " + dir.path("x.exr") + " --variance " + dir.path("height.exr"), "height.exr: is also an input"},
      {" -o " + dir.path("x.exr") + " --variance " + dir.path("card.obj"), "card.obj: cannot write images"},
      {" -o " + dir.path("x.exr") + " --variance " + dir.path("var.xyz"),
       dir.path("var.xyz") + ": cannot write images with extension '.xyz'"},
      {" -o " + dir.path("folder.exr"), "folder.exr: is a folder"},
  };
  for (const Case& c : cases) {
    const CliRun r = run(dir.path("reads.json") + c.arguments);
    EXPECT_EQ(r.exit_code, 1) << c.arguments;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << r.output;
    EXPECT_EQ(dir.files(), before) << c.arguments;
  }
  const CliRun ok = run(dir.path("reads.json") + " -o " + dir.path("x.exr") + " --spp 1");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
}

// Inputs that ask for more memory than the run may use are refused before the allocation,
// naming the estimate: a map that claims 20000 x 20000 pixels in a 138-byte PNG, and the
// largest frame the loader accepts.
TEST_F(RenderCli, RequestsBeyondTheMemoryLimitAreRefusedNamingTheEstimate) {
  auto chunk = [](const std::string& type, const std::string& data) {
    std::string out(4, '\0');
    const std::uint32_t size = static_cast<std::uint32_t>(data.size());
    for (int k = 0; k < 4; ++k) out[k] = static_cast<char>(size >> (24 - 8 * k));
    const std::string body = type + data;
    const std::uint32_t crc = bytes_crc32(body.data(), body.size());
    std::string tail(4, '\0');
    for (int k = 0; k < 4; ++k) tail[k] = static_cast<char>(crc >> (24 - 8 * k));
    return out + body + tail;
  };
  // IHDR: 20000 x 20000 (big-endian), 8-bit RGB; a zlib stream of one byte of pixel data.
  const std::string ihdr = {0, 0, 0x4e, 0x20, 0, 0, 0x4e, 0x20, 8, 2, 0, 0, 0};
  const std::string idat = {0x78, 0x01, 0x01, 0x01, 0x00, static_cast<char>(0xfe), static_cast<char>(0xff),
                            0,    0,    1,    0,    1};
  test::write_text(dir.path("huge.png"),
                   std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", idat) + chunk("IEND", ""));
  test::write_text(dir.path("huge_map.json"),
                   R"({"camera": {"eye": [0, 2, 2], "look_at": [0, 0, 0], "resolution": [8, 8]},
      "environment": {"map": "huge.png"}, "materials": {"white": {"type": "lambert"}},
      "objects": [{"mesh": "floor.obj", "material": "white"}]})");
  test::write_text(dir.path("huge_frame.json"), R"({"camera": {"eye": [0, 2, 2], "look_at": [0, 0, 0],
      "resolution": [16384, 16384]}, "materials": {"white": {"type": "lambert"}},
      "objects": [{"mesh": "floor.obj", "material": "white"}]})");
  const CliRun map = run(dir.path("huge_map.json") + " -o " + dir.path("out.exr") + " --memory-limit 1");
  EXPECT_EQ(map.exit_code, 1) << map.output;
  EXPECT_NE(map.output.find("huge.png (20000 x 20000 pixels, 3 channels) needs about 13.41 GB of memory, above the "
                            "limit of 1.00 GB (--memory-limit)"),
            std::string::npos)
      << map.output;
  const CliRun frame = run(dir.path("huge_frame.json") + " -o " + dir.path("out.exr") + " --spp 4 --memory-limit 1");
  EXPECT_EQ(frame.exit_code, 1) << frame.output;
  EXPECT_NE(frame.output.find("the frame of 16384x16384 pixels needs about 27.00 GB"), std::string::npos)
      << frame.output;
  EXPECT_FALSE(exists(dir.path("out.exr")));
}

// SIGINT or SIGTERM at any point (starting, rendering): exit 130 / 143, and nothing but
// complete outputs (here: none) is left.
TEST_F(RenderCli, InterruptedRenderLeavesNothingBehind) {
  const std::vector<std::string> before = dir.files();
  const std::string command = std::string(BRT_RENDER) + " -q " + dir.path("scene.json") + " -o " + dir.path("out.exr") +
                              " --spp 1000000 --variance " + dir.path("var.exr");
  for (const auto& [signal, message] : {std::pair{SIGINT, "interrupted"}, {SIGTERM, "terminated"}}) {
    // Once it says it is rendering, the handler is in place: it exits 128 + signal, saying so.
    const test::SignalledRun r = test::signal_when_ready(command, "rendering " + dir.path("out.exr"), signal);
    ASSERT_TRUE(r.ready_seen) << r.output;
    EXPECT_EQ(r.exit_code, 128 + signal) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_EQ(dir.files(), before) << message << " while rendering";
    // At once, while it may still be starting: whether its handler or the signal ends it,
    // nothing is left.
    const test::SignalledRun early = test::signal_when_ready(command, "", signal);
    EXPECT_EQ(early.exit_code, 128 + signal) << early.output;
    EXPECT_EQ(dir.files(), before) << message << " while starting";
  }
}

}  // namespace
}  // namespace brt
