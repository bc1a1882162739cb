// BiScaleSurface: the surface point of a hit (tile frame and tile coordinates) and the
// occlusion rule, on a flat quad with a material whose VOTF is the signed distance
// d = 8 s - 4 texels at every view (a hole where s < 1/2): exact under bilinear
// interpolation away from the tile's seam, so every answer has a closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "compressor/dataset/dataset.h"
#include "compressor/dataset/directions.h"
#include "compressor/tensor/compress.h"
#include "core/meso/bi_scale_surface.h"
#include "core/meso/tile_coordinates.h"

namespace brt {
namespace {

constexpr int kTexels = 8;
constexpr double kTileSize = 2;

MaterialAsset half_holed_material() {
  MesoDataset d;
  d.width = d.height = kTexels;
  d.lights = d.views = direction_set("icosa:1", "test");
  for (std::size_t i = 0; i < d.lights.size() * d.views.size(); ++i) {
    Image image(kTexels, kTexels);
    std::fill(image.rgb.begin(), image.rgb.end(), 0.5f);
    d.btf.push_back(image);
  }
  for (std::size_t v = 0; v < d.views.size(); ++v) {
    std::vector<float> distance(kTexels * kTexels);
    for (int y = 0; y < kTexels; ++y)
      for (int x = 0; x < kTexels; ++x) distance[std::size_t(y * kTexels + x)] = static_cast<float>(x + 0.5 - 4);
    d.votf.push_back(distance);
  }
  MaterialAsset m;
  for (const Direction& l : d.lights) m.lights.push_back(l.vector);
  for (const Direction& v : d.views) m.views.push_back(v.vector);
  m.width = m.height = kTexels;
  CompressionSettings s;  // N-SVD at full ranks: exact up to float rounding
  s.method = "nsvd";
  s.mode = 1;
  const Tensor btf = btf_tensor(d), votf = votf_tensor(d);
  s.tucker.ranks = btf.shape();
  m.btf = compress_tensor(btf, s);
  s.mode = 0;
  s.tucker.ranks = votf.shape();
  m.votf = compress_tensor(votf, s);
  return m;
}

// The quad [0, 2] x [0, 2] of the x-z plane, uvs the world (x, z), as two triangles;
// `tangent` and `handedness` at every vertex.
struct Quad {
  float normals[12], uvs[8] = {0, 0, 2, 0, 2, 2, 0, 2}, tangents[16];
  std::uint32_t indices[6] = {0, 1, 2, 0, 2, 3};
  Quad(Vec3 normal, Vec3 tangent, float handedness) {
    for (int v = 0; v < 4; ++v) {
      normals[3 * v] = float(normal.x), normals[3 * v + 1] = float(normal.y), normals[3 * v + 2] = float(normal.z);
      tangents[4 * v] = float(tangent.x), tangents[4 * v + 1] = float(tangent.y);
      tangents[4 * v + 2] = float(tangent.z), tangents[4 * v + 3] = handedness;
    }
  }
  SurfaceArrays arrays() const { return {4, normals, uvs, tangents, indices}; }
};

class BiScaleSurfaceTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    material_ = new MaterialAsset(half_holed_material());
    evaluator_ = new MaterialEvaluator(*material_);
  }
  static void TearDownTestSuite() {
    delete evaluator_;
    delete material_;
  }
  static MaterialAsset* material_;
  static MaterialEvaluator* evaluator_;
};
MaterialAsset* BiScaleSurfaceTest::material_ = nullptr;
MaterialEvaluator* BiScaleSurfaceTest::evaluator_ = nullptr;

// Triangle 0 (corners (0,0), (2,0), (2,2)) at the world point (x, z) with x >= z.
double b1_at(double x, double z) { return (x - z) / 2; }
double b2_at(double, double z) { return z / 2; }

