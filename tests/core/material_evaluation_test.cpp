// Materials between their samples (core/meso/material_evaluation.h and
// direction_interpolation.h): exact at the tabulated directions and texel centres,
// convex weights, continuous, clamped at the outermost ring; the VOTF test agrees with the
// simulated coverage of a plate with a hole.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "compressor/dataset/dataset.h"
#include "compressor/meso/simulate.h"
#include "compressor/tensor/compress.h"
#include "core/math/bfloat16.h"
#include "core/math/constants.h"
#include "core/meso/direction_interpolation.h"
#include "core/meso/material_evaluation.h"
#include "core/meso/tile_coordinates.h"
#include "core/tensor/clustered_tucker.h"
#include "core/trace/sampler.h"
#include "core/util/error.h"

namespace brt {
namespace {

std::vector<Vec3> vectors(const std::vector<Direction>& ds) {
  std::vector<Vec3> out;
  for (const Direction& d : ds) out.push_back(d.vector);
  return out;
}

// The dataset's BTF as a material, N-SVD at full ranks: exact up to float rounding.
MaterialAsset full_rank_btf_material(const MesoDataset& d) {
  MaterialAsset m;
  m.lights = vectors(d.lights);
  m.views = vectors(d.views);
  m.width = m.height = d.width;
  CompressionSettings s;
  s.method = "nsvd";
  s.mode = 1;
  const Tensor btf = btf_tensor(d);
  s.tucker.ranks = btf.shape();
  m.btf = compress_tensor(btf, s);
  return m;
}

TEST(DirectionInterpolation, ExactAtSamplesConvexContinuousAndClampedAtTheOuterRing) {
  const std::vector<Vec3> bonn = vectors(direction_set("bonn81", "test"));
  const DirectionInterpolator interpolate(bonn);
  EXPECT_GT(interpolate.triangle_count(), 150u);
  for (std::uint32_t i = 0; i < bonn.size(); ++i) {
    const DirectionWeights w = interpolate.weights(bonn[i]);
    double at_i = 0;
    for (int k = 0; k < 3; ++k) at_i += w.index[k] == i ? w.weight[k] : 0;
    ASSERT_NEAR(at_i, 1.0, 1e-9) << i;
  }
  // Over the whole sphere: convex weights; inside the sampled cap they reproduce the
  // direction's projection (linear precision); beyond the outer ring (75 degrees) only
  // ring directions take part; a small step changes the weights a little (continuity).
  double worst_jump = 0;
  for (int a = 0; a < 180; ++a)
    for (int b = 0; b < 90; ++b) {
      const double theta = (b + 0.5) * kPi / 90, phi = (a + 0.37) * kTwoPi / 180;
      const Vec3 d{std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
      const DirectionWeights w = interpolate.weights(d);
      double sum = 0;
      Vec3 mix{};
      for (int k = 0; k < 3; ++k) {
        ASSERT_GE(w.weight[k], 0);
        sum += w.weight[k];
        mix = mix + w.weight[k] * bonn[w.index[k]];
      }
      ASSERT_NEAR(sum, 1.0, 1e-12);
      if (theta < 70 * kPi / 180) {
        ASSERT_LT(length(cross(normalized(mix), d)), 1e-9) << theta << " " << phi;
      }
      if (theta > 76 * kPi / 180)
        for (int k = 0; k < 3; ++k) {
          if (w.weight[k] > 0) {
            ASSERT_NEAR(std::acos(bonn[w.index[k]].y), 75 * kPi / 180, 1e-6);
          }
        }
      const Vec3 e = normalized(d + Vec3{1e-7, 0, 1e-7});
      const DirectionWeights we = interpolate.weights(e);
      std::vector<double> dense(bonn.size(), 0.0);
      for (int k = 0; k < 3; ++k) dense[w.index[k]] += w.weight[k], dense[we.index[k]] -= we.weight[k];
      for (double x : dense) worst_jump = std::max(worst_jump, std::fabs(x));
    }
  EXPECT_LT(worst_jump, 1e-4);
  // An irregular set of 400 directions (many triangles, long walks from the start cells):
  // still the enclosing triangle (linear precision) for directions inside the set's cap.
  std::vector<Vec3> irregular;
  Sampler sampler(7, 0, 0);
  while (irregular.size() < 400) {
    const Vec3 d = normalized(Vec3{2 * sampler.next() - 1, sampler.next(), 2 * sampler.next() - 1});
    if (d.y > 0.05) irregular.push_back(d);
  }
  const DirectionInterpolator walk(irregular);
  for (int i = 0; i < 20000; ++i) {
    const Vec3 d = normalized(Vec3{2 * sampler.next() - 1, 0.6 + sampler.next(), 2 * sampler.next() - 1});
    const DirectionWeights w = walk.weights(d);
    Vec3 mix{};
    for (int k = 0; k < 3; ++k) mix = mix + w.weight[k] * irregular[w.index[k]];
    ASSERT_LT(length(cross(normalized(mix), d)), 1e-9) << i;
  }
  // Repeated directions cannot be told apart: refused.
  std::vector<Vec3> twice = bonn;
  twice.push_back(bonn[3]);
  EXPECT_THROW(DirectionInterpolator{twice}, Error);
  // One direction: always it.
  const DirectionInterpolator single({{0, 1, 0}});
  EXPECT_EQ(single.weights(normalized(Vec3{1, 0.1, 0})).weight[0], 1.0);
}

// bonn162 (bonn81 and its mirror image below) spans the sphere: no pole is added, every
// direction, the equator's included, is enclosed by samples (linear precision everywhere),
// and a direction between the 75 and 105 degree rings mixes both instead of clamping.
TEST(DirectionInterpolation, BothSidedSetsInterpolateAcrossTheHorizon) {
  const std::vector<Vec3> sphere = vectors(direction_set("bonn162", "test"));
  ASSERT_EQ(sphere.size(), 162u);
  const DirectionInterpolator interpolate(sphere);
  EXPECT_EQ(interpolate.triangle_count(), 2 * sphere.size() - 4) << "a closed triangulation of the samples alone";
  for (int a = 0; a < 180; ++a)
    for (int b = 0; b < 90; ++b) {
      const double theta = (b + 0.5) * kPi / 90, phi = (a + 0.37) * kTwoPi / 180;
      const Vec3 d{std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
      const DirectionWeights w = interpolate.weights(d);
      Vec3 mix{};
      bool above = false, below = false;
      for (int k = 0; k < 3; ++k) {
        ASSERT_GE(w.weight[k], 0);
        mix = mix + w.weight[k] * sphere[w.index[k]];
        if (w.weight[k] > 1e-9) (sphere[w.index[k]].y > 0 ? above : below) = true;
      }
      ASSERT_LT(length(cross(normalized(mix), d)), 1e-9) << theta << " " << phi;
      if (std::fabs(d.y) < std::sin(10 * kPi / 180)) {
        EXPECT_TRUE(above && below) << "theta " << theta * 180 / kPi << ": both rings take part";
      }
    }
}

class MaterialEvaluation : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    MesoTile tile;
    tile.mesh = procedural_tile("roughhole", procedural_parameters("roughhole", {{"radius", 0.3}}), 1.0 / 32);
    tile.bsdf.albedo = {0.6, 0.5, 0.4};
    SimulationOptions o;
    o.lights = direction_set("icosa:1", "test");
    o.views = o.lights;
    o.resolution = 12;
    o.spp = 1;
    o.bounces = 0;
    dataset_ = new MesoDataset(simulate(tile, o));
    material_ = new MaterialAsset;
    for (const Direction& d : dataset_->lights) material_->lights.push_back(d.vector);
    material_->views = vectors(dataset_->views);
    material_->width = material_->height = o.resolution;
    CompressionSettings s;  // N-SVD at full ranks: exact up to float rounding
    s.method = "nsvd";
    s.mode = 1;
    const Tensor btf = btf_tensor(*dataset_), votf = votf_tensor(*dataset_);
    s.tucker.ranks = btf.shape();
    material_->btf = compress_tensor(btf, s);
    s.mode = 0;
    s.tucker.ranks = votf.shape();
    material_->votf = compress_tensor(votf, s);
  }
  static void TearDownTestSuite() {
    delete dataset_;
    delete material_;
  }
  static MesoDataset* dataset_;
  static MaterialAsset* material_;
};
MesoDataset* MaterialEvaluation::dataset_ = nullptr;
MaterialAsset* MaterialEvaluation::material_ = nullptr;

TEST_F(MaterialEvaluation, ExactAtTabulatedDirectionsAndTexelCentres) {
  EvaluationScratch work;
  const MaterialEvaluator e(*material_);
  const int res = material_->width;
  for (std::size_t v = 0; v < material_->views.size(); v += 3)
    for (std::size_t l = 0; l < material_->lights.size(); l += 2)
      for (int j = 0; j < res; j += 5)
        for (int i = 0; i < res; i += 3) {
          const Rgb got =
              e.btf(material_->lights[l], material_->views[v], texel_centre(i, res), texel_centre(j, res), work);
          const Rgb want = dataset_->image(v, l).at(i, j);
          ASSERT_NEAR(got.r, want.r, 1e-4 + 1e-4 * want.r) << v << " " << l << " " << i << " " << j;
          ASSERT_NEAR(got.b, want.b, 1e-4 + 1e-4 * want.b);
        }
  // The light basis at a tabulated light is that light's factor rows.
  std::vector<float> basis(e.light_basis_size());
  e.light_basis(material_->lights[4], basis.data());
  const Factor& u = material_->btf.model.clusters[0].factors[0];
  for (std::size_t i = 0; i < u.cols; ++i) ASSERT_NEAR(basis[e.light_basis_offset(0) + i], u.row(4)[i], 1e-6);
}

// The factored form the transfer and the plugin use, light basis . light weights, is the
// BTF itself between samples too; the tabulated light weights equal the contracted ones.
// The BTF between its samples by the definition, independent of the factored form the
// evaluator uses: the model's fibres at the 3 x 3 surrounding light and view samples and
// the 4 surrounding texels (centres at (i + 0.5) / W, periodic), weighted.
Rgb interpolated_btf(const MaterialAsset& m, Vec3 light, Vec3 view, double s, double t) {
  const DirectionInterpolator lights(m.lights), views(m.views);
  const DirectionWeights wl = lights.weights(light), wv = views.weights(view);
  const double x = (s - std::floor(s)) * m.width - 0.5, y = (t - std::floor(t)) * m.height - 0.5;
  const double x0 = std::floor(x), y0 = std::floor(y);
  std::vector<double> scratch(reconstruction_scratch_size(m.btf.model));
  double rgb[3] = {0, 0, 0};
  for (int l = 0; l < 3; ++l)
    for (int v = 0; v < 3; ++v)
      for (int c = 0; c < 4; ++c) {
        const double wx = c & 1 ? x - x0 : 1 - (x - x0), wy = c >> 1 ? y - y0 : 1 - (y - y0);
        const double w = wl.weight[l] * wv.weight[v] * wx * wy;
        if (!(w > 0)) continue;
        const long long xi = static_cast<long long>(x0) + (c & 1), yi = static_cast<long long>(y0) + (c >> 1);
        const std::size_t index[5] = {wl.index[l], wv.index[v], std::size_t((xi % m.width + m.width) % m.width),
                                      std::size_t((yi % m.height + m.height) % m.height), 0};
        float fibre[3];
        reconstruct_fibre(m.btf.model, index, 4, fibre, scratch.data());
        for (int ch = 0; ch < 3; ++ch) rgb[ch] += w * fibre[ch];
      }
  // Beyond the lights' boundary the documented continuation: times
  // min(1, cos theta / sum w_k cos theta_k) (core/meso/light_basis.h).
  double height = 0;
  for (int l = 0; l < 3; ++l) height += wl.weight[l] * m.lights[wl.index[l]].y;
  const double fade = height > 0 ? std::min(1.0, std::max(0.0, light.y) / height) : 0.0;
  return {fade * rgb[0], fade * rgb[1], fade * rgb[2]};
}

TEST_F(MaterialEvaluation, LightBasisTimesLightWeightsIsTheBtf) {
  EvaluationScratch work;
  // Clustered (K-CTA, 3 clusters, up to 2 terms per view): the basis spans every cluster.
  MaterialAsset clustered = *material_;
  CompressionSettings cta;
  cta.method = "kcta";
  cta.mode = 1;
  cta.clusters = 3;
  cta.tucker.ranks = {6, 3, 8, 8, 3};
  clustered.btf = compress_tensor(btf_tensor(*dataset_), cta);
  ASSERT_EQ(clustered.btf.model.clusters.size(), 3u);
  const MaterialEvaluator e(clustered), untabulated(clustered, 0);
  EXPECT_GT(e.table_bytes(), 0u);
  EXPECT_EQ(untabulated.table_bytes(), 0u);
  const std::size_t n = e.light_basis_size();
  std::vector<float> basis(n), weights(3 * n), contracted(3 * n);
  for (int k = 0; k < 40; ++k) {
    Sampler rng(3, static_cast<std::uint64_t>(k), 0);
    auto direction = [&] {
      const double z = 0.05 + 0.95 * rng.next(), phi = kTwoPi * rng.next(), r = std::sqrt(1 - z * z);
      return Vec3{r * std::cos(phi), z, r * std::sin(phi)};
    };
    const Vec3 light = direction(), view = direction();
    const double s = rng.next(), t = rng.next();
    e.light_basis(light, basis.data());
    e.light_weights(view, s, t, weights.data(), work);
    untabulated.light_weights(view, s, t, contracted.data(), work);
    for (std::size_t i = 0; i < 3 * n; ++i)
      ASSERT_NEAR(weights[i], contracted[i], 1e-6 * (1 + std::fabs(contracted[i]))) << k << " " << i;
    // BRT's shading: the weights dotted with incident light interpolated over three corners,
    // against the dense weights (rows outside the view's clusters must not matter).
    std::vector<float> corner_rows[3];
    for (auto& rows : corner_rows)
      for (std::size_t i = 0; i < 3 * n; ++i) rows.push_back(static_cast<float>(rng.next() - 0.3));
    const float* const corners[3] = {corner_rows[0].data(), corner_rows[1].data(), corner_rows[2].data()};
    const double cw[3] = {0.2, 0.5, 0.3};
    const Rgb shaded = e.shade(view, s, t, corners, cw, 0, work),
              shaded_contracted = untabulated.shade(view, s, t, corners, cw, 0, work);
    for (int ch = 0; ch < 3; ++ch) {
      double want = 0, magnitude = 0;  // magnitude: sum |weight x incident|, the scale of bfloat16 rounding
      for (std::size_t i = 0; i < n; ++i) {
        const double term =
            double(weights[ch * n + i]) * (cw[0] * corner_rows[0][ch * n + i] + cw[1] * corner_rows[1][ch * n + i] +
                                           cw[2] * corner_rows[2][ch * n + i]);
        want += term;
        magnitude += std::fabs(term);
      }
      const double got[3] = {shaded.r, shaded.g, shaded.b},
                   got_contracted[3] = {shaded_contracted.r, shaded_contracted.g, shaded_contracted.b};
      // The table's shading reads bfloat16 weights (each within 2^-9); the contracted one floats.
      ASSERT_NEAR(got[ch], want, kBfloat16Epsilon * magnitude + 1e-5 * (1 + std::fabs(want))) << k << " " << ch;
      ASSERT_NEAR(got_contracted[ch], want, 1e-5 * (1 + std::fabs(want))) << k << " " << ch;
    }
    ASSERT_NEAR(e.signed_distance(view, s, t), untabulated.signed_distance(view, s, t), 1e-5) << k;
    const Rgb want = interpolated_btf(clustered, light, view, s, t), got = e.btf(light, view, s, t, work);
    const double want_rgb[3] = {want.r, want.g, want.b}, got_rgb[3] = {got.r, got.g, got.b};
    for (int ch = 0; ch < 3; ++ch) {
      double product = 0;
      for (std::size_t i = 0; i < n; ++i) product += double(basis[i]) * weights[ch * n + i];
      ASSERT_NEAR(product, want_rgb[ch], 1e-5 + 1e-4 * std::fabs(want_rgb[ch])) << k << " " << ch;
      ASSERT_NEAR(got_rgb[ch], want_rgb[ch], 1e-5 + 1e-4 * std::fabs(want_rgb[ch])) << k << " " << ch;
    }
    // A sharp light's BTF from the weights the last shade blended (bfloat16, the rows of the
    // view's clusters only, their light basis alone evaluated), and without a table the
    // lookup itself.
    e.shade(view, s, t, corners, cw, 0, work);
    const Rgb from_shade = e.shaded_btf(light, e.view_weights(view), s, t, work);
    untabulated.shade(view, s, t, corners, cw, 0, work);
    const Rgb from_contracted = untabulated.shaded_btf(light, untabulated.view_weights(view), s, t, work);
    const double shade_rgb[3] = {from_shade.r, from_shade.g, from_shade.b},
                 contracted_rgb[3] = {from_contracted.r, from_contracted.g, from_contracted.b};
    for (int ch = 0; ch < 3; ++ch) {
      double magnitude = 0;
      for (std::size_t i = 0; i < n; ++i) magnitude += std::fabs(double(basis[i]) * weights[ch * n + i]);
      ASSERT_NEAR(shade_rgb[ch], want_rgb[ch], kBfloat16Epsilon * magnitude + 1e-5) << k << " " << ch;
      ASSERT_NEAR(contracted_rgb[ch], want_rgb[ch], 1e-5 + 1e-4 * std::fabs(want_rgb[ch])) << k << " " << ch;
    }
  }
}

TEST_F(MaterialEvaluation, VotfCoversThePlateAndOpensTheHole) {
  const MaterialEvaluator e(*material_);
  const Vec3 top{0, 1, 0};
  EXPECT_FALSE(e.covered(top, 0.5, 0.5));   // the hole's centre
  EXPECT_TRUE(e.covered(top, 0.05, 0.05));  // the plate, far from the hole
  // At every texel centre the test agrees with the simulated coverage of that view.
  std::size_t v = 0;  // the zenith (icosa:1 has it)
  while (v + 1 < material_->views.size() && material_->views[v].y < 1 - 1e-9) ++v;
  ASSERT_NEAR(material_->views[v].y, 1.0, 1e-9);
  const int res = material_->width;
  for (int j = 0; j < res; ++j)
    for (int i = 0; i < res; ++i)
      ASSERT_EQ(e.covered(top, texel_centre(i, res), texel_centre(j, res)), dataset_->votf[v][j * res + i] > 0)
          << i << " " << j;
  MaterialAsset no_votf = *material_;
  no_votf.votf.reset();
  EXPECT_TRUE(MaterialEvaluator(no_votf).covered(top, 0.5, 0.5));  // without a VOTF: always covers
  EXPECT_EQ(MaterialEvaluator(no_votf).coverage(top, 0.5, 0.5, 2.0), 1.0);
}

// Shading a footprint of sqrt 2 or more texels reads the light-weight mipmap: at a level-1
// texel centre the shade is the mean of the four level-0 texels it covers (to the rounding
// of the levels' bfloat16 weights: the weights are averaged), and below sqrt 2 texels it is
// the level-0 shade itself (exactly).
TEST_F(MaterialEvaluation, WideFootprintsShadeFromTheMipmapOfTheTexels) {
  EvaluationScratch work;
  const MaterialEvaluator e(*material_);
  ASSERT_EQ(e.mip_levels(), 3u);  // 12, 6 and 3 texels across
  const std::size_t n = e.light_basis_size();
  std::vector<float> rows[3];
  Sampler rng(5, 0, 0);
  for (auto& r : rows)
    for (std::size_t i = 0; i < 3 * n; ++i) r.push_back(static_cast<float>(rng.next()));
  const float* const corners[3] = {rows[0].data(), rows[1].data(), rows[2].data()};
  const double cw[3] = {0.5, 0.3, 0.2};
  std::vector<float> weights(3 * n);
  const Vec3 view = normalized(Vec3{0.2, 1, 0.1});
  const int res = material_->width;
  for (int j = 0; j < res / 2; j += 2)
    for (int i = 0; i < res / 2; i += 2) {
      const double s = (i + 0.5) / (res / 2), t = (j + 0.5) / (res / 2);
      const Rgb coarse = e.shade(view, s, t, corners, cw, 2.5, work);
      Rgb mean{0, 0, 0};
      double magnitude[3] = {0, 0, 0};  // the mean of sum |weight x incident|: the scale of the rounding
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const double fs = (2 * i + dx + 0.5) / res, ft = (2 * j + dy + 0.5) / res;
          mean = mean + 0.25 * e.shade(view, fs, ft, corners, cw, 0, work);
          e.light_weights(view, fs, ft, weights.data(), work);
          for (int ch = 0; ch < 3; ++ch)
            for (std::size_t k = 0; k < n; ++k) {
              const std::size_t r = ch * n + k;
              magnitude[ch] +=
                  0.25 * std::fabs(weights[r] * (cw[0] * rows[0][r] + cw[1] * rows[1][r] + cw[2] * rows[2][r]));
            }
        }
      // Both sides round each weight to bfloat16 once (2^-9), the coarse one after averaging.
      ASSERT_NEAR(coarse.r, mean.r, 2 * kBfloat16Epsilon * magnitude[0] + 1e-5) << i << " " << j;
      ASSERT_NEAR(coarse.b, mean.b, 2 * kBfloat16Epsilon * magnitude[2] + 1e-5) << i << " " << j;
      const Rgb fine = e.shade(view, s, t, corners, cw, 1.4, work), exact = e.shade(view, s, t, corners, cw, 0, work);
      ASSERT_EQ(fine.g, exact.g);
    }
  // Beyond the coarsest level: the coarsest level.
  const Rgb widest = e.shade(view, 0.3, 0.6, corners, cw, 1e6, work),
            coarsest = e.shade(view, 0.3, 0.6, corners, cw, 4, work);
  EXPECT_EQ(widest.r, coarsest.r);
}

// Visibility anti-aliasing: the coverage of a pixel footprint from the signed distance
// against the footprint supersampled with the 0/1 rule (32 x 32 samples), at random points
// of the plate with a hole; the 0/1 answer wherever the footprint misses the boundary.
TEST_F(MaterialEvaluation, CoverageConvergesToTheSupersampledOcclusionRule) {
  const MaterialEvaluator e(*material_);
  const Vec3 top{0, 1, 0};
  const double res = material_->width;
  std::vector<double> mean_error;
  double binary_error = 0;                     // the 0/1 rule's mean error at the widest footprint
  for (double footprint : {2.0, 1.0, 0.25}) {  // texels
    Sampler rng(11, 0, 0);
    double error = 0, fractional = 0;
    const int points = 300;
    for (int k = 0; k < points; ++k) {
      const double s = rng.next(), t = rng.next();
      const double alpha = e.coverage(top, s, t, footprint);
      ASSERT_GE(alpha, 0.0);
      ASSERT_LE(alpha, 1.0);
      int covered = 0;
      for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 32; ++i)
          covered += e.covered(top, s + ((i + 0.5) / 32 - 0.5) * footprint / res,
                               t + ((j + 0.5) / 32 - 0.5) * footprint / res);
      error += std::fabs(alpha - covered / 1024.0);
      if (footprint == 2.0) binary_error += std::fabs((e.covered(top, s, t) ? 1.0 : 0.0) - covered / 1024.0) / points;
      if (alpha > 0 && alpha < 1) ++fractional;
      if (std::fabs(e.signed_distance(top, s, t)) > footprint / 2) {
        ASSERT_EQ(alpha, e.covered(top, s, t) ? 1.0 : 0.0) << s << " " << t;
      }
    }
    EXPECT_GT(fractional, 0) << "footprint " << footprint;  // boundary points get fractions
    mean_error.push_back(error / points);
  }
  EXPECT_LT(mean_error[0], 0.03) << "footprint 2 texels";
  EXPECT_LT(mean_error[0], 0.5 * binary_error) << "better than the 0/1 rule's answer";
  EXPECT_LT(mean_error[2], mean_error[0]) << "converges as the footprint shrinks";
  EXPECT_EQ(e.coverage(top, 0.5, 0.5, 0.0), 0.0);  // no footprint: the 0/1 rule
  EXPECT_EQ(e.coverage(top, 0.05, 0.05, 0.0), 1.0);
}

