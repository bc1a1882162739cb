// The path tracer against analytic answers: furnaces, a point light's irradiance,
// environment importance sampling against uniform sampling, and determinism.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/image/image_io.h"
#include "core/math/constants.h"
#include "core/trace/bsdf.h"
#include "renderer/render/camera_rays.h"
#include "renderer/render/render_loop.h"
#include "tests/renderer/render_helpers.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

class PathTracer : public testing::Test {
 protected:
  test::TempDir dir;
};

// A convex Lambert sphere under a constant environment of radiance 1 reflects exactly its
// albedo; the background shows the environment itself.
TEST_F(PathTracer, WhiteFurnaceSphereReflectsItsAlbedo) {
  test::write_sphere_obj(dir.path("sphere.obj"), 96, 48);
  const std::string scene = R"({
    "camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0], "fov": 32, "resolution": [24, 24]},
    "environment": {"color": [1, 1, 1]},
    "materials": {"grey": {"type": "lambert", "albedo": [0.8, 0.8, 0.8]}},
    "objects": [{"mesh": "sphere.obj", "material": "grey"}]
  })";
  const RenderResult r = test::render_text(scene, dir.path(""), {64, 1, true, {}});
  Camera cam;
  cam.eye = {0, 0, 4};
  cam.fov_degrees = 32;
  cam.width = cam.height = 24;
  const CameraRays rays(cam);
  double sum = 0;
  int inside = 0, background = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      // Distance of the pixel's rays from the centre: corners all within 0.95 → on the sphere.
      double far = 0, near = 1e9;
      for (double cx : {0.0, 1.0})
        for (double cy : {0.0, 1.0}) {
          const Vec3 d = rays.direction(x + cx, y + cy);
          const double miss = length(cross(d, Vec3{0, 0, -4}));  // distance of the ray from the origin
          far = std::max(far, miss);
          near = std::min(near, miss);
        }
      const Rgb v = r.mean.at(x, y);
      if (far < 0.95) {
        sum += v.g;
        ++inside;
        EXPECT_NEAR(v.g, 0.8, 6 * std::sqrt(r.variance.at(x, y).g) + 0.01) << x << "," << y;
      } else if (near > 1.01) {
        EXPECT_FLOAT_EQ(v.r, 1.0f);
        ++background;
      }
    }
  ASSERT_GT(inside, 100);
  ASSERT_GT(background, 50);
  EXPECT_NEAR(sum / inside, 0.8, 0.004);
}

std::string closed_box(const std::string& material) {
  return R"({
    "camera": {"eye": [0.1, -0.2, 0.6], "look_at": [0.3, 0.1, -1], "fov": 90, "resolution": [16, 16]},
    "materials": {"walls": )" +
         material + R"(},
    "objects": [{"mesh": "box.obj", "material": "walls"}],
    "integrator": {"max_depth": 5, "rr_depth": 100}
  })";
}

double image_mean(const Image& image) {
  double sum = 0;
  for (float v : image.rgb) sum += v;
  return sum / static_cast<double>(image.rgb.size());
}

// Inside a closed box whose walls all emit radiance 1 and reflect with albedo a, the
// radiance after at most D path segments is 1 + a + ... + a^(D-1) everywhere. This checks
// that next-event estimation and BSDF sampling of emitters are weighted to sum to one.
TEST_F(PathTracer, ClosedEmittingBoxMatchesTheGeometricSeries) {
  test::write_inward_box_obj(dir.path("box.obj"));
  for (double a : {1.0, 0.5}) {
    const std::string albedo = std::to_string(a);
    const RenderResult r = test::render_text(closed_box(R"({"type": "lambert", "albedo": [)" + albedo + "," + albedo +
                                                        "," + albedo + R"(], "emission": [1, 1, 1]})"),
                                             dir.path(""), {32, 2, true, {}});
    const double expected = a == 1.0 ? 5.0 : (1 - std::pow(a, 5)) / (1 - a);
    EXPECT_NEAR(image_mean(r.mean), expected, 0.01 * expected) << "albedo " << a;
    for (std::size_t i = 0; i < r.mean.rgb.size(); ++i)
      ASSERT_NEAR(r.mean.rgb[i], expected, 6 * std::sqrt(r.variance.rgb[i]) + 1e-3 * expected);
  }
}

