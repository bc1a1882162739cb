// The .brt container: round trips, and every kind of damaged file refused cleanly.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <random>

#include "brt_generated.h"
#include "core/asset/lighting_asset.h"
#include "core/asset/material_asset.h"
#include "core/asset/tensor_asset.h"
#include "core/asset/transfer_asset.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "tests/support/error_of.h"
#include "tests/support/synthetic_tensor.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

using test::error_of;

LightingAsset sample_lighting() {
  LightingAsset a;
  a.basis = LobeBasis::Hybrid;
  a.icosphere_level = 3;
  a.free_lobes = 1;
  a.lobes = {{{0, 1, 0}, 72.5, {1, 2, 3}}, {normalized({1, 1, 0}), 5e4, {1e5, 9e4, 8e4}}};
  a.source_width = 1024;
  a.source_height = 512;
  a.errors = {0.1, 1.001, 0.004, 0.02};
  a.uniform_relative_l2_error = 0.9;
  a.sh_order = 1;
  a.sh_errors = {0.99, 1.0, 0.3, 0.5};
  a.negative_pixels_clamped = 5;
  return a;
}

Provenance sample_provenance() {
  const char* argv[] = {"brt-compress", "light", "sky.exr"};
  return make_provenance(3, argv, {{"set", "642"}});
}

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

TEST(LightingAsset, RoundTrips) {
  test::TempDir dir;
  write_lighting_asset(dir.path("l.brt"), sample_lighting(), sample_provenance());
  Provenance provenance;
  const LightingAsset back = read_lighting_asset(dir.path("l.brt"), &provenance);
  const LightingAsset expected = sample_lighting();
  ASSERT_EQ(back.lobes.size(), 2u);
  EXPECT_EQ(back.lobes[1].bandwidth, 5e4);
  EXPECT_EQ(back.lobes[1].weight.r, 1e5);
  EXPECT_EQ(back.lobes[1].centre.x, expected.lobes[1].centre.x);
  EXPECT_EQ(back.basis, LobeBasis::Hybrid);
  EXPECT_EQ(back.icosphere_level, 3);
  EXPECT_EQ(back.free_lobes, 1);
  EXPECT_EQ(back.errors.relative_l2, 0.1);
  EXPECT_EQ(back.errors.irradiance, 0.004);
  EXPECT_EQ(back.sh_errors.glossy, 0.5);
  EXPECT_EQ(back.negative_pixels_clamped, 5u);
  EXPECT_EQ(provenance.command_line, "brt-compress light sky.exr");
  EXPECT_EQ(provenance.parameters.at(0).second, "642");
  EXPECT_EQ(dir.files(), std::vector<std::string>{"l.brt"});
  const std::string info = describe_asset(dir.path("l.brt"));
  EXPECT_NE(info.find("SRBF lighting"), std::string::npos);
  EXPECT_NE(info.find("lobes: 2"), std::string::npos);
}

TEST(LightingAsset, RefusesEveryTruncation) {
  test::TempDir dir;
  write_lighting_asset(dir.path("l.brt"), sample_lighting(), sample_provenance());
  const std::vector<std::uint8_t> bytes = read_whole_file(dir.path("l.brt"));
  for (std::size_t size = 0; size < bytes.size(); ++size) {
    write_bytes(dir.path("t.brt"), {bytes.begin(), bytes.begin() + size});
    EXPECT_NE(error_of([&] { read_lighting_asset(dir.path("t.brt")); }), "") << "size " << size;
  }
}

TEST(LightingAsset, CorruptBytesNeverCrashTheReader) {
  test::TempDir dir;
  write_lighting_asset(dir.path("l.brt"), sample_lighting(), sample_provenance());
  const std::vector<std::uint8_t> bytes = read_whole_file(dir.path("l.brt"));
  std::mt19937 rng(1);
  int refused = 0;
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<std::uint8_t> corrupt = bytes;
    for (int k = 0; k < 4; ++k) corrupt[rng() % corrupt.size()] = static_cast<std::uint8_t>(rng());
    write_bytes(dir.path("c.brt"), corrupt);
    // Either a clean brt::Error or a structurally valid asset whose fields passed checks.
    try {
      const LightingAsset a = read_lighting_asset(dir.path("c.brt"));
      for (const Lobe& l : a.lobes) EXPECT_GT(l.bandwidth, 0);
    } catch (const Error&) {
      ++refused;
    }
  }
  EXPECT_EQ(refused, 500);  // the checksum catches every change
}

