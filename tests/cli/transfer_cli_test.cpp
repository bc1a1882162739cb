// brt-compress transfer as a user runs it, on a small Lambert scene: the asset it writes
// (read back and shown by info), the same payload at 1 and 2 threads and after resuming
// interrupted runs, checkpoints kept, refused and removed as documented, bad input refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <cstring>
#include <nlohmann/json.hpp>

#include "core/asset/transfer_asset.h"
#include "core/geometry/obj_writer.h"
#include "core/geometry/procedural_meshes.h"
#include "core/runtime/vertex_radiance.h"
#include "core/srbf/gaussian.h"
#include "core/util/crc.h"
#include "tests/cli/tool_runs.h"
#include "tests/cli/transfer_payload.h"
#include "tests/renderer/render_helpers.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

using test::compress;
using test::expect_same_payload;

class TransferCli : public testing::Test {
 protected:
  test::TempDir dir;
  void SetUp() override {
    write_obj(uv_sphere(0.5, 16, 8), dir.path("ball.obj"), {});
    write_obj(ground_plane(4, 6), dir.path("ground.obj"), {});
    test::write_text(dir.path("scene.json"), R"({"camera": {"eye": [0, 1, 3], "look_at": [0, 0, 0]},
      "materials": {"white": {"type": "lambert", "albedo": [0.7, 0.6, 0.5]}, "grey": {"type": "lambert"}},
      "objects": [{"name": "ball", "mesh": "ball.obj", "material": "white", "transform": {"translate": [0, 0.5, 0]}},
                  {"name": "ground", "mesh": "ground.obj", "material": "grey"}]})");
  }
  // Ranks that keep everything (the vertex rank is clamped to the vertex count): the model
  // must then reproduce the raw transfer.
  const std::string settings =
      " --srbf 162 --directions 2048 --bounces 1 --bounce-directions 256 --ranks 162,400 "
      "--clusters 1";
};

// --ranks auto reaches its target and records the ranks it chose in the sidecar; a variant
// made with --ranks-from that transfer is compressed at the same ranks per object, and a
// transfer without a sidecar is refused naming the missing file.
TEST_F(TransferCli, AutoRanksReachTheTargetAndRanksFromReusesThem) {
  const std::string base = " --srbf 162 --directions 2048 --bounces 1 --bounce-directions 256";
  const test::CommandRun a =
      compress("transfer " + dir.path("scene.json") + base + " --ranks auto --error-target 0.1 -o " + dir.path("a.brt") +
               " --indirect " + dir.path("ai.brt"));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  EXPECT_NE(a.output.find("--ranks auto: lobe rank"), std::string::npos) << a.output;
  const TransferAsset chosen = read_transfer_asset(dir.path("a.brt"));
  for (const TransferObjectAsset& o : chosen.objects) EXPECT_LE(o.compression_error, 0.1) << o.name;
  std::ifstream in(dir.path("a.brt.json"));
  const nlohmann::json facts = nlohmann::json::parse(in);
  EXPECT_EQ(facts["ranks"], "auto");
  EXPECT_DOUBLE_EQ(facts["error_target"].get<double>(), 0.1);
  // Its bounces-only twin is coded at the same ranks, not searched again.
  std::ifstream in_i(dir.path("ai.brt.json"));
  const nlohmann::json twin = nlohmann::json::parse(in_i);
  EXPECT_EQ(twin["first_order"], 1);
  for (std::size_t o = 0; o < facts["objects"].size(); ++o) {
    EXPECT_EQ(twin["objects"][o]["lobe_rank"], facts["objects"][o]["lobe_rank"]);
    EXPECT_EQ(twin["objects"][o]["vertex_rank"], facts["objects"][o]["vertex_rank"]);
  }
  std::size_t searches = 0;
  for (std::size_t at = a.output.find("--ranks auto: lobe rank"); at != std::string::npos;
       at = a.output.find("--ranks auto: lobe rank", at + 1))
    ++searches;
  EXPECT_EQ(searches, facts["objects"].size()) << a.output;  // one search per object, none for the twin
  const test::CommandRun b = compress("transfer " + dir.path("scene.json") + base + " --method kcta --ranks-from " +
                                      dir.path("a.brt") + " -o " + dir.path("b.brt"));
  ASSERT_EQ(b.exit_code, 0) << b.output;
  std::ifstream in_b(dir.path("b.brt.json"));
  const nlohmann::json variant = nlohmann::json::parse(in_b);
  ASSERT_EQ(variant["objects"].size(), facts["objects"].size());
  for (std::size_t o = 0; o < facts["objects"].size(); ++o) {
    EXPECT_EQ(variant["objects"][o]["lobe_rank"], facts["objects"][o]["lobe_rank"]);
    EXPECT_EQ(variant["objects"][o]["vertex_rank"], facts["objects"][o]["vertex_rank"]);
  }
  std::filesystem::copy_file(dir.path("a.brt"), dir.path("bare.brt"));
  const test::CommandRun bare = compress("transfer " + dir.path("scene.json") + base + " --ranks-from " +
                                         dir.path("bare.brt") + " -o " + dir.path("c.brt"));
  EXPECT_NE(bare.exit_code, 0);
  EXPECT_NE(bare.output.find("bare.brt.json: cannot read"), std::string::npos) << bare.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path("c.brt")));
}