// Smallest and largest directional albedo of a BSDF over incidence angles, by quadrature.
void albedo_range(const Bsdf& b, double& lo, double& hi) {
  lo = 1e9;
  hi = 0;
  for (double theta = 0; theta < 1.56; theta += 0.05) {
    const Vec3 wo{std::sin(theta), 0, std::cos(theta)};
    double sum = 0;
    const int n = 160;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < 2 * n; ++j) {
        const double z = (i + 0.5) / n, phi = kPi * (j + 0.5) / n, r = std::sqrt(1 - z * z);
        sum += bsdf_eval(b, wo, {r * std::cos(phi), r * std::sin(phi), z}).g;
      }
    const double albedo = sum * (1.0 / n) * (kPi / n);
    lo = std::min(lo, albedo);
    hi = std::max(hi, albedo);
  }
}

double series(double a, int terms) {
  double sum = 0, p = 1;
  for (int k = 0; k < terms; ++k, p *= a) sum += p;
  return sum;
}

// The same box with albedo-1 glossy walls: rough conductors and coated diffuse lose energy
// to masking and the coat, but never reflect more than they receive. Each bounce keeps
// between the smallest and the largest directional albedo, which bounds the radiance.
TEST_F(PathTracer, ClosedBoxOfGlossyWallsNeverGainsEnergy) {
  test::write_inward_box_obj(dir.path("box.obj"));
  const std::vector<std::pair<Bsdf, const char*>> walls = {
      {{Bsdf::Type::conductor, {}, {1, 1, 1}, 0.3, 1.5},
       R"({"type": "conductor", "specular": [1, 1, 1], "roughness": 0.3, "emission": [1, 1, 1]})"},
      {{Bsdf::Type::conductor, {}, {1, 1, 1}, 1.0, 1.5},
       R"({"type": "conductor", "specular": [1, 1, 1], "roughness": 1.0, "emission": [1, 1, 1]})"},
      {{Bsdf::Type::coated, {1, 1, 1}, {}, 0.1, 1.5},
       R"({"type": "coated", "albedo": [1, 1, 1], "roughness": 0.1, "ior": 1.5, "emission": [1, 1, 1]})"}};
  for (const auto& [bsdf, material] : walls) {
    double lo, hi;
    albedo_range(bsdf, lo, hi);
    ASSERT_LE(hi, 1.0 + 1e-3) << material;
    const RenderResult r = test::render_text(closed_box(material), dir.path(""), {64, 3, true, {}});
    const double mean = image_mean(r.mean);
    EXPECT_LE(mean, 1.02 * series(hi, 5)) << material;
    EXPECT_GE(mean, 0.98 * series(lo, 5)) << material;
  }
}

// Point light of intensity I at height 2 over a Lambert plane of albedo a: the radiance
// at a point at distance d is a/pi * I cos(theta) / d^2, with cos(theta) = 2/d.
TEST_F(PathTracer, PointLightOverLambertPlaneMatchesInverseSquareLaw) {
  test::write_quad_obj(dir.path("plane.obj"), 10, 0);
  const std::string scene = R"({
    "camera": {"eye": [0, 4, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 70, "resolution": [33, 33]},
    "lights": [{"type": "point", "position": [0.5, 2, 0], "intensity": [10, 10, 10]}],
    "materials": {"m": {"type": "lambert", "albedo": [0.5, 0.5, 0.5]}},
    "objects": [{"mesh": "plane.obj", "material": "m"}],
    "integrator": {"max_depth": 2}
  })";
  const RenderResult r = test::render_text(scene, dir.path(""), {64, 4, true, {}});
  Camera cam;
  cam.eye = {0, 4, 0};
  cam.look_at = {0, 0, 0};
  cam.up = {0, 0, -1};
  cam.fov_degrees = 70;
  cam.width = cam.height = 33;
  const CameraRays rays(cam);
  for (int y = 0; y < 33; ++y)
    for (int x = 0; x < 33; ++x) {
      const Vec3 d = rays.direction(x + 0.5, y + 0.5);
      const Vec3 q = cam.eye + (-cam.eye.y / d.y) * d;
      const Vec3 to_light = Vec3{0.5, 2, 0} - q;
      const double dist = length(to_light);
      const double expected = 0.5 / kPi * 10 * (2 / dist) / (dist * dist);
      // 2 %: the pixel average of a curved function differs from its centre value.
      ASSERT_NEAR(r.mean.at(x, y).r, expected, 0.02 * expected) << x << "," << y;
    }
}