// Light to the horizon: a flat Lambert tile (BTF albedo cos theta / pi, cosine included,
// tabulated at icosa:1's lights, whose lowest ring stops short of the horizon) lit at 85
// and 89 degrees reflects albedo cos theta / pi within 2 %, through the light basis both
// bi-scale path tracing (btf) and BRT's transfer (light_basis) use; clamped at the ring, it
// would reflect as lit from the ring.
TEST(MaterialEvaluationHorizon, GrazingLightOnAFlatLambertTileFallsWithItsCosine) {
  MesoDataset d;
  d.width = d.height = 4;
  d.lights = d.views = direction_set("icosa:1", "test");
  const double albedo = 0.6;
  double lowest = 1;
  for (const Direction& l : d.lights) lowest = std::min(lowest, l.vector.y);
  ASSERT_GT(lowest, std::cos(80 * kPi / 180)) << "the set must stop short of the horizon for this test";
  for (std::size_t v = 0; v < d.views.size(); ++v)
    for (const Direction& l : d.lights) {
      Image image(d.width, d.height);
      const double value = albedo * std::max(0.0, l.vector.y) / kPi;
      std::fill(image.rgb.begin(), image.rgb.end(), static_cast<float>(value));
      d.btf.push_back(image);
    }
  const MaterialAsset m = full_rank_btf_material(d);
  const MaterialEvaluator e(m);
  EvaluationScratch work;
  std::vector<float> basis(e.light_basis_size());
  for (const double degrees : {85.0, 89.0})
    for (const double phi : {0.1, 1.3, 2.9, 4.4}) {
      const double theta = degrees * kPi / 180;
      const Vec3 light{std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
      const double want = albedo * std::cos(theta) / kPi;
      EXPECT_NEAR(e.btf(light, {0, 1, 0}, 0.3, 0.6, work).g, want, 0.02 * want) << degrees << " " << phi;
    }
  const Vec3 below{0.99, -0.1, 0};
  EXPECT_EQ(e.btf(normalized(below), {0, 1, 0}, 0.3, 0.6, work).g, 0.0);
  e.light_basis(normalized(below), basis.data());
  for (const float b : basis) EXPECT_EQ(b, 0.0f);
}

// "+horizon" rings sample grazing light where the cosine rule can only guess. A plate
// carrying periodic boxes (0.1 high, half a tile wide) under light from a band of the sky
// 76-88 degrees from the normal (an overcast horizon's): the boxes' shadows lengthen from
// 0.4 to 1.9 tiles across the band. Seen from above, the tile's mean radiance from the
// material of a bonn81+horizon dataset is within 10 % of a simulation at the band's own
// directions; bonn81's, continued from its 75-degree ring with the shadows of 75 degrees,
// is several times further off.
TEST(MaterialEvaluationHorizon, HorizonRingsSampleGrazingShadowsTheCosineRuleMisses) {
  MesoTile tile;
  tile.mesh.positions = {0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1};
  tile.mesh.indices = {0, 3, 2, 0, 2, 1};
  const float lo = 0.25f, hi = 0.75f, top = 0.1f;  // the box [lo, hi] x [0, top] x [lo, hi]
  const auto base = static_cast<std::uint32_t>(tile.mesh.vertex_count());
  for (int i = 0; i < 8; ++i)
    tile.mesh.positions.insert(tile.mesh.positions.end(), {i & 1 ? hi : lo, i & 2 ? top : 0.0f, i & 4 ? hi : lo});
  const std::uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces)
    tile.mesh.indices.insert(tile.mesh.indices.end(),
                             {base + f[0], base + f[1], base + f[2], base + f[0], base + f[2], base + f[3]});
  tile.bsdf.albedo = {0.5, 0.5, 0.5};
  SimulationOptions o;
  o.views = {direction_from_degrees(0, 0), direction_from_degrees(60, 0), direction_from_degrees(60, 120),
             direction_from_degrees(60, 240)};
  o.resolution = 8;
  o.spp = 16;
  o.bounces = 0;
  SimulationOptions band = o;
  for (const double theta : {76.5, 79.5, 82.5, 85.5, 88.0})
    for (int k = 0; k < 8; ++k) band.lights.push_back(direction_from_degrees(theta, 7 + 45 * k));
  const MesoDataset truth = simulate(tile, band);
  auto error_of = [&](const std::string& lights) {
    o.lights = direction_set(lights, "test");
    const MaterialAsset m = full_rank_btf_material(simulate(tile, o));
    const MaterialEvaluator e(m);
    EvaluationScratch work;
    double got = 0, want = 0;
    for (std::size_t l = 0; l < band.lights.size(); ++l)
      for (int j = 0; j < o.resolution; ++j)
        for (int i = 0; i < o.resolution; ++i) {
          want += truth.image(0, l).at(i, j).g;
          got += e.btf(band.lights[l].vector, {0, 1, 0}, (i + 0.5) / o.resolution, (j + 0.5) / o.resolution, work).g;
        }
    return std::fabs(got / want - 1);
  };
  const double rings = error_of("bonn81+horizon"), continued = error_of("bonn81");
  EXPECT_LT(rings, 0.1);
  EXPECT_LT(rings, 0.3 * continued) << "bonn81 alone: " << continued;
}

}  // namespace
}  // namespace brt
