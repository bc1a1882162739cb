// brt-compress-mpi transfer under mpirun, as a user runs it on several processes: the asset
// equals brt-compress's value for value at 1, 2 and 3 processes (and the small bunny's BRT
// images from them are the same bit for bit), a run interrupted on 2 resumes on 3 to the
// same asset, a job whose process 2 is killed stops and resumes on 2, a process with other settings stops the job naming itself, and commands other
// than transfer are refused on several processes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/asset/transfer_asset.h"
#include "core/image/image_io.h"
#include "core/geometry/obj_writer.h"
#include "core/geometry/procedural_meshes.h"
#include "tests/cli/tool_runs.h"
#include "tests/cli/transfer_payload.h"
#include "tests/support/mesh_files.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

using test::expect_same_payload;

// Root in CI's containers; more processes than cores on a 2-core machine; shared memory
// copied through a buffer (a container may forbid the single-copy one's ptrace access).
const std::string kMpirun = "mpirun --allow-run-as-root --oversubscribe --mca btl_vader_single_copy_mechanism none";

test::CommandRun mpirun(int processes, const std::string& arguments, const std::string& environment = "") {
  return test::run_command(kMpirun + " " + environment + " -np " + std::to_string(processes) + " " + BRT_COMPRESS_MPI +
                           " -q " + arguments);
}

nlohmann::json sidecar(const std::string& asset) {
  std::ifstream in(asset + ".json");
  return nlohmann::json::parse(in);
}

class TransferMpiCli : public testing::Test {
 public:
  test::TempDir dir;
  std::string transfer;
  void SetUp() override {
    // The ground's 4225 vertices put every second one in its lobe sample: the direct stage
    // both reads sample records (process 0) or integrates them again (the others) and
    // integrates the rest.
    write_obj(uv_sphere(0.5, 16, 8), dir.path("ball.obj"), {});
    write_obj(ground_plane(4, 64), dir.path("ground.obj"), {});
    test::write_text(dir.path("scene.json"), R"({"camera": {"eye": [0, 1, 3], "look_at": [0, 0, 0]},
      "materials": {"white": {"type": "lambert", "albedo": [0.7, 0.6, 0.5]}, "grey": {"type": "lambert"}},
      "objects": [{"name": "ball", "mesh": "ball.obj", "material": "white", "transform": {"translate": [0, 0.5, 0]}},
                  {"name": "ground", "mesh": "ground.obj", "material": "grey"}]})");
    transfer = "transfer " + dir.path("scene.json") +
               " --srbf 162 --directions 512 --bounces 2 --bounce-directions 64 --ranks 16,4 --clusters 3"
               " --checkpoint-every 256";
  }
};

TEST_F(TransferMpiCli, TheAssetIsTheOneProcessAssetAtOneTwoAndThreeProcesses) {
  const test::CommandRun alone = test::compress(transfer + " -o " + dir.path("alone.brt"));
  ASSERT_EQ(alone.exit_code, 0) << alone.output;
  const TransferAsset reference = read_transfer_asset(dir.path("alone.brt"));
  std::uint64_t bounce_bytes_before = 0;
  for (const int n : {1, 2, 3}) {
    SCOPED_TRACE(std::to_string(n) + " processes");
    const std::string out = dir.path("p" + std::to_string(n) + ".brt");
    const test::CommandRun run = mpirun(n, transfer + " -o " + out);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    expect_same_payload(reference, read_transfer_asset(out));
    const nlohmann::json facts = sidecar(out);
    EXPECT_EQ(facts["processes"], n);
    // Every stage's records reach process 0, and the orders the bounces read reach every
    // other process: more processes, more bytes.
    const std::uint64_t bounce_bytes = facts["exchanged_bytes"]["bounces"].get<std::uint64_t>();
    if (n == 1)
      EXPECT_EQ(bounce_bytes, 0u);
    else
      EXPECT_GT(bounce_bytes, bounce_bytes_before);
    bounce_bytes_before = bounce_bytes;
    EXPECT_EQ(std::filesystem::exists(out + ".checkpoint"), false);  // removed on completion
  }
}