// Every single-byte change anywhere in an asset is refused, by the reader and by info
// (describe_asset) alike, naming the damage.
TEST(LightingAsset, EverySingleByteFlipIsRefused) {
  test::TempDir dir;
  write_lighting_asset(dir.path("l.brt"), sample_lighting(), sample_provenance());
  const std::vector<std::uint8_t> bytes = read_whole_file(dir.path("l.brt"));
  ASSERT_EQ(std::string(bytes.end() - 8, bytes.end() - 4), "BRTC");
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::vector<std::uint8_t> flipped = bytes;
    flipped[i] ^= 0x10;
    write_bytes(dir.path("f.brt"), flipped);
    EXPECT_NE(error_of([&] { read_lighting_asset(dir.path("f.brt")); }), "") << "byte " << i;
    EXPECT_NE(error_of([&] { describe_asset(dir.path("f.brt")); }), "") << "byte " << i;
  }
  std::vector<std::uint8_t> body = bytes;
  body[20] ^= 1;
  write_bytes(dir.path("b.brt"), body);
  EXPECT_NE(error_of([&] { read_lighting_asset(dir.path("b.brt")); }).find("checksum mismatch"), std::string::npos);
  write_bytes(dir.path("t.brt"), {bytes.begin(), bytes.end() - 8});
  EXPECT_NE(error_of([&] { read_lighting_asset(dir.path("t.brt")); }).find("no checksum trailer"), std::string::npos);
}