// A dim sky with a small bright sun: importance sampling must agree with uniform sampling
// pixel by pixel (z-test on the variance of the mean) and have much lower variance.
TEST_F(PathTracer, EnvironmentImportanceSamplingAgreesWithUniformAndHasLowerVariance) {
  Image sky(64, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) sky.set(x, y, y < 16 ? Rgb{0.5, 0.5, 0.5} : Rgb{0.05, 0.05, 0.05});
  for (int y = 6; y < 10; ++y)
    for (int x = 10; x < 14; ++x) sky.set(x, y, {100, 100, 100});
  write_image(sky, dir.path("sky.exr"));
  test::write_quad_obj(dir.path("plane.obj"), 20, 0);
  const std::string scene = R"({
    "camera": {"eye": [0, 2, 2], "look_at": [0, 0, 0], "fov": 40, "resolution": [12, 12]},
    "environment": {"map": "sky.exr", "rotation": 30},
    "materials": {"m": {"type": "lambert", "albedo": [0.5, 0.5, 0.5]}},
    "objects": [{"mesh": "plane.obj", "material": "m"}],
    "integrator": {"max_depth": 3}
  })";
  const RenderResult is = test::render_text(scene, dir.path(""), {256, 11, true, {}});
  const RenderResult uniform = test::render_text(scene, dir.path(""), {1024, 12, false, {}});
  int outliers = 0;
  double var_is = 0, var_uniform = 0;
  const std::size_t n = is.mean.rgb.size() / 3;
  for (std::size_t i = 0; i < n; ++i) {
    const double z = (is.mean.rgb[3 * i] - uniform.mean.rgb[3 * i]) /
                     std::sqrt(is.variance.rgb[3 * i] + uniform.variance.rgb[3 * i]);
    outliers += std::fabs(z) > 3.5;
    // Per-sample variances (variance of the mean times the sample count).
    var_is += is.variance.rgb[3 * i] * 256;
    var_uniform += uniform.variance.rgb[3 * i] * 1024;
  }
  EXPECT_LE(outliers, static_cast<int>(n / 50)) << "pixels disagreeing beyond 3.5 sigma";
  EXPECT_LT(var_is, 0.1 * var_uniform);
}

// Sample streams are keyed by pixel and sample, not thread: identical bits at 1 and 2 threads.
TEST_F(PathTracer, ImageIsBitwiseIdenticalAtAnyThreadCount) {
  test::write_inward_box_obj(dir.path("box.obj"));
  test::write_sphere_obj(dir.path("sphere.obj"), 24, 12);
  const std::string scene = R"({
    "camera": {"eye": [0, 0, 0.9], "look_at": [0, 0, -1], "fov": 80, "resolution": [40, 24]},
    "environment": {"color": [0.2, 0.3, 0.4]},
    "lights": [{"type": "point", "position": [0.5, 0.8, 0.5], "intensity": [1, 1, 1]}],
    "materials": {"walls": {"type": "coated", "albedo": [0.6, 0.5, 0.4], "emission": [0.1, 0.1, 0.1]},
                  "ball": {"type": "conductor", "roughness": 0.2}},
    "objects": [{"mesh": "box.obj", "material": "walls"},
                {"mesh": "sphere.obj", "material": "ball", "transform": {"scale": 0.3, "translate": [0, -0.5, -0.5]}}]
  })";
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const RenderResult one = test::render_text(scene, dir.path(""), {8, 5, true, {}});
  omp_set_num_threads(2);
  const RenderResult two = test::render_text(scene, dir.path(""), {8, 5, true, {}});
  omp_set_num_threads(threads);
  ASSERT_EQ(one.mean.rgb.size(), two.mean.rgb.size());
  EXPECT_EQ(0, std::memcmp(one.mean.rgb.data(), two.mean.rgb.data(), one.mean.rgb.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(one.variance.rgb.data(), two.variance.rgb.data(), one.variance.rgb.size() * sizeof(float)));
  EXPECT_EQ(one.rays, two.rays);
  const RenderResult other_seed = test::render_text(scene, dir.path(""), {8, 6, true, {}});
  EXPECT_NE(0, std::memcmp(one.mean.rgb.data(), other_seed.mean.rgb.data(), one.mean.rgb.size() * sizeof(float)));
}