// One K-CTA run with --cta-output, --cta-indirect and --direct-output writes, from its one
// precompute, what three runs make: the CTA transfer and its bounce twin (CTA is where
// K-CTA's rounds start), the direct light alone (--bounces 0, by CTA), and the K-CTA
// transfer itself unchanged; each sidecar names its method and orders; with --ranks auto,
// the CTA search's transfer and K-CTA at its ranks, never worse. The options that cannot
// apply are refused before any work.
TEST_F(TransferCli, OneKctaRunAlsoWritesTheCtaAndDirectOnlyTransfersOfSeparateRuns) {
  const std::string base = "transfer " + dir.path("scene.json") +
                           " --srbf 162 --directions 2048 --bounce-directions 256 --ranks 16,3 --clusters 4";
  const test::CommandRun all =
      compress(base + " --bounces 1 --method kcta -o " + dir.path("k.brt") + " --indirect " + dir.path("ki.brt") +
               " --cta-output " + dir.path("c.brt") + " --cta-indirect " + dir.path("ci.brt") + " --direct-output " +
               dir.path("d.brt"));
  ASSERT_EQ(all.exit_code, 0) << all.output;
  ASSERT_EQ(compress(base + " --bounces 1 --method kcta -o " + dir.path("k2.brt") + " --indirect " + dir.path("ki2.brt")).exit_code, 0);
  ASSERT_EQ(compress(base + " --bounces 1 -o " + dir.path("c2.brt") + " --indirect " + dir.path("ci2.brt")).exit_code, 0);
  ASSERT_EQ(compress(base + " --bounces 0 -o " + dir.path("d2.brt")).exit_code, 0);
  for (const char* name : {"k", "ki", "c", "ci", "d"}) {
    SCOPED_TRACE(name);
    expect_same_payload(read_transfer_asset(dir.path(std::string(name) + ".brt")),
                        read_transfer_asset(dir.path(std::string(name) + "2.brt")));
  }
  // The K-CTA coding differs from CTA's (else this shows nothing): its vertices take 2 terms.
  EXPECT_NE(read_transfer_asset(dir.path("k.brt")).objects[0].model.model.term_cluster,
            read_transfer_asset(dir.path("c.brt")).objects[0].model.model.term_cluster);
  const auto facts = [&](const char* name) {
    std::ifstream in(dir.path(name));
    return nlohmann::json::parse(in);
  };
  EXPECT_EQ(facts("c.brt.json")["method"], "cta");
  EXPECT_EQ(facts("k.brt.json")["method"], "kcta");
  EXPECT_EQ(facts("ci.brt.json")["first_order"], 1);
  EXPECT_EQ(facts("d.brt.json")["bounces"], 0);
  EXPECT_EQ(read_transfer_asset(dir.path("d.brt")).bounces, 0);
  // CTA's time leaves out K-CTA's rounds.
  EXPECT_LT(facts("c.brt.json")["seconds"]["compression"].get<double>(),
            facts("k.brt.json")["seconds"]["compression"].get<double>());
  // --ranks auto: CTA's search chooses the ranks, so the pair is a CTA search's transfer and
  // K-CTA at its ranks from the same precompute.
  const std::string scene = "transfer " + dir.path("scene.json") +
                            " --srbf 162 --directions 2048 --bounce-directions 256 --clusters 4 --bounces 1";
  const std::string search = scene + " --ranks auto --error-target 0.1";
  ASSERT_EQ(compress(search + " --method kcta -o " + dir.path("ak.brt") + " --cta-output " + dir.path("ac.brt"))
                .exit_code,
            0);
  ASSERT_EQ(compress(search + " -o " + dir.path("ac2.brt")).exit_code, 0);
  expect_same_payload(read_transfer_asset(dir.path("ac.brt")), read_transfer_asset(dir.path("ac2.brt")));
  const nlohmann::json searched = facts("ac.brt.json"), kcta = facts("ak.brt.json");
  ASSERT_EQ(kcta["objects"].size(), searched["objects"].size());
  for (std::size_t o = 0; o < kcta["objects"].size(); ++o) {
    EXPECT_EQ(kcta["objects"][o]["lobe_rank"], searched["objects"][o]["lobe_rank"]);
    EXPECT_EQ(kcta["objects"][o]["vertex_rank"], searched["objects"][o]["vertex_rank"]);
    // K-CTA keeps a round only when it improves on the CTA it starts from.
    EXPECT_LE(kcta["objects"][o]["relative_error"].get<double>(), searched["objects"][o]["relative_error"].get<double>());
  }
  const test::CommandRun cta = compress(base + " -o " + dir.path("x.brt") + " --cta-output " + dir.path("y.brt"));
  EXPECT_NE(cta.exit_code, 0);
  EXPECT_NE(cta.output.find("--cta-output: expected --method kcta"), std::string::npos) << cta.output;
  const test::CommandRun twin = compress(base + " --method kcta -o " + dir.path("x.brt") + " --cta-output " +
                                         dir.path("y.brt") + " --cta-indirect " + dir.path("z.brt"));
  EXPECT_NE(twin.exit_code, 0);
  EXPECT_NE(twin.output.find("--cta-indirect: expected --cta-output and --indirect"), std::string::npos)
      << twin.output;
  const test::CommandRun direct =
      compress(base + " --bounces 0 -o " + dir.path("x.brt") + " --direct-output " + dir.path("y.brt"));
  EXPECT_NE(direct.exit_code, 0);
  EXPECT_NE(direct.output.find("--direct-output: expected --bounces 1 or 2"), std::string::npos) << direct.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path("x.brt")));
}

