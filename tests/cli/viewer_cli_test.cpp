// brt-view as a user runs it, headless: under Xvfb with Mesa's software OpenGL, a scripted
// session orbits, pans, dollies, turns the light, toggles the VOTF and anti-aliasing,
// switches to bi-scale path tracing and saves frames; each saved frame is brt-render's image
// of the same camera bit for bit (rendered from the command its JSON holds), its preview
// byte for byte. Without a display, or with a bad script, it stops with a clear message.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "core/image/image_io.h"
#include "tests/cli/tool_runs.h"
#include "tests/support/mesh_files.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The small bunny (its assets built in a copy of the scenes folder) with a small transfer
// and lighting, shared by the tests.
class ViewerCli : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    const test::CommandRun built = test::run_command(test::copy_scene(*dir_, "bunny_sponge_small", "small.json"));
    ASSERT_EQ(built.exit_code, 0) << built.output;
    const test::CommandRun light =
        test::compress("light " + dir_->path("env/sky.exr") + " --set 42 --free 4 -o " + dir_->path("sky.brt"));
    ASSERT_EQ(light.exit_code, 0) << light.output;
    const test::CommandRun transfer =
        test::compress("transfer " + dir_->path("small.json") +
                       " --srbf 162 --directions 512 --bounces 1 --bounce-directions 64 --ranks 16,4 --clusters 5 -o " +
                       dir_->path("t.brt"));
    ASSERT_EQ(transfer.exit_code, 0) << transfer.output;
  }
  static void TearDownTestSuite() { delete dir_; }

  static std::string view(const std::string& arguments) {
    return std::string(BRT_VIEW) + " " + dir_->path("small.json") + " --transfer " + dir_->path("t.brt") +
           " --lighting " + dir_->path("sky.brt") + " " + arguments;
  }
  static test::CommandRun headless(const std::string& arguments) {
    return test::run_command(std::string(XVFB_RUN) + " -a " + view(arguments));
  }
  static test::TempDir* dir_;
};
test::TempDir* ViewerCli::dir_ = nullptr;

// Renders the saved frame again with the brt-render command its JSON holds, and compares.
void expect_brt_render_reproduces(const std::string& name) {
  SCOPED_TRACE(name);
  std::ifstream in(name + ".json");
  ASSERT_TRUE(in) << name << ".json was not written";
  const nlohmann::json facts = nlohmann::json::parse(in);
  std::vector<std::string> command = facts["brt_render_command"];
  ASSERT_EQ(command.front(), "brt-render");
  ASSERT_EQ(command.back(), std::filesystem::absolute(name + ".exr").lexically_normal().string());
  command.front() = std::string(BRT_RENDER) + " -q";
  command.back() = name + "_again.exr";
  std::string line;
  for (const std::string& word : command) line += word + " ";
  const test::CommandRun again = test::run_command(line);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  const Image viewed = read_image(name + ".exr"), rendered = read_image(name + "_again.exr");
  EXPECT_EQ(viewed.width, rendered.width);
  EXPECT_TRUE(viewed.rgb == rendered.rgb) << "the viewer's frame differs from brt-render's";
  EXPECT_EQ(file_bytes(name + ".png"), file_bytes(name + "_again.png"));
}

TEST_F(ViewerCli, AScriptedSessionSavesBrtRendersImagesBitForBit) {
  const std::string a = dir_->path("a"), b = dir_->path("b"), c = dir_->path("c"), d = dir_->path("d");
  test::write_text(dir_->path("session.txt"), "save " + a +
                                                  "\n"
                                                  "orbit 40 15\nturn 60\nsave " +
                                                  b +
                                                  "\n"
                                                  "votf off\naa on\ndolly 0.7\npan 0.1 -0.05\nsave " +
                                                  c +
                                                  "\n"
                                                  "votf on\nmode path\nframes 3\nsave " +
                                                  d + "\nquit\n");
  const test::CommandRun run = headless("--script " + dir_->path("session.txt"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("fps (render"), std::string::npos) << run.output;
  for (const std::string& name : {a, b, c, d}) expect_brt_render_reproduces(name);
  // What each frame was: the moves and switches reached the saved views.
  const auto facts = [](const std::string& name) { return nlohmann::json::parse(std::ifstream(name + ".json")); };
  EXPECT_EQ(facts(a)["rotate_y"], 0.0);
  EXPECT_EQ(facts(b)["rotate_y"], 60.0);
  EXPECT_NE(facts(b)["camera"]["eye"], facts(a)["camera"]["eye"]);
  EXPECT_EQ(facts(b)["camera"]["look_at"], facts(a)["camera"]["look_at"]);
  EXPECT_EQ(facts(c)["votf"], false);
  EXPECT_EQ(facts(c)["visibility_aa"], true);
  EXPECT_NE(facts(c)["camera"]["look_at"], facts(b)["camera"]["look_at"]);  // panned
  // Bi-scale path tracing accumulates while the view rests: 1, 2, 4, 8 samples.
  EXPECT_EQ(facts(d)["mode"], "path");
  EXPECT_EQ(facts(d)["samples_per_pixel"], 8);
  // The switches change the image: the VOTF-less, anti-aliased frame is not the first's at its camera.
  EXPECT_FALSE(read_image(a + ".exr").rgb == read_image(c + ".exr").rgb);
}

TEST_F(ViewerCli, WithoutADisplayItSaysSo) {
  const test::CommandRun run = test::run_command("env -u DISPLAY -u WAYLAND_DISPLAY " + view(""));
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("brt-view: error: no display: DISPLAY is not set"), std::string::npos) << run.output;
}

TEST_F(ViewerCli, ABadScriptIsRefusedBeforeAWindowOpens) {
  test::write_text(dir_->path("bad.txt"), "orbit 10 0\nzoom 2\n");
  const test::CommandRun run = test::run_command("env -u DISPLAY " + view("--script " + dir_->path("bad.txt")));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("bad.txt:2: unknown event 'zoom'"), std::string::npos) << run.output;
}

TEST_F(ViewerCli, ASceneWithoutBrtAssetsIsRefusedNamingWhatIsMissing) {
  // The committed scene's "brt" key names a transfer not built here (--no-brt).
  const test::CommandRun unbuilt = test::run_command(std::string(BRT_VIEW) + " " + dir_->path("small.json"));
  EXPECT_EQ(unbuilt.exit_code, 1);
  EXPECT_NE(unbuilt.output.find("bunny_sponge_small_transfer.brt: no such file"), std::string::npos) << unbuilt.output;
  // Without the key, and without options: what to give.
  nlohmann::json scene = nlohmann::json::parse(std::ifstream(dir_->path("small.json")));
  scene.erase("brt");
  test::write_text(dir_->path("keyless.json"), scene.dump());
  const test::CommandRun keyless = test::run_command(std::string(BRT_VIEW) + " " + dir_->path("keyless.json"));
  EXPECT_EQ(keyless.exit_code, 1);
  EXPECT_NE(keyless.output.find("BRT frames need a transfer"), std::string::npos) << keyless.output;
}

}  // namespace
}  // namespace brt