// The compression is dealt out too (vertex blocks and clusters): K-CTA with its CTA coding,
// a rank search, the bounce twin and the direct light alone, each the one-process coding.
TEST_F(TransferMpiCli, EveryCodingIsTheOneProcessCodingOnThreeProcesses) {
  std::string searched = transfer;
  searched.replace(searched.find(" --ranks 16,4"), 13, " --ranks auto --error-target 0.15");
  const std::string codings = " --method kcta --k 2";
  const auto outputs = [&](const std::string& name) {
    return " -o " + dir.path(name + ".brt") + " --cta-output " + dir.path(name + "_cta.brt") + " --indirect " +
           dir.path(name + "_indirect.brt") + " --cta-indirect " + dir.path(name + "_cta_indirect.brt") +
           " --direct-output " + dir.path(name + "_direct.brt");
  };
  const test::CommandRun alone = test::compress(searched + codings + outputs("alone"));
  ASSERT_EQ(alone.exit_code, 0) << alone.output;
  const test::CommandRun three = mpirun(3, searched + codings + outputs("three"));
  ASSERT_EQ(three.exit_code, 0) << three.output;
  for (const char* suffix : {"", "_cta", "_indirect", "_cta_indirect", "_direct"}) {
    SCOPED_TRACE(suffix);
    expect_same_payload(read_transfer_asset(dir.path(std::string("alone") + suffix + ".brt")),
                        read_transfer_asset(dir.path(std::string("three") + suffix + ".brt")));
  }
  // The processes exchanged the codings' work (bases, terms): more than nothing.
  EXPECT_GT(sidecar(dir.path("three.brt"))["exchanged_bytes"]["compression"].get<std::uint64_t>(), 0u);
}

// A job stopped by a fault (`environment`) on `processes`, then resumed on `resumed_on`:
// the stopped job writes no asset and keeps its checkpoint, and the resumed one writes
// the uninterrupted asset. Returns both runs' output for the fault's own checks.
std::pair<test::CommandRun, test::CommandRun> stop_and_resume(TransferMpiCli& t, int processes,
                                                              const std::string& environment, int resumed_on) {
  const test::CommandRun alone = test::compress(t.transfer + " -o " + t.dir.path("alone.brt"));
  EXPECT_EQ(alone.exit_code, 0) << alone.output;
  const std::string out = t.dir.path("stopped.brt");
  const test::CommandRun stopped = mpirun(processes, t.transfer + " -o " + out, environment);
  EXPECT_NE(stopped.exit_code, 0) << stopped.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_TRUE(std::filesystem::exists(out + ".checkpoint/state.json")) << stopped.output;
  const test::CommandRun resumed = mpirun(resumed_on, t.transfer + " -o " + out + " --resume");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  if (resumed.exit_code == 0) {
    EXPECT_EQ(sidecar(out)["resumed"], true);
    expect_same_payload(read_transfer_asset(t.dir.path("alone.brt")), read_transfer_asset(out));
  }
  return {stopped, resumed};
}

// Stopped by an interrupt on process 0 after 20 chunks (the lobe sample's 10, then in the
// direct stage), the job ends with the checkpoint kept; resumed on 3 processes it gives the
// uninterrupted asset.
TEST_F(TransferMpiCli, ARunInterruptedOnTwoProcessesResumesOnThree) {
  const auto [stopped, resumed] = stop_and_resume(*this, 2, "-x BRT_TEST_INTERRUPT_AFTER_CHUNKS=20", 3);
  // The lobe sample was complete: the resumed job traced none of it.
  EXPECT_NE(resumed.output.find("work of this run: sample 0 rays"), std::string::npos) << resumed.output;
}