// --error-target-of NAME=E: that object searches its own target, the others --error-target
// (each recorded in the sidecar); an object the scene lacks, a malformed value and the
// option without --ranks auto are refused.
TEST_F(TransferCli, AnObjectsOwnErrorTargetIsSearchedForThatObject) {
  const std::string base = " --srbf 162 --directions 2048 --bounces 1 --bounce-directions 256";
  const test::CommandRun r = compress("transfer " + dir.path("scene.json") + base +
                                      " --ranks auto --error-target 0.3 --error-target-of ground=0.02 -o " +
                                      dir.path("a.brt"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir.path("a.brt.json"));
  const nlohmann::json facts = nlohmann::json::parse(in);
  for (const nlohmann::json& o : facts["objects"]) {
    const double target = o["name"] == "ground" ? 0.02 : 0.3;
    EXPECT_DOUBLE_EQ(o["error_target"].get<double>(), target) << o.dump();
    EXPECT_LE(o["relative_error"].get<double>(), target) << o.dump();
    if (o["name"] == "ball") {
      EXPECT_GT(o["relative_error"].get<double>(), 0.02) << "the ball should spend its own budget";
    }
  }
  EXPECT_DOUBLE_EQ(facts["error_targets_of"]["ground"].get<double>(), 0.02);
  for (const auto& [options, message] :
       {std::pair<std::string, std::string>{" --ranks auto --error-target-of wall=0.1", "has no object 'wall'"},
        {" --ranks auto --error-target-of ground=2", "--error-target-of ground=2: expected OBJECT=E"},
        {" --ranks auto --error-target-of ground", "--error-target-of ground: expected OBJECT=E"},
        {" --error-target-of ground=0.1", "an object's target is for --ranks auto"}}) {
    const test::CommandRun bad =
        compress("transfer " + dir.path("scene.json") + base + options + " -o " + dir.path("bad.brt"));
    EXPECT_NE(bad.exit_code, 0) << options;
    EXPECT_NE(bad.output.find(message), std::string::npos) << options << ": " << bad.output;
    EXPECT_FALSE(std::filesystem::exists(dir.path("bad.brt")));
  }
}

TEST_F(TransferCli, WritesATransferAssetTheSameAtAnyThreadCount) {
  const test::CommandRun r = compress("transfer " + dir.path("scene.json") + settings + " -o " + dir.path("t.brt"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const TransferAsset t = read_transfer_asset(dir.path("t.brt"));
  ASSERT_EQ(t.objects.size(), 2u);
  EXPECT_EQ(t.bounces, 1);
  EXPECT_EQ(t.objects[0].name, "ball");
  EXPECT_EQ(t.objects[0].material, "lambert");
  EXPECT_EQ(t.objects[0].light_basis_size, 1u);
  EXPECT_EQ(t.objects[0].model.model.shape, (std::vector<std::size_t>{3, 162, t.objects[0].vertex_count}));
  // Up to the principal directions the clustering takes as float rounding (eigenvalues
  // below 1e-6 of the largest): at most sqrt(vertices x 1e-6) of the norm; measured 2e-3.
  EXPECT_LT(t.objects[0].compression_error, std::sqrt(t.objects[0].vertex_count * 1e-6));
  EXPECT_LT(t.objects[0].projection_error, 0.1);
  const test::CommandRun info = compress("info " + dir.path("t.brt"));
  EXPECT_NE(info.output.find("kind: radiance transfer"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("object 'ground': 49 vertices"), std::string::npos) << info.output;
  const test::CommandRun one =
      compress("--threads 1 transfer " + dir.path("scene.json") + settings + " -o " + dir.path("t1.brt"));
  ASSERT_EQ(one.exit_code, 0) << one.output;
  // The payload is the same (the provenance's command line differs by --threads).
  expect_same_payload(t, read_transfer_asset(dir.path("t1.brt")));
  EXPECT_FALSE(std::filesystem::exists(dir.path("t.brt.checkpoint")));  // removed on completion
}

// The whole asset, byte for byte, at 1, 2 and 3 threads (OMP_NUM_THREADS, so that the
// provenance's command line is the same too), on a scene with a holed bi-scale plate (the
// VOTF's occlusion filter), a coloured Lambert ball and ground, two RGB bounces and 642
// lobes: products of that depth are where a thread-count-dependent blocking (Eigen's own
// threading, before it was switched off) changed float sums.
TEST_F(TransferCli, TheAssetIsByteIdenticalAtOneTwoAndThreeThreads) {
  ASSERT_EQ(compress("meso --procedural roughhole --param radius=0.3 --views icosa:1 --lights icosa:1 --res 8 "
                     "--spp 1 --bounces 0 -o " +
                     dir.path("hole_ds"))
                .exit_code,
            0);
  ASSERT_EQ(compress("material " + dir.path("hole_ds") + " --clusters 2 -o " + dir.path("hole.brt")).exit_code, 0);
  write_obj(ground_plane(1, 4), dir.path("plate.obj"), {});
  test::write_text(dir.path("holes.json"), R"({"camera": {"eye": [0, 1, 3], "look_at": [0, 0, 0]},
      "materials": {"white": {"type": "lambert", "albedo": [0.7, 0.6, 0.5]}, "grey": {"type": "lambert"},
                    "hole": {"type": "bi_scale", "asset": "hole.brt", "tile_size": 0.25}},
      "objects": [{"name": "ball", "mesh": "ball.obj", "material": "white", "transform": {"translate": [0, 0.5, 0]}},
                  {"name": "plate", "mesh": "plate.obj", "material": "hole", "transform": {"translate": [0, 1.2, 0]}},
                  {"name": "ground", "mesh": "ground.obj", "material": "grey"}]})");
  std::vector<std::string> assets;
  for (const int threads : {1, 2, 3}) {
    const test::CommandRun r = test::run_command(
        "OMP_NUM_THREADS=" + std::to_string(threads) + " " + BRT_COMPRESS + " -q transfer " + dir.path("holes.json") +
        " --directions 2048 --bounce-directions 256 --clusters 3 -o " + dir.path("t.brt"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(dir.path("t.brt"), std::ios::binary);
    assets.emplace_back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(assets[0].size(), 100000u);
  EXPECT_TRUE(assets[0] == assets[1]) << "1 and 2 threads";
  EXPECT_TRUE(assets[0] == assets[2]) << "1 and 3 threads";
  EXPECT_EQ(read_transfer_asset(dir.path("t.brt")).bounces, 2);
}

// Interrupted in the direct stage, the reduction, bounce 1 and bounce 2 (after 2, 6, 10 and
// 14 chunks of 64 vertices: the ball's 153 and the ground's 49 vertices make 3 + 1 chunks
// per stage), each run resumed gives the uninterrupted payload.
TEST_F(TransferCli, ResumedRunsGiveTheUninterruptedResult) {
  std::string two_bounces = settings + " --checkpoint-every 64";
  two_bounces.replace(two_bounces.find("--bounces 1"), 11, "--bounces 2");
  const test::CommandRun whole =
      compress("transfer " + dir.path("scene.json") + two_bounces + " -o " + dir.path("w.brt"));
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  const TransferAsset reference = read_transfer_asset(dir.path("w.brt"));
  for (const int chunks : {2, 6, 10, 14}) {
    SCOPED_TRACE("interrupted after " + std::to_string(chunks) + " chunks");
    const std::string out = dir.path("r" + std::to_string(chunks) + ".brt"),
                      command = "transfer " + dir.path("scene.json") + two_bounces + " -o " + out;
    const test::CommandRun stopped = test::run_command("BRT_TEST_INTERRUPT_AFTER_CHUNKS=" + std::to_string(chunks) +
                                                       " " + BRT_COMPRESS + " -q " + command);
    EXPECT_EQ(stopped.exit_code, 130) << stopped.output;
    EXPECT_NE(stopped.output.find("is kept: continue with"), std::string::npos) << stopped.output;
    EXPECT_NE(stopped.output.find("--resume"), std::string::npos) << stopped.output;
    EXPECT_FALSE(std::filesystem::exists(out));
    ASSERT_TRUE(std::filesystem::exists(out + ".checkpoint/state.json"));
    // A fresh run does not start over it, and --resume with other settings is refused.
    const test::CommandRun fresh = compress(command);
    EXPECT_NE(fresh.exit_code, 0);
    EXPECT_NE(fresh.output.find("add --resume to continue it"), std::string::npos) << fresh.output;
    const test::CommandRun other = compress(command + " --seed 2 --resume");
    EXPECT_NE(other.exit_code, 0);
    EXPECT_NE(other.output.find("seed (checkpoint 1, now 2)"), std::string::npos) << other.output;
    const test::CommandRun resumed = compress(command + " --resume");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    expect_same_payload(reference, read_transfer_asset(out));
    EXPECT_FALSE(std::filesystem::exists(out + ".checkpoint"));
  }
  const test::CommandRun nothing =
      compress("transfer " + dir.path("scene.json") + two_bounces + " --resume -o " + dir.path("none.brt"));
  EXPECT_NE(nothing.exit_code, 0);
  EXPECT_NE(nothing.output.find("--resume: no checkpoint"), std::string::npos) << nothing.output;
}

// A damaged checkpoint is never used: on --resume every chunk is checked (its CRC-32, its
// length, finite values; the file's header against the layout this run writes), and from
// the first bad chunk of a stage its records are computed again, saying so. Interrupted in
// bounce 1 (after 10 chunks of 64: the lobe sample, the direct order and half of bounce 1
// of the ball), then: a flipped byte in the ball's complete sample, the ball's bounce-1
// file cut inside its second chunk, the ground's direct file deleted, and a NaN written into
// the ball's direct records with their checksum made to match. The resumed asset equals the
// uninterrupted one.
TEST_F(TransferCli, ResumeRecomputesDamagedCheckpointRecords) {
  std::string two_bounces = settings + " --checkpoint-every 64";
  two_bounces.replace(two_bounces.find("--bounces 1"), 11, "--bounces 2");
  ASSERT_EQ(compress("transfer " + dir.path("scene.json") + two_bounces + " -o " + dir.path("w.brt")).exit_code, 0);
  const std::string out = dir.path("r.brt"),
                    command = "transfer " + dir.path("scene.json") + two_bounces + " -o " + out;
  const test::CommandRun stopped =
      test::run_command("BRT_TEST_INTERRUPT_AFTER_CHUNKS=10 " + std::string(BRT_COMPRESS) + " -q " + command);
  ASSERT_EQ(stopped.exit_code, 130) << stopped.output;
  const std::string folder = out + ".checkpoint/";
  auto bytes_of = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  auto record_bytes = [](const std::string& file) {
    std::uint64_t n = 0;
    std::memcpy(&n, file.data() + 16, 8);  // after the magic, the version and a reserved word
    return std::size_t(n);
  };
  constexpr std::size_t kHeader = 48;
  std::string sample = bytes_of(folder + "sample-0.bin");
  sample[kHeader + 70 * record_bytes(sample) + 30] ^= 0x10;
  test::write_text(folder + "sample-0.bin", sample);
  const std::string bounce = bytes_of(folder + "bounce1-0.bin");
  test::write_text(folder + "bounce1-0.bin", bounce.substr(0, kHeader + 100 * record_bytes(bounce)));
  std::filesystem::remove(folder + "direct-1.bin");
  std::string direct = bytes_of(folder + "direct-0.bin");
  const std::size_t record = record_bytes(direct);
  const float nan = std::nanf("");
  std::memcpy(&direct[kHeader + 3 * record + 40], &nan, 4);
  test::write_text(folder + "direct-0.bin", direct);
  nlohmann::json state = nlohmann::json::parse(bytes_of(folder + "state.json"));
  state["direct/0"]["chunks"][0] = bytes_crc32(direct.data() + kHeader, 64 * record);
  test::write_text(folder + "state.json", state.dump());

  const test::CommandRun resumed = compress(command + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("sample-0.bin: records 64..127 do not match their checksum: computing it again "
                                "from record 64"),
            std::string::npos)
      << resumed.output;
  EXPECT_NE(resumed.output.find("bounce1-0.bin: records 64..127 are cut off"), std::string::npos) << resumed.output;
  EXPECT_NE(resumed.output.find("direct-1.bin: missing"), std::string::npos) << resumed.output;
  EXPECT_NE(resumed.output.find("direct-0.bin: record 3 holds a non-finite value"), std::string::npos)
      << resumed.output;
  expect_same_payload(read_transfer_asset(dir.path("w.brt")), read_transfer_asset(out));
}

// Records are read only as the layout they were written in: a settings.json edited to
// match a run with another lobe rank resumes that run, and the direct records of rank 162
// in the checkpoint (the file's header says so) are computed again at rank 100. The lobe
// sample's records do not depend on the rank and are kept. An unreadable state.json loses
// the progress, not the run.
TEST_F(TransferCli, ResumeReadsRecordsOnlyInTheLayoutTheyWereWrittenIn) {
  const std::string base = " --srbf 162 --directions 2048 --bounces 0 --clusters 1 --checkpoint-every 64";
  const std::string out = dir.path("r.brt"), folder = out + ".checkpoint/";
  const test::CommandRun stopped =
      test::run_command("BRT_TEST_INTERRUPT_AFTER_CHUNKS=6 " + std::string(BRT_COMPRESS) + " -q transfer " +
                        dir.path("scene.json") + base + " --ranks 162,400 -o " + out);
  ASSERT_EQ(stopped.exit_code, 130) << stopped.output;
  std::ifstream in(folder + "settings.json");
  nlohmann::json s = nlohmann::json::parse(in);
  s["ranks"] = "100,400";
  test::write_text(folder + "settings.json", s.dump());
  const std::string rank100 = "transfer " + dir.path("scene.json") + base + " --ranks 100,400 -o ";
  const test::CommandRun resumed = compress(rank100 + out + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("direct-0.bin: records of 672 bytes"), std::string::npos) << resumed.output;
  EXPECT_EQ(resumed.output.find("sample-0.bin"), std::string::npos) << resumed.output;
  ASSERT_EQ(compress(rank100 + dir.path("fresh.brt")).exit_code, 0);
  expect_same_payload(read_transfer_asset(dir.path("fresh.brt")), read_transfer_asset(out));

  ASSERT_EQ(test::run_command("BRT_TEST_INTERRUPT_AFTER_CHUNKS=3 " + std::string(BRT_COMPRESS) + " -q " + rank100 +
                              dir.path("g.brt"))
                .exit_code,
            130);
  test::write_text(dir.path("g.brt.checkpoint/state.json"), "{not json");
  const test::CommandRun garbled = compress(rank100 + dir.path("g.brt") + " --resume");
  ASSERT_EQ(garbled.exit_code, 0) << garbled.output;
  EXPECT_NE(garbled.output.find("state.json: not a valid checkpoint file"), std::string::npos) << garbled.output;
  expect_same_payload(read_transfer_asset(dir.path("fresh.brt")), read_transfer_asset(dir.path("g.brt")));
}

// A checkpoint is refused when an input changed: here the ground's albedo (the scene file).
TEST_F(TransferCli, ResumeRefusesACheckpointOfOtherInputs) {
  const std::string command =
      "transfer " + dir.path("scene.json") + settings + " --checkpoint-every 64 -o " + dir.path("x.brt");
  const test::CommandRun stopped =
      test::run_command("BRT_TEST_INTERRUPT_AFTER_CHUNKS=1 " + std::string(BRT_COMPRESS) + " -q " + command);
  ASSERT_EQ(stopped.exit_code, 130) << stopped.output;
  std::ifstream in(dir.path("scene.json"));
  std::string scene((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string grey = "\"grey\": {\"type\": \"lambert\"}";
  scene.replace(scene.find(grey), grey.size(), "\"grey\": {\"type\": \"lambert\", \"albedo\": [0.2, 0.2, 0.2]}");
  test::write_text(dir.path("scene.json"), scene);
  const test::CommandRun resumed = compress(command + " --resume");
  EXPECT_NE(resumed.exit_code, 0);
  EXPECT_NE(resumed.output.find("scene_crc (checkpoint"), std::string::npos) << resumed.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path("x.brt")));
}

TEST_F(TransferCli, RefusesOtherMaterialsAndRunsAboveTheMemoryLimit) {
  test::write_text(dir.path("metal.json"), R"({"camera": {"eye": [0, 1, 3], "look_at": [0, 0, 0]},
      "materials": {"metal": {"type": "conductor"}},
      "objects": [{"name": "ball", "mesh": "ball.obj", "material": "metal"}]})");
  const test::CommandRun metal = compress("transfer " + dir.path("metal.json") + " -o " + dir.path("m.brt"));
  EXPECT_NE(metal.exit_code, 0);
  EXPECT_NE(metal.output.find("object 'ball': material 'metal' cannot take part"), std::string::npos) << metal.output;
  const test::CommandRun big =
      compress("transfer " + dir.path("scene.json") + " --memory-limit 0.01 -o " + dir.path("big.brt"));
  EXPECT_NE(big.exit_code, 0);
  EXPECT_NE(big.output.find("above the limit of 0.01 GB (--memory-limit)"), std::string::npos) << big.output;
  const test::CommandRun zero =
      compress("transfer " + dir.path("scene.json") + " --ranks 0,12 -o " + dir.path("zero.brt"));
  EXPECT_NE(zero.exit_code, 0);
  EXPECT_NE(zero.output.find("--ranks 0,12: expected \"auto\" or 2 ranks of at least 1"), std::string::npos) << zero.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path("zero.brt.checkpoint")));
  EXPECT_FALSE(std::filesystem::exists(dir.path("m.brt")));
  EXPECT_FALSE(std::filesystem::exists(dir.path("big.brt")));
}

// The transfer never replaces a file its scene reads (checked before the precompute, not
// only against the scene file): its meshes, its material asset; its output must be a .brt
// file, and an existing folder is refused at once, before the scene is even loaded.
TEST_F(TransferCli, OutputsThatWouldReplaceAFileTheSceneReadsAreRefused) {
  ASSERT_EQ(compress("meso --procedural roughhole --views icosa:1 --lights icosa:1 --res 8 --spp 1 --bounces 0 -o " +
                     dir.path("hole_ds"))
                .exit_code,
            0);
  ASSERT_EQ(compress("material " + dir.path("hole_ds") + " -o " + dir.path("hole.brt")).exit_code, 0);
  test::write_text(dir.path("holes.json"), R"({"camera": {"eye": [0, 1, 3], "look_at": [0, 0, 0]},
      "materials": {"hole": {"type": "bi_scale", "asset": "hole.brt", "tile_size": 0.25}},
      "objects": [{"name": "plate", "mesh": "ground.obj", "material": "hole"}]})");
  std::filesystem::create_directory(dir.path("folder.brt"));
  const std::vector<std::string> before = dir.files();
  struct Case {
    std::string output, expected;
  };
  for (const Case& c : std::vector<Case>{{"hole.brt", "hole.brt: is also an input"},
                                         {"ground.obj", "ground.obj: --output must end in .brt"},
                                         {"holes.json", "holes.json: --output must end in .brt"},
                                         {"folder.brt", "folder.brt: is a folder"}}) {
    const test::CommandRun r = compress("transfer " + dir.path("holes.json") + " -o " + dir.path(c.output));
    EXPECT_EQ(r.exit_code, 1) << c.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << r.output;
    EXPECT_EQ(dir.files(), before) << c.output;
  }
}

// BRT run-time step 1 on the asset: a lone Lambert plane (nothing occludes it, no
// bounces) lit by free lobes of very different widths that are not the transfer's own:
// r_p = T_p A l is the irradiance at every vertex, sum_j w_j (clamped cosine integral of
// lobe j), within the asset's reported projection and compression errors. Turning the
// lighting turns the irradiance the same way (relighting without a new precompute).
TEST_F(TransferCli, VertexRadianceOfALambertPlaneIsTheAnalyticIrradiance) {
  test::write_text(dir.path("plane.json"), R"({"camera": {"eye": [0, 1, 3], "look_at": [0, 0, 0]},
      "materials": {"white": {"type": "lambert", "albedo": [0.7, 0.6, 0.5]}},
      "objects": [{"name": "plane", "mesh": "ground.obj", "material": "white"}]})");
  const test::CommandRun r = compress("transfer " + dir.path("plane.json") + " --bounces 0 -o " + dir.path("t.brt"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const TransferAsset t = read_transfer_asset(dir.path("t.brt"));
  VertexRadiance radiance(t, 0);
  ASSERT_EQ(radiance.rows(), 3u);
  const LobeSet light = {{normalized(Vec3{0.3, 1, 0.2}), 8, {2, 1, 0.5}},
                         {normalized(Vec3{-1, 0.4, 0.3}), 200, {5, 5, 5}},
                         {normalized(Vec3{0.2, -1, 0.1}), 30, {9, 9, 9}}};  // below the plane: no light
  const Vec3 up{0, 1, 0};
  EXPECT_LT(t.objects[0].compression_error, 1e-4);  // every vertex the same: rank 1
  const double allowed = t.objects[0].projection_error + t.objects[0].compression_error + 1e-3;
  for (const double angle : {0.0, 0.7}) {
    const Rotation turn = Rotation::axis_angle({0, 0, 1}, angle);
    const LobeSet lit = rotated(light, turn);
    radiance.relight(lit);
    Rgb expected{0, 0, 0};
    for (const Lobe& l : lit)
      expected = expected + gaussian_srbf_clamped_cosine_integral(dot(l.centre, up), l.bandwidth) * l.weight;
    ASSERT_GT(expected.r, 0.01);
    for (std::size_t v = 0; v < radiance.vertex_count(); ++v) {
      const float* e = radiance.at(v);
      ASSERT_NEAR(e[0], expected.r, allowed * expected.r) << "vertex " << v << " angle " << angle;
      ASSERT_NEAR(e[1], expected.g, allowed * expected.g) << "vertex " << v;
      ASSERT_NEAR(e[2], expected.b, allowed * expected.b) << "vertex " << v;
    }
  }
}

}  // namespace
}  // namespace brt
