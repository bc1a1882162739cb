// Environment map input: shape, non-finite values refused, negatives clamped, files.
#include "core/image/environment_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/image/image_io.h"
#include "core/util/error.h"
#include "tests/support/error_of.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

using test::error_of;

TEST(EnvironmentMap, RefusesNonFiniteValuesNamingThePixel) {
  Image image(8, 4);
  image.rgb[image.index(3, 1) + 1] = std::numeric_limits<float>::quiet_NaN();
  const std::string message = error_of([&] { check_finite_and_clamp(image, "sky.exr"); });
  EXPECT_NE(message.find("sky.exr"), std::string::npos);
  EXPECT_NE(message.find("x=3, y=1"), std::string::npos);
  EXPECT_NE(message.find("channel G is NaN"), std::string::npos);
  image.rgb[image.index(3, 1) + 1] = std::numeric_limits<float>::infinity();
  EXPECT_NE(error_of([&] { check_finite_and_clamp(image, "sky.exr"); }).find("infinite"), std::string::npos);
}

TEST(EnvironmentMap, ClampsNegativeValuesAndCountsThem) {
  Image image(8, 4);
  image.rgb[0] = -1;
  image.rgb[5] = -1e-3f;
  image.rgb[7] = 2;
  EXPECT_EQ(check_finite_and_clamp(image, "m"), 2u);
  EXPECT_EQ(image.rgb[0], 0);
  EXPECT_EQ(image.rgb[5], 0);
  EXPECT_EQ(image.rgb[7], 2);
}

TEST(EnvironmentMap, RequiresTwoToOne) {
  EXPECT_NE(error_of([] { check_latlong_shape(Image(100, 60), "a.hdr"); }).find("not a lat-long map: 100 x 60"),
            std::string::npos);
  EXPECT_EQ(error_of([] { check_latlong_shape(Image(100, 50), "a.hdr"); }), "");
}

TEST(EnvironmentMap, LoadsFilesAndReportsMissingOnes) {
  test::TempDir dir;
  Image image(16, 8);
  for (std::size_t i = 0; i < image.rgb.size(); ++i) image.rgb[i] = i % 5 == 0 ? -2.0f : 1e5f;
  write_image(image, dir.path("env.exr"));
  const EnvironmentMap map = load_environment_map(dir.path("env.exr"));
  EXPECT_EQ(map.image.width, 16);
  EXPECT_EQ(map.negative_values_clamped, (image.rgb.size() + 4) / 5);
  EXPECT_EQ(map.image.rgb[1], 1e5f);  // float EXR keeps HDR values beyond half's range
  EXPECT_NE(error_of([&] { load_environment_map(dir.path("nope.exr")); }).find("no such file"), std::string::npos);
  EXPECT_EQ(dir.files(), std::vector<std::string>{"env.exr"});  // no temporaries left
}

}  // namespace
}  // namespace brt