// Interactive frames reuse one FrameRenderer, and a frame of one sample per pixel writes its
// image directly instead of through the running statistics: such a frame after a 4-sample
// one equals a fresh 1-sample render bit for bit, with a variance of exactly 0, and the
// 4-sample frame after it equals the first one (the statistics are not left stale); the
// renderer prepared for 1-sample frames first.
TEST_F(PathTracer, FramesOfOneSampleAndOfManyShareARendererBitForBit) {
  test::write_inward_box_obj(dir.path("box.obj"));
  const Scene scene = parse_scene(R"({
    "camera": {"eye": [0, 0, 0.9], "look_at": [0, 0, -1], "fov": 80, "resolution": [20, 12]},
    "environment": {"color": [0.2, 0.3, 0.4]},
    "lights": [{"type": "point", "position": [0.5, 0.8, 0.5], "intensity": [1, 1, 1]}],
    "materials": {"walls": {"type": "lambert", "albedo": [0.6, 0.5, 0.4]}},
    "objects": [{"mesh": "box.obj", "material": "walls"}]})",
                                  "test.json", dir.path(""));
  const RenderScene geometry(scene, {});
  const EnvironmentLight environment(scene.environment);
  const LightSet lights(scene, environment);
  const PathContext context{geometry, lights, environment, scene.integrator};
  auto same = [](const Image& a, const Image& b) {
    return a.rgb.size() == b.rgb.size() && std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)) == 0;
  };
  FrameRenderer frames;
  frames.prepare(scene.camera, 1);  // as an animation does; the 4-sample frame then adds its statistics
  const RenderResult many = frames.render(context, scene.camera, {4, 0, 3});
  EXPECT_GT(*std::max_element(many.variance.rgb.begin(), many.variance.rgb.end()), 0.0f);
  const RenderResult one = frames.render(context, scene.camera, {1, 0, 3});
  const RenderResult fresh = render_image(context, scene.camera, {1, 0, 3});
  EXPECT_TRUE(same(one.mean, fresh.mean));
  EXPECT_EQ(*std::max_element(one.variance.rgb.begin(), one.variance.rgb.end()), 0.0f);
  EXPECT_FALSE(same(one.mean, many.mean));
  const RenderResult again = frames.render(context, scene.camera, {4, 0, 3});
  EXPECT_TRUE(same(again.mean, many.mean));
  EXPECT_TRUE(same(again.variance, many.variance));
}

// Camera paths that end at their primary hit skip trace_path (trace_camera_path_end): for
// every pixel of a scene with misses, an emitter, a host Lambert floor, the checker plugin
// (which covers its pixel) and the layers plugin (half coverage: the path goes on), at
// max_depth 1 and 3, the shortcut either declines or gives trace_path's radiance and ray
// count bit for bit, and it takes the misses, the plugin hits and (at max_depth 1) all;
// and the frame loop's pixels are trace_path's.
TEST_F(PathTracer, CameraPathsEndingAtTheirFirstHitGiveTracePathsRadianceBitForBit) {
  test::write_quad_obj(dir.path("floor.obj"), 2, -1);
  test::write_quad_obj(dir.path("checker.obj"), 0.5, 0);
  test::write_quad_obj(dir.path("half.obj"), 0.5, 0.2);
  test::write_quad_obj(dir.path("lamp.obj"), 0.3, 0.8);
  for (const int depth : {1, 3}) {
    const Scene scene = parse_scene(R"({
      "camera": {"eye": [0.3, 2, 3], "look_at": [0, 0, 0], "fov": 70, "resolution": [24, 16]},
      "environment": {"color": [0.2, 0.3, 0.4]},
      "materials": {"floor": {"type": "lambert", "albedo": [0.6, 0.5, 0.4]},
                    "lamp": {"type": "emitter", "radiance": [3, 3, 3]},
                    "checker": {"type": "plugin", "plugin": "test_checker", "parameters": {"color": [0.1, 0.7, 0.2]}},
                    "half": {"type": "plugin", "plugin": "test_layers", "parameters": {}}},
      "objects": [{"mesh": "floor.obj", "material": "floor"}, {"mesh": "lamp.obj", "material": "lamp", "transform": {"translate": [0, 0, 1]}},
                  {"name": "checker", "mesh": "checker.obj", "material": "checker",
                   "transform": {"translate": [-0.6, 0, 0]}},
                  {"name": "half", "mesh": "half.obj", "material": "half", "transform": {"translate": [0.6, 0, 0]}}],
      "integrator": {"max_depth": )" + std::to_string(depth) +
                                        "}}",
                                    "test.json", dir.path(""));
    const RenderScene geometry(scene, {TEST_PLUGIN_DIR});
    const EnvironmentLight environment(scene.environment);
    const LightSet lights(scene, environment);
    const PathContext context{geometry, lights, environment, scene.integrator};
    const CameraRays camera(scene.camera);
    int ended = 0, declined = 0;
    for (int y = 0; y < scene.camera.height; ++y)
      for (int x = 0; x < scene.camera.width; ++x) {
        const Vec3 d = camera.direction(x + 0.5, y + 0.5);
        SurfaceHit hit;
        const bool found = geometry.intersect(camera.origin(), d, 1e30, BRT_RAY_CAMERA, hit);
        std::uint64_t short_rays = 0, full_rays = 0;
        Rgb shortcut;
        if (!trace_camera_path_end(context, d, found ? &hit : nullptr, short_rays, shortcut)) {
          EXPECT_EQ(short_rays, 0u);
          ++declined;
          continue;
        }
        ++ended;
        Sampler sampler(1, std::uint64_t(y) * scene.camera.width + x, 0);
        const PrimaryHit primary{found ? &hit : nullptr};
        const Rgb full = trace_path(context, camera.origin(), d, sampler, full_rays, &primary);
        ASSERT_EQ(std::memcmp(&shortcut, &full, sizeof(Rgb)), 0) << depth << " " << x << " " << y;
        ASSERT_EQ(short_rays, full_rays) << depth << " " << x << " " << y;
      }
    EXPECT_GT(ended, 0) << depth;
    EXPECT_GT(declined, 0) << depth << ": the half-covering plugin's pixels go on";
    // The frame loop (camera packets, whose records are partial where the path needs less,
    // and completed where it goes on) gives every pixel what trace_path alone gives for
    // the pixel's jittered ray, bit for bit.
    const RenderResult frame = render_image(context, scene.camera, {1, 0, 5});
    int lamp = 0;
    for (int y = 0; y < scene.camera.height; ++y)
      for (int x = 0; x < scene.camera.width; ++x) {
        Sampler sampler(5, std::uint64_t(y) * scene.camera.width + x, 0);
        const double px = x + sampler.next(), py = y + sampler.next();
        std::uint64_t rays = 0;
        const Rgb alone = trace_path(context, camera.origin(), camera.direction(px, py), sampler, rays);
        const auto pixel = frame.mean.at(x, y);
        ASSERT_EQ(pixel.r, static_cast<float>(alone.r)) << depth << " " << x << " " << y;
        ASSERT_EQ(pixel.g, static_cast<float>(alone.g)) << depth << " " << x << " " << y;
        ASSERT_EQ(pixel.b, static_cast<float>(alone.b)) << depth << " " << x << " " << y;
        lamp += alone.r == 3;
      }
    EXPECT_GT(lamp, 0) << depth << ": pixels that see the emitter";
  }
}