// Inputs that are no regular file, and identifiers that are no text.
TEST(AssetFile, RefusesFoldersDevicesAndNamesForeignFilesPrintably) {
  test::TempDir dir;
  EXPECT_NE(error_of([&] { read_lighting_asset(dir.path("")); }).find("is a folder, expected a file"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_lighting_asset("/dev/zero"); }).find("/dev/zero: is not a regular file"),
            std::string::npos);
  write_bytes(dir.path("png.brt"), {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 0});
  const std::string message = error_of([&] { read_lighting_asset(dir.path("png.brt")); });
  EXPECT_NE(message.find("file identifier is '\\x0d\\x0a\\x1a\\x0a'"), std::string::npos) << message;
  write_bytes(dir.path("exr.brt"), {0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_NE(error_of([&] { read_lighting_asset(dir.path("exr.brt")); }).find("'\\x02\\x00\\x00\\x00', expected"),
            std::string::npos);
}

TEST(LightingAsset, RefusesWrongIdentifierWrongKindAndNewerMajor) {
  test::TempDir dir;
  write_lighting_asset(dir.path("l.brt"), sample_lighting(), sample_provenance());
  std::vector<std::uint8_t> bytes = read_whole_file(dir.path("l.brt"));
  bytes[4] = 'X';
  write_bytes(dir.path("id.brt"), bytes);
  EXPECT_NE(error_of([&] { read_lighting_asset(dir.path("id.brt")); }).find("file identifier is 'XRT1'"),
            std::string::npos);

  flatbuffers::FlatBufferBuilder builder;
  std::vector<fb::Lobe> lobes;
  const auto payload = fb::CreateSrbfLightingDirect(builder, fb::LobeBasis::Uniform, 0, &lobes);
  const auto provenance = fb::CreateProvenanceDirect(builder, "brt 9", "", "");
  fb::FinishAssetBuffer(builder,
                        fb::CreateAsset(builder, 2, 0, provenance, fb::Payload::SrbfLighting, payload.Union()));
  write_bytes(dir.path("new.brt"), {builder.GetBufferPointer(), builder.GetBufferPointer() + builder.GetSize()});
  EXPECT_NE(error_of([&] { read_lighting_asset(dir.path("new.brt")); }).find("asset format 2.0 is newer"),
            std::string::npos);

  EXPECT_NE(error_of([&] { read_lighting_asset(dir.path("missing.brt")); }).find("missing.brt: no such file"),
            std::string::npos);
}

TEST(LightingAsset, RefusesInvalidLobeFields) {
  test::TempDir dir;
  LightingAsset bad = sample_lighting();
  bad.lobes[1].bandwidth = -3;
  write_lighting_asset(dir.path("b.brt"), bad, sample_provenance());
  EXPECT_NE(error_of([&] { read_lighting_asset(dir.path("b.brt")); }).find("lobes[1].bandwidth"), std::string::npos);
  bad = sample_lighting();
  bad.lobes[0].centre = {0, 2, 0};
  write_lighting_asset(dir.path("c.brt"), bad, sample_provenance());
  EXPECT_NE(error_of([&] { read_lighting_asset(dir.path("c.brt")); }).find("lobes[0].centre: expected a unit vector"),
            std::string::npos);
}

TEST(AtomicFile, FailedWriteLeavesNothingBehind) {
  test::TempDir dir;
  EXPECT_NE(error_of([&] { write_file_atomically(dir.path("no/such/dir/x.brt"), {1, 2, 3}); }), "");
  {
    TemporaryOutput output(dir.path("y.brt"));
    write_bytes(output.path(), {1, 2});
    // Not committed: removed on scope exit, as when a writer throws half-way.
  }
  EXPECT_TRUE(dir.files().empty());
  write_file_atomically(dir.path("z.brt"), {1, 2, 3});
  EXPECT_EQ(dir.files(), std::vector<std::string>{"z.brt"});
}

TEST(TensorAsset, RoundTripsAndRefusesTruncationsAndBadIndices) {
  test::TempDir dir;
  TensorAsset asset;
  asset.model = test::small_cta_model();
  ClusteredTucker& m = asset.model;
  asset.relative_error = 0.25;
  write_tensor_asset(dir.path("t.brt"), asset, sample_provenance());
  const TensorAsset back = read_tensor_asset(dir.path("t.brt"));
  EXPECT_EQ(back.model.coefficients, m.coefficients);
  EXPECT_EQ(back.model.clusters[0].factors[1].values, m.clusters[0].factors[1].values);
  EXPECT_EQ(back.relative_error, 0.25);
  const Tensor full = reconstruct(back.model);
  EXPECT_EQ(full[2], 3.0f);   // slice 0, column 2: 1 * (1*0 + 2*1) + ... = core . row 2 = 1 + 2
  EXPECT_EQ(full[5], -3.0f);  // slice 1 has coefficient -1
  const std::vector<std::uint8_t> bytes = read_whole_file(dir.path("t.brt"));
  for (std::size_t size = 0; size < bytes.size(); ++size) {
    write_bytes(dir.path("cut.brt"), {bytes.begin(), bytes.begin() + size});
    EXPECT_NE(error_of([&] { read_tensor_asset(dir.path("cut.brt")); }), "") << size;
  }
  m.term_cluster[1] = 3;
  write_tensor_asset(dir.path("bad.brt"), asset, sample_provenance());
  EXPECT_NE(
      error_of([&] { read_tensor_asset(dir.path("bad.brt")); }).find("bad.brt: tensor model: term_cluster[1] = 3"),
      std::string::npos);
  EXPECT_NE(
      error_of([&] { read_lighting_asset(dir.path("t.brt")); }).find("holds tensor model, expected SRBF lighting"),
      std::string::npos);
}

// A checksum says the bytes are the ones written, not that they make sense: every reader
// refuses a non-finite or absurd (beyond +-1e18) value however the file got it, naming the
// field and the index.
TEST(AssetReaders, RefuseNonFiniteAndAbsurdValuesUnderAValidChecksum) {
  test::TempDir dir;
  const float inf = std::numeric_limits<float>::infinity();
  struct Case {
    std::function<void(ClusteredTucker&)> spoil;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[&](ClusteredTucker& m) { m.clusters[0].core[1] = inf; }, "clusters[0].core[1]: inf is not a finite value"},
      {[](ClusteredTucker& m) { m.clusters[0].factors[1].values[4] = 1e30f; }, "clusters[0].factors[1][4]: 1e+30"},
      {[](ClusteredTucker& m) { m.coefficients[1] = std::nanf(""); }, "coefficients[1]: nan"}};
  for (const Case& c : cases) {
    TensorAsset t;
    t.model = test::small_cta_model();
    c.spoil(t.model);
    write_tensor_asset(dir.path("t.brt"), t, sample_provenance());
    EXPECT_NE(error_of([&] { read_tensor_asset(dir.path("t.brt")); }).find(c.expected), std::string::npos)
        << c.expected;
    EXPECT_NE(error_of([&] { describe_asset(dir.path("t.brt")); }), "") << "info reads through the same checks";
  }
  // A transfer (12 lobes, one Lambert row, two vertices) with one value of 1e30.
  TransferAsset transfer;
  transfer.srbf_level = 0;
  transfer.srbf_bandwidth = 2;
  TransferObjectAsset o;
  o.name = "plane";
  o.vertex_count = 2;
  o.material = "lambert";
  o.light_basis_offsets = {0};
  o.light_basis_size = 1;
  ClusteredTucker& m = o.model.model;
  m.method = TensorMethod::Cta;
  m.shape = {3, 12, 2};
  m.mode = 2;
  TuckerCluster cluster{Tensor({3, 12, 1}), std::vector<Factor>(3)};
  for (std::size_t i = 0; i < cluster.core.size(); ++i) cluster.core[i] = 0.1f;
  cluster.factors[0] = {3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1}};
  cluster.factors[1] = {12, 12, std::vector<float>(144, 0.0f)};
  for (int k = 0; k < 12; ++k) cluster.factors[1].values[13 * k] = 1;
  m.clusters = {cluster};
  m.term_begin = {0, 1, 2};
  m.term_cluster = {0, 0};
  m.term_offset = {0, 1};
  m.coefficients = {1, 1};
  transfer.objects = {o};
  write_transfer_asset(dir.path("ok.brt"), transfer, sample_provenance());
  EXPECT_EQ(read_transfer_asset(dir.path("ok.brt")).objects.size(), 1u);
  transfer.objects[0].model.model.clusters[0].core[7] = 1e30f;
  write_transfer_asset(dir.path("x.brt"), transfer, sample_provenance());
  EXPECT_NE(error_of([&] {
              read_transfer_asset(dir.path("x.brt"));
            }).find("x.brt: objects[0].model: clusters[0].core[7]: 1e+30 is not a finite value within"),
            std::string::npos);
  transfer.objects[0].model.model.clusters[0].core[7] = 0.1f;
  transfer.objects[0].compression_error = std::nan("");
  write_transfer_asset(dir.path("e.brt"), transfer, sample_provenance());
  EXPECT_NE(error_of([&] { read_transfer_asset(dir.path("e.brt")); }).find("objects[0].compression_error: nan"),
            std::string::npos);
  LightingAsset l = sample_lighting();
  l.lobes[1].weight.g = 1e30;
  write_lighting_asset(dir.path("l.brt"), l, sample_provenance());
  EXPECT_NE(error_of([&] { read_lighting_asset(dir.path("l.brt")); }).find("lobes[1].weight: 1e+30 is outside"),
            std::string::npos);
}

