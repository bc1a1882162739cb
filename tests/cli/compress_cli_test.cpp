// brt-compress as a user runs it: the happy path, and every kind of bad input refused
// with a message naming the problem, a non-zero exit and no output file left behind.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <csignal>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/asset/lighting_asset.h"
#include "core/asset/tensor_asset.h"
#include "core/image/image_io.h"
#include "core/sphere/latlong.h"
#include "core/tensor/npy.h"
#include "core/util/atomic_file.h"
#include "tests/support/run_command.h"
#include "tests/support/synthetic_tensor.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

using CliRun = test::CommandRun;

CliRun run(const std::string& arguments) { return test::run_command(std::string(BRT_COMPRESS) + " -q " + arguments); }

class CompressCli : public testing::Test {
 protected:
  test::TempDir dir;
  std::string sky() {
    const CliRun r = run("sky -o " + dir.path("sky.exr") + " --size 128 64 --sun-radius 3");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return dir.path("sky.exr");
  }
};

// --lamp is repeatable (four numbers each) and each lamp is drawn: two lamps over the
// overcast sky make two separate bright spots; a lamp with three numbers is refused.
TEST_F(CompressCli, SkyTakesSeveralLampsOverTheOvercastSky) {
  const CliRun r = run("sky -o " + dir.path("lamps.exr") +
                       " --overcast --zenith 0.5 --lamp 30 90 2 1e4 --lamp 30 270 2 1e4 --size 128 64");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("overcast, 2 lamp(s)"), std::string::npos) << r.output;
  const Image map = read_image(dir.path("lamps.exr"));
  int bright_east = 0, bright_west = 0;
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x)
      if (map.at(x, y).r > 100) (x < map.width / 2 ? bright_east : bright_west)++;
  EXPECT_GT(bright_east, 0);
  EXPECT_GT(bright_west, 0);
  const CliRun bad = run("sky -o " + dir.path("bad.exr") + " --overcast --lamp 30 90 2 --size 128 64");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(dir.path("bad.exr")));
}

TEST_F(CompressCli, SkyLightInfo) {
  const std::string map = sky();
  const CliRun light =
      run("light " + map + " -o " + dir.path("sky.brt") + " --set 162 --free 8 --preview " + dir.path("preview.exr"));
  ASSERT_EQ(light.exit_code, 0) << light.output;
  EXPECT_NE(light.output.find("uniform set: 162 lobes"), std::string::npos) << light.output;
  EXPECT_NE(light.output.find("8 free lobes: "), std::string::npos) << light.output;
  EXPECT_NE(light.output.find("sharp pixels (over 100 x the mean radiance)"), std::string::npos);
  EXPECT_NE(light.output.find("hybrid 162 + 8 free"), std::string::npos);
  EXPECT_NE(light.output.find("spherical harmonics L=12 (169)"), std::string::npos);  // nearest to 170
  const LightingAsset asset = read_lighting_asset(dir.path("sky.brt"));
  EXPECT_EQ(asset.lobes.size(), 170u);
  EXPECT_EQ(asset.free_lobes, 8);
  EXPECT_EQ(asset.basis, LobeBasis::Hybrid);
  EXPECT_LT(asset.errors.relative_l2, asset.sh_errors.relative_l2);
  EXPECT_NEAR(asset.errors.energy_ratio, 1.0, 1e-6);
  // The preview is the fit's pixel averages: its energy is the asset's.
  const Image preview = read_image(dir.path("preview.exr"));
  EXPECT_EQ(preview.width, 128);
  const LatLongGrid grid{preview.width, preview.height};
  double preview_energy = 0;
  for (int y = 0; y < preview.height; ++y)
    for (int x = 0; x < preview.width; ++x) preview_energy += grid.solid_angle(y) * luminance(preview.at(x, y));
  EXPECT_NEAR(preview_energy, luminance(integrate(asset.lobes)), 5e-3 * preview_energy);
  const CliRun info = run("info " + dir.path("sky.brt"));
  EXPECT_EQ(info.exit_code, 0);
  EXPECT_NE(info.output.find("kind: SRBF lighting"), std::string::npos);
  EXPECT_NE(info.output.find("--free 8"), std::string::npos);
  EXPECT_NE(info.output.find("icosphere level 2 + 8 free lobes"), std::string::npos)
      << info.output;  // provenance keeps the command
  // The facts as JSON: the sidecar written with the asset, and info --json of the asset,
  // agree with what the asset holds.
  std::ifstream sidecar_file(dir.path("sky.brt.json"));
  const nlohmann::json sidecar = nlohmann::json::parse(sidecar_file);
  EXPECT_EQ(sidecar["lobes"], 170);
  EXPECT_EQ(sidecar["free_lobes"], 8);
  EXPECT_EQ(sidecar["size"], (nlohmann::json{128, 64}));
  const CliRun facts = run("info --json " + dir.path("sky.brt"));
  ASSERT_EQ(facts.exit_code, 0) << facts.output;
  const nlohmann::json info_json = nlohmann::json::parse(facts.output);
  EXPECT_EQ(info_json["kind"], "SRBF lighting");
  EXPECT_EQ(info_json["lighting"]["lobes"], 170);
  EXPECT_EQ(info_json["lighting"]["basis"], "hybrid");
  EXPECT_DOUBLE_EQ(info_json["lighting"]["errors"]["relative_l2"].get<double>(), asset.errors.relative_l2);
  EXPECT_DOUBLE_EQ(sidecar["hybrid"]["relative_l2"].get<double>(), asset.errors.relative_l2);
  EXPECT_EQ(dir.files(), (std::vector<std::string>{"preview.exr", "sky.brt", "sky.brt.json", "sky.exr"}));
}