// Rays leave surfaces by an offset relative to float precision, not a fixed distance: a
// meso patch of box bumps over a ground plane, scaled as a whole by 1, 1e-2 and 1e-4
// (camera included), renders the same image. With a fixed offset of 1e-4 the smallest
// patch leaked light through its bumps and the ground.
TEST_F(PathTracer, MesoPatchRendersTheSameAtAnyScale) {
  std::vector<Image> images;
  for (const double scale : {1.0, 1e-2, 1e-4}) {
    const std::string tag = std::to_string(images.size());
    test::write_quad_obj(dir.path("ground" + tag + ".obj"), 3 * scale, 0);
    auto at = [&](double v) {
      char text[32];
      std::snprintf(text, sizeof text, "%.17g", v * scale);
      return std::string(text);
    };
    const std::string scene = R"({
      "camera": {"eye": [0, )" +
                              at(1.2) + ", " + at(1.6) + R"(], "look_at": [0, 0, 0], "fov": 40, "resolution": [48, 36]},
      "environment": {"color": [0.2, 0.25, 0.3]},
      "lights": [{"type": "directional", "direction": [0.6, 0.5, 0.3], "irradiance": [2, 2, 2]}],
      "materials": {"plaster": {"type": "lambert", "albedo": [0.7, 0.68, 0.62]},
                    "ground": {"type": "lambert", "albedo": [0.3, 0.3, 0.3]}},
      "objects": [
        {"meso": {"tile": ")" +
                              std::string(BRT_SOURCE_DIR) +
                              R"(/scenes/meshes/bump_tile.obj", "period": [1, 1], "repeat": [12, 12]},
         "material": "plaster", "transform": {"scale": )" +
                              at(0.1) + R"(, "translate": [)" + at(-0.6) + ", " + at(0.001) + ", " + at(-0.6) + R"(]}},
        {"mesh": "ground)" + tag +
                              R"(.obj", "material": "ground"}],
      "integrator": {"max_depth": 3}
    })";
    images.push_back(test::render_text(scene, dir.path(""), {16, 3, true, {}}).mean);
  }
  double norm = 0;
  for (const float v : images[0].rgb) norm += double(v) * v;
  for (std::size_t k = 1; k < images.size(); ++k) {
    double difference = 0;
    for (std::size_t i = 0; i < images[0].rgb.size(); ++i) {
      const double d = images[k].rgb[i] - images[0].rgb[i];
      difference += d * d;
    }
    EXPECT_LT(std::sqrt(difference / norm), 0.02) << "scale index " << k;
  }
}

}  // namespace
}  // namespace brt