// A material without a VOTF says why: complete coverage, or a dataset that never had one.
TEST(MaterialAsset, SaysWhyThereIsNoVotf) {
  test::TempDir dir;
  MaterialAsset m;
  ClusteredTucker& b = m.btf.model;
  b.method = TensorMethod::Nsvd;
  b.shape = {1, 1, 1, 1, 3};
  b.mode = 1;
  TuckerCluster cluster{Tensor({1, 1, 1, 1, 1}), std::vector<Factor>(5)};
  cluster.core[0] = 0.5f;
  for (int mode : {0, 2, 3}) cluster.factors[mode] = {1, 1, {1}};
  cluster.factors[4] = {3, 1, {1, 1, 1}};
  b.clusters = {cluster};
  b.term_begin = {0, 1};
  b.term_cluster = {0};
  b.term_offset = {0};
  b.coefficients = {1};
  m.lights = m.views = {{0, 1, 0}};
  m.width = m.height = 1;
  for (const bool had : {true, false}) {
    m.dataset_had_votf = had;
    write_material_asset(dir.path("m.brt"), m, sample_provenance());
    EXPECT_EQ(read_material_asset(dir.path("m.brt")).dataset_had_votf, had);
    const std::string info = describe_asset(dir.path("m.brt"));
    EXPECT_NE(
        info.find(had ? "VOTF: none (coverage is complete at every view)" : "VOTF: none (the dataset has no VOTF)"),
        std::string::npos)
        << info;
  }
}

}  // namespace
}  // namespace brt