// Process 2 of 3 is killed in the middle of a stage (SIGKILL after its 3rd chunk, as a lost
// node): the job stops rather than waiting for it, mpirun names the process and the signal,
// and the checkpoint process 0 kept of the rounds before resumes on 2 processes.
TEST_F(TransferMpiCli, AJobWithAKilledProcessStopsAndResumesOnTwo) {
  const auto [killed, resumed] = stop_and_resume(*this, 3, "-x BRT_TEST_KILL_PROCESS=2:3", 2);
  EXPECT_NE(killed.output.find("rank 2"), std::string::npos) << killed.output;
  EXPECT_NE(killed.output.find("signal 9"), std::string::npos) << killed.output;
}

// Process 1 runs with another seed (mpirun's "A : B" form): the job stops, process 1 naming
// itself and the setting, and writes nothing.
TEST_F(TransferMpiCli, AProcessWithOtherSettingsStopsTheJobNamingItself) {
  const std::string out = dir.path("x.brt");
  const test::CommandRun run = test::run_command(
      kMpirun + " -np 1 " + BRT_COMPRESS_MPI + " -q " + transfer + " -o " +
      out + " : -np 1 " + BRT_COMPRESS_MPI + " -q " + transfer + " --seed 2 -o " + out);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("brt-compress-mpi (process 1 of 2): error: process 1 of 2: its 'seed' is 2, process 0's 1"),
            std::string::npos)
      << run.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(TransferMpiCli, OtherCommandsAreRefusedOnSeveralProcesses) {
  const test::CommandRun run = mpirun(2, "sky -o " + dir.path("sky.exr"));
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("sky: only `transfer` runs on several processes"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path("sky.exr")));
  // On one process it is brt-compress.
  EXPECT_EQ(mpirun(1, "sky --size 16 8 -o " + dir.path("sky.exr")).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir.path("sky.exr")));
}

// The committed small bunny (its assets built by scripts/build-scenes.sh in a copy of the
// scenes folder) under its sky: its transfer on 1, 2 and 3 processes, and BRT's images of
// the three equal to those of brt-compress's transfer, pixel for pixel.
TEST(TransferMpiScenes, TheSmallBunnysBrtImagesAreTheSameOnOneTwoAndThreeProcesses) {
  test::TempDir dir;
  const test::CommandRun built = test::run_command(test::copy_scene(dir, "bunny_sponge_small", "small.json"));
  ASSERT_EQ(built.exit_code, 0) << built.output;
  const test::CommandRun light =
      test::compress("light " + dir.path("env/sky.exr") + " --set 42 --free 4 -o " + dir.path("sky.brt"));
  ASSERT_EQ(light.exit_code, 0) << light.output;
  const std::string transfer = "transfer " + dir.path("small.json") +
                               " --srbf 162 --directions 512 --bounces 1 --bounce-directions 64 --ranks 16,4"
                               " --clusters 5 --checkpoint-every 256";
  const auto image = [&](const std::string& asset) {
    const std::string out = asset.substr(0, asset.size() - 4) + ".exr";
    const test::CommandRun r = test::render(dir.path("small.json") + " --mode brt --transfer " + asset +
                                            " --lighting " + dir.path("sky.brt") + " --spp 1 -o " + out);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return read_image(out).rgb;
  };
  const test::CommandRun alone = test::compress(transfer + " -o " + dir.path("alone.brt"));
  ASSERT_EQ(alone.exit_code, 0) << alone.output;
  const std::vector<float> reference = image(dir.path("alone.brt"));
  double sum = 0;
  for (const float v : reference) sum += v;
  ASSERT_GT(sum / double(reference.size()), 0.05);  // a lit bunny, not an empty frame
  for (const int n : {1, 2, 3}) {
    SCOPED_TRACE(std::to_string(n) + " processes");
    const std::string out = dir.path("p" + std::to_string(n) + ".brt");
    const test::CommandRun run = mpirun(n, transfer + " -o " + out);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    expect_same_payload(read_transfer_asset(dir.path("alone.brt")), read_transfer_asset(out));
    EXPECT_TRUE(image(out) == reference);
  }
}

}  // namespace
}  // namespace brt
