// Dataset import and layout: image sets and DFMF files written by the test itself come
// back as the expected tensors; corrupt inputs are refused naming the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "compressor/dataset/importers.h"
#include "core/image/image_io.h"
#include "tests/support/dfmf_file.h"
#include "tests/support/error_of.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

namespace fs = std::filesystem;

// A value that differs in every index.
float value(std::size_t l, std::size_t v, int x, int y, int c) {
  return static_cast<float>(0.01 * l + 0.1 * v + 0.001 * x + 0.0001 * y + 0.5 * c + 0.03);
}

const int kWidth = test::kDfmfWidth, kHeight = test::kDfmfHeight;
const std::vector<std::pair<int, int>> kViews = {{0, 0}, {30, 90}};
const std::vector<std::pair<int, int>> kLights = {{0, 0}, {15, 60}, {45, 300}};

std::string name(const char* kind, std::pair<int, int> a) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "t%s%03d_p%s%03d", kind, a.first, kind, a.second);
  return buffer;
}

void write_image_set(const std::string& root, bool with_votf) {
  for (std::size_t v = 0; v < kViews.size(); ++v) {
    fs::create_directories(root + "/" + name("v", kViews[v]));
    for (std::size_t l = 0; l < kLights.size(); ++l) {
      Image image(kWidth, kHeight);
      for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
          image.set(x, y, {value(l, v, x, y, 0), value(l, v, x, y, 1), value(l, v, x, y, 2)});
      write_image(
          image, root + "/" + name("v", kViews[v]) + "/" + name("l", kLights[l]) + "_" + name("v", kViews[v]) + ".exr");
    }
  }
  if (!with_votf) return;
  fs::create_directories(root + "/votf");
  for (std::size_t v = 0; v < kViews.size(); ++v) {
    Image sd(kWidth, kHeight);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) sd.set(x, y, {x - 2.5 + v, x - 2.5 + v, x - 2.5 + v});
    write_image(sd, root + "/votf/" + name("v", kViews[v]) + ".exr");
  }
}

void expect_expected_tensor(const MesoDataset& d) {
  ASSERT_EQ(d.width, kWidth);
  ASSERT_EQ(d.height, kHeight);
  ASSERT_EQ(d.lights.size(), 3u);
  ASSERT_EQ(d.views.size(), 2u);
  EXPECT_NEAR(d.views[1].vector.z, std::sin(30 * M_PI / 180), 1e-12);  // theta 30, phi 90: towards +z
  const Tensor t = btf_tensor(d);
  ASSERT_EQ(t.shape(), (std::vector<std::size_t>{3, 2, kWidth, kHeight, 3}));
  for (std::size_t l = 0; l < 3; ++l)
    for (std::size_t v = 0; v < 2; ++v)
      for (int x = 0; x < kWidth; ++x)
        for (int y = 0; y < kHeight; ++y)
          for (int c = 0; c < 3; ++c)
            ASSERT_FLOAT_EQ(t[(((l * 2 + v) * kWidth + x) * kHeight + y) * 3 + c], value(l, v, x, y, c));
}

TEST(ImageSetImport, RoundTripsThroughTheDatasetLayout) {
  test::TempDir dir;
  write_image_set(dir.path("src"), true);
  const MesoDataset d = import_image_set(dir.path("src"));
  expect_expected_tensor(d);
  const Tensor sd = votf_tensor(d);
  EXPECT_FLOAT_EQ(sd[(1 * kWidth + 4) * kHeight + 2], 4 - 2.5f + 1);
  write_dataset(d, dir.path("dataset"));
  const MesoDataset back = read_dataset(dir.path("dataset"));
  expect_expected_tensor(back);
  EXPECT_EQ(votf_tensor(back).shape(), sd.shape());
  EXPECT_NE(test::error_of([&] { write_dataset(d, dir.path("dataset")); }).find("already exists"), std::string::npos);
  for (const std::string& f : dir.files()) EXPECT_EQ(f.find(".partial"), std::string::npos) << "no leftovers: " << f;
}

TEST(ImageSetImport, PngIsLinearisedFromSrgb) {
  test::TempDir dir;
  fs::create_directories(dir.path("src/tv000_pv000"));
  Image grey(2, 2);
  for (float& v : grey.rgb) v = 0.2158605f;  // sRGB 128/255 linearised
  write_preview(grey, dir.path("src/tv000_pv000/tl000_pl000_tv000_pv000.png"), 1.0);
  const MesoDataset d = import_image_set(dir.path("src"));
  EXPECT_NEAR(d.btf[0].rgb[0], 0.2158605f, 2e-3);
  EXPECT_TRUE(d.votf.empty());
}