TEST_F(CompressCli, NanPixelIsRefusedAndNothingWritten) {
  Image image(32, 16);
  image.rgb[image.index(5, 2)] = std::numeric_limits<float>::quiet_NaN();
  write_image(image, dir.path("nan.exr"));
  const CliRun r = run("light " + dir.path("nan.exr") + " -o " + dir.path("out.brt"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("nan.exr: pixel (x=5, y=2) channel R is NaN"), std::string::npos) << r.output;
  EXPECT_EQ(dir.files(), std::vector<std::string>{"nan.exr"});
}

TEST_F(CompressCli, MissingFileWrongAspectAndBadOptions) {
  CliRun r = run("light " + dir.path("none.exr") + " -o " + dir.path("out.brt"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("none.exr: no such file"), std::string::npos) << r.output;

  write_image(Image(30, 20), dir.path("square.exr"));
  r = run("light " + dir.path("square.exr") + " -o " + dir.path("out.brt"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("not a lat-long map: 30 x 20"), std::string::npos) << r.output;

  const std::string map = sky();
  r = run("light " + map + " -o " + dir.path("out.brt") + " --set 100");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--set 100: expected an icosphere size"), std::string::npos) << r.output;
  r = run("light " + map + " -o " + dir.path("out.brt") + " --bogus 3");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--bogus"), std::string::npos) << r.output;
  r = run("light " + map + " -o " + dir.path("no/such/out.brt") + " --free 8");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("uniform SRBF fit"), std::string::npos);  // refused before any work
  r = run("sky -o " + dir.path("bad.exr") + " --sun-elevation 120");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--sun-elevation 120: expected 0..90"), std::string::npos) << r.output;
  EXPECT_EQ(dir.files(), (std::vector<std::string>{"sky.exr", "square.exr"}));
}

TEST_F(CompressCli, DamagedAssetsAreRefused) {
  const std::string map = sky();
  ASSERT_EQ(run("light " + map + " -o " + dir.path("good.brt") + " --set 42 --free 0").exit_code, 0);
  const std::vector<std::uint8_t> bytes = read_whole_file(dir.path("good.brt"));
  auto write = [&](const std::string& name, const std::vector<std::uint8_t>& b) {
    std::ofstream(dir.path(name), std::ios::binary).write(reinterpret_cast<const char*>(b.data()), b.size());
  };
  write("truncated.brt", {bytes.begin(), bytes.begin() + bytes.size() / 2});
  CliRun r = run("info " + dir.path("truncated.brt"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("truncated.brt: corrupt or truncated"), std::string::npos) << r.output;

  std::vector<std::uint8_t> wrong = bytes;
  wrong[4] = 'Q';
  write("wrong.brt", wrong);
  r = run("info " + dir.path("wrong.brt"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("file identifier is 'QRT1', expected 'BRT1'"), std::string::npos) << r.output;

  write("tiny.brt", {1, 2, 3});
  r = run("info " + dir.path("tiny.brt"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("too short"), std::string::npos) << r.output;
}

TEST_F(CompressCli, TensorCompressDecompressEveryMethod) {
  const Tensor x = test::clustered_tucker_tensor(3, 4, {6, 5}, {2, 2, 2}, 31);
  write_npy(x, dir.path("x.npy"));
  for (const std::string method : {"nsvd", "cta", "kcta"}) {
    const std::string out = dir.path(method + ".brt");
    const CliRun r =
        run("tensor " + dir.path("x.npy") + " -o " + out + " --method " + method + " --ranks 2,2,2 --clusters 3 --k 2");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("method: " + method), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("multiply-adds per element"), std::string::npos);
    const TensorAsset asset = read_tensor_asset(out);
    EXPECT_EQ(asset.model.shape, x.shape());
    if (method != "nsvd") {
      EXPECT_LT(asset.relative_error, 1e-4) << method;  // the clusters are exact
    }
    const CliRun d = run("decompress " + out + " -o " + dir.path(method + ".npy"));
    ASSERT_EQ(d.exit_code, 0) << d.output;
    const Tensor back = read_npy(dir.path(method + ".npy"));
    const Tensor expected = reconstruct(asset.model);
    for (std::size_t i = 0; i < back.size(); ++i) ASSERT_EQ(back[i], expected[i]);
    EXPECT_NE(run("info " + out).output.find("method: " + method), std::string::npos);
  }
}

TEST_F(CompressCli, TensorBadInput) {
  Tensor x({4, 3});
  x[5] = std::numeric_limits<float>::quiet_NaN();
  write_npy(x, dir.path("nan.npy"));
  CliRun r = run("tensor " + dir.path("nan.npy") + " -o " + dir.path("o.brt"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("nan.npy: element 5 (flat C-order index) is NaN"), std::string::npos) << r.output;
  x[5] = 1;
  write_npy(x, dir.path("ok.npy"));
  r = run("tensor " + dir.path("ok.npy") + " -o " + dir.path("o.brt") + " --ranks 1,1,1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("3 ranks given, the tensor 4x3 has 2 modes"), std::string::npos) << r.output;
  r = run("tensor " + dir.path("ok.npy") + " -o " + dir.path("o.brt") + " --method cta --clusters 9");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--clusters 9: expected 1..4"), std::string::npos) << r.output;
  r = run("tensor " + dir.path("ok.npy") + " -o " + dir.path("o.brt") + " --method tucker");
  EXPECT_NE(r.exit_code, 0);
  r = run("decompress " + dir.path("ok.npy") + " -o " + dir.path("o.npy"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("not a brt asset"), std::string::npos) << r.output;
  EXPECT_EQ(dir.files(), (std::vector<std::string>{"nan.npy", "ok.npy"}));
  // A lighting asset is not a tensor model.
  const std::string map = sky();
  ASSERT_EQ(run("light " + map + " -o " + dir.path("l.brt") + " --set 12 --free 0").exit_code, 0);
  r = run("decompress " + dir.path("l.brt") + " -o " + dir.path("o.npy"));
  EXPECT_NE(r.output.find("holds SRBF lighting, expected a tensor model"), std::string::npos) << r.output;
}

// No command overwrites its input or writes into an input dataset; a preview of an unknown
// format is refused before the main output is written.
TEST_F(CompressCli, OutputsThatWouldOverwriteAnInputAreRefused) {
  const std::string map = sky();
  ASSERT_EQ(run("light " + map + " -o " + dir.path("l.brt") + " --set 12 --free 0").exit_code, 0);
  const std::vector<std::string> before = dir.files();
  struct Case {
    std::string arguments, expected;
  };
  const std::vector<Case> cases = {
      {"light " + map + " -o " + map + " --set 12 --free 0", "is also an input"},
      {"light " + map + " -o " + dir.path("x.brt") + " --set 12 --free 0 --preview " + map, "is also an input"},
      {"light " + map + " -o " + dir.path("x.exr") + " --set 12 --free 0 --preview " + dir.path("x.exr"),
       "is the same file as the output"},
      {"light " + map + " -o " + dir.path("x.brt") + " --set 12 --free 0 --preview " + dir.path("p.xyz"),
       "p.xyz: cannot write images with extension '.xyz'"},
      {"decompress " + dir.path("l.brt") + " -o " + dir.path("./l.brt"), "is also an input"},
      {"sky -o " + dir.path("s.xyz"), "s.xyz: cannot write images with extension"},
  };
  for (const Case& c : cases) {
    const CliRun r = run(c.arguments);
    EXPECT_EQ(r.exit_code, 1) << c.arguments;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.arguments << ": " << r.output;
    EXPECT_EQ(dir.files(), before) << c.arguments;
  }
}

// Numbers on the command line: NaN, infinities and signs where none belongs are refused by
// the option parser (exit >= 100), before anything is read or written.
TEST_F(CompressCli, NonFiniteAndNegativeNumbersAreRefused) {
  const std::string npy = dir.path("t.npy");
  write_npy(test::random_tucker({4, 3, 3}, {2, 2, 2}, 1), npy);
  const std::vector<std::string> before = dir.files();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"tensor " + npy + " -o " + dir.path("x.brt") + " --ranks -1,2,2",
       "--ranks: expected a whole number >= 0, got '-1'"},
      {"tensor " + npy + " -o " + dir.path("x.brt") + " --seed -1", "--seed: expected a whole number >= 0"},
      {"tensor " + npy + " -o " + dir.path("x.brt") + " --error-target nan",
       "--error-target: expected a finite number"},
      {"tensor " + npy + " -o " + dir.path("x.brt") + " --threshold 1e999", "--threshold: expected a finite number"},
      {"meso --procedural fiber --tint nan 1 1 -o " + dir.path("m"), "--tint: expected a finite number, got 'nan'"},
      {"meso --procedural fiber --albedo inf -o " + dir.path("m"), "--albedo: "},
      {"import " + dir.path("") + " -o " + dir.path("i") + " --tile-size nan 1", "--tile-size: expected a"},
      {"import " + dir.path("") + " -o " + dir.path("i") + " --tile-size -1 0", "--tile-size: expected a positive"},
  };
  for (const auto& [arguments, expected] : cases) {
    const CliRun r = run(arguments);
    EXPECT_GE(r.exit_code, 100) << arguments;
    EXPECT_NE(r.output.find(expected), std::string::npos) << arguments << ": " << r.output;
    EXPECT_EQ(dir.files(), before) << arguments;
  }
}

// Inputs that are folders or devices are refused before anything is read (/dev/zero would
// otherwise be read forever).
TEST_F(CompressCli, InputsThatAreNoRegularFilesAreRefused) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"light /dev/zero -o " + dir.path("l.brt"), "/dev/zero: is not a regular file"},
      {"light " + dir.path("") + " -o " + dir.path("l.brt"), "is a folder, expected a file"},
      {"tensor /dev/zero -o " + dir.path("t.brt"), "/dev/zero: is not a regular file"},
      {"info /dev/zero", "/dev/zero: is not a regular file"},
      {"decompress " + dir.path("") + " -o " + dir.path("x.npy"), "is a folder, expected a file"},
  };
  for (const auto& [arguments, expected] : cases) {
    const CliRun r = run(arguments);
    EXPECT_EQ(r.exit_code, 1) << arguments;
    EXPECT_NE(r.output.find(expected), std::string::npos) << arguments << ": " << r.output;
  }
  EXPECT_EQ(dir.files(), std::vector<std::string>{});
}

// No failure escapes main or a worker thread: each kind becomes one line and an exit code
// (brt::Error and bad_alloc 1, any other exception 2), never an abort. BRT_TEST_FAULT
// throws each inside the real program, the worker's from inside a parallel loop.
TEST_F(CompressCli, EveryFailureBecomesAMessageAndAnExitCode) {
  struct Case {
    std::string fault, expected;
    int code;
  };
  for (const Case& c :
       std::vector<Case>{{"error", "brt-compress: error: BRT_TEST_FAULT: an input error", 1},
                         {"bad_alloc", "brt-compress: error: out of memory", 1},
                         {"exception", "brt-compress: internal error: BRT_TEST_FAULT", 2},
                         {"worker", "internal error: BRT_TEST_FAULT: a failure in worker iteration 37", 2}}) {
    const CliRun r = test::run_command("BRT_TEST_FAULT=" + c.fault + " " + BRT_COMPRESS + " sky -o " +
                                       dir.path("s.exr") + " --size 64 32");
    EXPECT_EQ(r.exit_code, c.code) << c.fault << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.fault << ": " << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir.path("s.exr")));
  }
}

// An interrupted fit leaves no asset and no temporary behind.
TEST_F(CompressCli, InterruptedLightFitLeavesNothingBehind) {
  const std::string map = dir.path("big.exr");
  ASSERT_EQ(run("sky -o " + map + " --size 1024 512").exit_code, 0);
  const std::vector<std::string> before = dir.files();
  // At once (starting), and once it says what it fits (the map is read, the fit begins).
  for (const char* ready : {"", "fitting "}) {
    const test::SignalledRun r = test::signal_when_ready(
        std::string(BRT_COMPRESS) + " -q light " + map + " -o " + dir.path("l.brt") + " --preview " + dir.path("p.exr"),
        ready, SIGINT);
    EXPECT_EQ(r.exit_code, 130) << ready << ": " << r.output;
    if (*ready) {
      EXPECT_NE(r.output.find("interrupted"), std::string::npos) << r.output;
    }
    EXPECT_EQ(dir.files(), before) << "interrupted at '" << ready << "'";
  }
}

}  // namespace
}  // namespace brt