TEST_F(BiScaleSurfaceTest, PointHasTheTileFrameAndTileCoordinatesOfItsUv) {
  const Quad quad({0, 1, 0}, {1, 0.5, 0}, 1);  // a tangent off the tangent plane: made orthogonal
  const BiScaleSurface surface(quad.arrays(), kTileSize, *evaluator_);
  for (const auto& [x, z] : {std::pair{0.7, 0.3}, {1.5, 0.2}, {1.9, 1.8}}) {
    const SurfacePoint p = surface.point(0, b1_at(x, z), b2_at(x, z));
    EXPECT_NEAR(p.s, x / kTileSize, 1e-6);
    EXPECT_NEAR(p.t, z / kTileSize, 1e-6);
    EXPECT_NEAR(p.normal.y, 1, 1e-12);
    EXPECT_NEAR(p.tangent.x, 1, 1e-12);
    EXPECT_NEAR(dot(p.tangent, p.normal), 0, 1e-12);
    EXPECT_EQ(p.handedness, 1);
  }
}

TEST_F(BiScaleSurfaceTest, DegenerateTangentsAndMirroredUvsStillGiveAnOrthonormalFrame) {
  const Quad along_normal({0, 1, 0}, {0, 3, 0}, -1);
  const SurfacePoint p = BiScaleSurface(along_normal.arrays(), kTileSize, *evaluator_).point(1, 0.2, 0.3);
  EXPECT_NEAR(length(p.tangent), 1, 1e-12);
  EXPECT_NEAR(dot(p.tangent, p.normal), 0, 1e-12);
  EXPECT_EQ(p.handedness, -1);
  // Mirrored: tile z runs along -(N x T).
  const Vec3 b = cross(p.normal, p.tangent);
  EXPECT_NEAR(to_tile_frame(b, p.tangent, p.normal, p.handedness).z, -1, 1e-12);
}

// The occlusion rule: covered exactly where d = 8 s - 4 > 0, for a ray either way through
// the surface (the VOTF is looked up for the view on the outer side), and the lookup it
// reports is the point and the located view it used.
TEST_F(BiScaleSurfaceTest, StopsExactlyWhereTheVotfIsCoveredFromEitherSide) {
  const Quad quad({0, 1, 0}, {1, 0, 0}, 1);
  const BiScaleSurface surface(quad.arrays(), kTileSize, *evaluator_);
  const Vec3 down = normalized(Vec3{0.3, -1, 0.2}), up = -1.0 * down;
  int stopped = 0;
  for (int i = 1; i < 40; ++i) {
    const double s = 0.1 + 0.8 * i / 40, x = s * kTileSize, z = 0.1;
    if (std::fabs(8 * s - 4) < 1e-3) continue;  // on the boundary itself
    BiScaleSurface::Lookup lookup;
    const bool from_above = surface.stops(0, b1_at(x, z), b2_at(x, z), down, &lookup);
    EXPECT_EQ(from_above, 8 * s - 4 > 0) << s;
    EXPECT_EQ(surface.stops(0, b1_at(x, z), b2_at(x, z), up), from_above) << s;
    EXPECT_NEAR(lookup.point.s, s, 1e-6);
    const SurfacePoint& p = lookup.point;
    const DirectionWeights outer = evaluator_->view_weights(to_tile_frame(up, p.tangent, p.normal, p.handedness));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(lookup.view.weight[k], outer.weight[k], 1e-12);
    stopped += from_above;
  }
  EXPECT_GT(stopped, 10);
  EXPECT_LT(stopped, 30);
}

// Coverage of a footprint F (world width across a vertical ray): F x 4 texels on the
// surface (tile 2, 8 texels), so 1/2 + (8 s - 4) / (4 F), clamped to [0, 1].
TEST_F(BiScaleSurfaceTest, CoverageIsTheFootprintsCoveredFraction) {
  const Quad quad({0, 1, 0}, {1, 0, 0}, 1);
  const BiScaleSurface surface(quad.arrays(), kTileSize, *evaluator_);
  const Vec3 down{0, -1, 0};
  for (const double footprint : {0.25, 0.5, 1.0})
    for (int i = 0; i <= 20; ++i) {
      const double s = 0.2 + 0.6 * i / 20, x = s * kTileSize, z = 0.1;
      EXPECT_NEAR(surface.footprint_texels({0, 1, 0}, footprint), 4 * footprint, 1e-12);
      const double expected = std::clamp(0.5 + (8 * s - 4) / (4 * footprint), 0.0, 1.0);
      EXPECT_NEAR(surface.coverage(0, b1_at(x, z), b2_at(x, z), down, footprint), expected, 1e-5) << s;
    }
}

}  // namespace
}  // namespace brt