TEST(ImageSetImport, CorruptSetsAreRefused) {
  struct Case {
    std::function<void(const std::string&)> damage;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](const std::string& r) { fs::remove(r + "/tv030_pv090/tl015_pl060_tv030_pv090.exr"); }, "missing image"},
      {[](const std::string& r) { write_image(Image(3, 3), r + "/tv030_pv090/tl015_pl060_tv030_pv090.exr"); },
       "inconsistent sizes"},
      {[](const std::string& r) { std::ofstream(r + "/tv030_pv090/light7.exr") << "x"; },
       "light7.exr: file name is not"},
      {[](const std::string& r) { fs::create_directories(r + "/view2"); }, "view2: folder name is not"},
      {[](const std::string& r) {
         fs::copy_file(r + "/tv000_pv000/tl000_pl000_tv000_pv000.exr", r + "/tv030_pv090/tl000_pl000_tv000_pv000.exr");
       },
       "lies in the folder of view"},
      {[](const std::string& r) { std::ofstream(r + "/tv030_pv090/tl015_pl060_tv030_pv090.exr") << "not an image"; },
       "tl015_pl060_tv030_pv090.exr"},
      // Nothing is merged or dropped silently: the conflicting names are both named.
      {[](const std::string& r) { fs::create_directories(r + "/tv045_pv000"); }, "tv045_pv000: view folder holds no"},
      {[](const std::string& r) { fs::copy(r + "/tv030_pv090", r + "/tv30_pv90"); },
       "tv030_pv090 and " + std::string("")},
      {[](const std::string& r) {
         fs::copy_file(r + "/tv030_pv090/tl015_pl060_tv030_pv090.exr", r + "/tv030_pv090/tl015_pl060_tv030_pv090.png");
       },
       "tl015_pl060_tv030_pv090.exr and "},
      {[](const std::string& r) { fs::create_directories(r + "/tv999_pv999"); }, "theta 999 phi 999: expected theta"},
  };
  for (const Case& c : cases) {
    test::TempDir dir;
    write_image_set(dir.path("src"), false);
    c.damage(dir.path("src"));
    const std::string e = test::error_of([&] { import_image_set(dir.path("src")); });
    EXPECT_NE(e.find(c.expected), std::string::npos) << "got: " << e;
  }
}

TEST(DfmfImport, ReconstructsTheFactorisation) {
  for (int scalar : {4, 2}) {
    test::TempDir dir;
    std::vector<std::vector<float>> u, sxv;
    const std::string bytes = test::dfmf_file(scalar, u, sxv);
    std::ofstream(dir.path("m.btf"), std::ios::binary) << bytes;
    const MesoDataset d = import_dfmf(dir.path("m.btf"));
    ASSERT_EQ(d.views.size(), 2u);
    ASSERT_EQ(d.lights.size(), 3u);
    EXPECT_NEAR(d.views[1].theta_degrees, 0.25 * 180 / M_PI, 1e-4);
    EXPECT_TRUE(d.cosine_included);
    for (std::size_t v = 0; v < 2; ++v)
      for (std::size_t l = 0; l < 3; ++l)
        for (int x = 0; x < kWidth; ++x)
          for (int y = 0; y < kHeight; ++y)
            for (int c = 0; c < 3; ++c) {
              const std::size_t row = l + 3 * v, col = x + kWidth * y;
              const double expected = u[c][row * 2] * sxv[c][col * 2] + u[c][row * 2 + 1] * sxv[c][col * 2 + 1];
              ASSERT_NEAR(d.image(v, l).rgb[(y * kWidth + x) * 3 + c], expected, 1e-6) << scalar;
            }
  }
}

TEST(DfmfImport, CorruptFilesAreRefused) {
  test::TempDir dir;
  std::vector<std::vector<float>> u, sxv;
  const std::string good = test::dfmf_file(4, u, sxv);
  auto error_for = [&](const std::string& bytes) {
    std::ofstream(dir.path("bad.btf"), std::ios::binary | std::ios::trunc) << bytes;
    return test::error_of([&] { import_dfmf(dir.path("bad.btf")); });
  };
  EXPECT_NE(error_for("!FMF06FCR" + good.substr(9)).find("bad signature"), std::string::npos);
  EXPECT_NE(error_for(good.substr(0, good.size() - 7)).find("truncated"), std::string::npos);
  EXPECT_NE(error_for(good.substr(0, 200)).find("truncated"), std::string::npos);
  std::string wrong_meta = good;
  wrong_meta[10] = 1;  // meta.size
  EXPECT_NE(error_for(wrong_meta).find("meta.size"), std::string::npos);
  EXPECT_NE(test::error_of([&] { import_dfmf(dir.path("none.btf")); }).find("none.btf: no such file"),
            std::string::npos);
  // A NaN in the last float of the file (SxV of the blue channel) reaches the images.
  std::string nan_value = good;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nan_value[nan_value.size() - 4], &nan, 4);
  EXPECT_NE(error_for(nan_value).find("channel B is NaN: expected finite values"), std::string::npos)
      << error_for(nan_value);
}

}  // namespace
}  // namespace brt
