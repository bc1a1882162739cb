// The direct transfer (compressor/transfer/): analytic irradiance of a convex Lambert
// sphere, SRBF lighting against plain quadrature, and the occlusion rule of Fig. 9.6 on a
// plate with a hole.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>

#include "compressor/dataset/dataset.h"
#include "compressor/mesh/atlas.h"
#include "compressor/mesh/mesh_topology.h"
#include "compressor/meso/simulate.h"
#include "compressor/tensor/compress.h"
#include "compressor/transfer/bounce_transfer.h"
#include "core/asset/asset_file.h"
#include "core/geometry/mesh_io.h"
#include "core/geometry/obj_writer.h"
#include "core/geometry/procedural_meshes.h"
#include "core/math/constants.h"
#include "core/srbf/gaussian.h"
#include "core/trace/ray_offset.h"
#include "core/trace/sampler.h"
#include "core/util/error.h"
#include "tests/renderer/render_helpers.h"
#include "tests/support/temp_dir.h"
#include "tests/support/whole_object_transfer.h"

namespace brt {
namespace {

// A plate with a round hole (roughhole tile, radius 0.3) as a material: BTF by N-SVD at
// light rank 4, VOTF at ranks 8, 12, 12.
MaterialAsset holes_material() {
  MesoTile tile;
  tile.mesh = procedural_tile("roughhole", procedural_parameters("roughhole", {{"radius", 0.3}}), 1.0 / 32);
  SimulationOptions o;
  o.lights = o.views = direction_set("icosa:1", "test");
  o.resolution = 16;
  o.spp = 1;
  o.bounces = 0;
  const MesoDataset d = simulate(tile, o);
  MaterialAsset m;
  for (const Direction& x : d.lights) m.lights.push_back(x.vector);
  m.views = m.lights;
  m.width = m.height = o.resolution;
  CompressionSettings s;
  s.method = "nsvd";
  s.mode = 1;
  s.tucker.ranks = {4, 4, 8, 8, 3};
  m.btf = compress_tensor(btf_tensor(d), s);
  s.mode = 0;
  s.tucker.ranks = {8, 12, 12};
  m.votf = compress_tensor(votf_tensor(d), s);
  return m;
}

class Transfer : public testing::Test {
 protected:
  test::TempDir dir;
  static const SrbfProjector& projector() {
    static const SrbfProjector p(642, 8192);
    return p;
  }
  Scene sphere_scene() {
    write_obj(uv_sphere(1, 48, 24), dir.path("sphere.obj"), {});
    return parse_scene(R"({"camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0]},
      "materials": {"white": {"type": "lambert", "albedo": [0.5, 0.5, 0.5]}},
      "objects": [{"name": "ball", "mesh": "sphere.obj", "material": "white"}]})",
                       "test.json", dir.path(""));
  }
  // The Monte Carlo tests' light: two lobes off the set's centres.
  static double two_lobes(Vec3 w) {
    return 4 * gaussian_srbf(w, normalized(Vec3{0.2, 1, 0.1}), 6) +
           2 * gaussian_srbf(w, normalized(Vec3{-1, 0.3, 0.5}), 30);
  }
  // Its coefficients on the projector's set; returns the projection's relative error.
  static double project_two_lobes(Eigen::VectorXf& l) {
    const std::vector<Vec3>& dirs = projector().directions();
    Eigen::MatrixXf light(1, static_cast<Eigen::Index>(dirs.size()));
    for (std::size_t k = 0; k < dirs.size(); ++k)
      light(0, static_cast<Eigen::Index>(k)) = static_cast<float>(two_lobes(dirs[k]));
    l = projector().project(light).row(0).transpose();
    return projector().relative_error(light, l.transpose());
  }
  // r_p = T_p Gram l for lighting coefficients l on the projector's own set.
  static double response(const Eigen::MatrixXf& transfer, const Eigen::VectorXf& lighting) {
    return (transfer.cast<double>() * projector().gram() * lighting.cast<double>())(0);
  }
};

TEST_F(Transfer, ConvexLambertSphereUnderConstantLightGetsPiEverywhere) {
  const Scene scene = sphere_scene();
  const TransferScene ts(scene);
  const DirectTransfer t = direct_transfer(ts, 0, projector());
  ASSERT_EQ(t.vertices.size(), scene.objects[0].mesh.vertex_count());
  const Eigen::MatrixXf ones = Eigen::MatrixXf::Ones(1, static_cast<Eigen::Index>(projector().directions().size()));
  const Eigen::VectorXf constant = projector().project(ones).row(0).transpose();
  for (std::size_t v = 0; v < t.vertices.size(); ++v) {
    ASSERT_EQ(t.vertices[v].rows(), 1);
    ASSERT_NEAR(response(t.vertices[v], constant), kPi, 0.01 * kPi) << v;  // the irradiance of radiance 1
  }
  EXPECT_LT(t.projection_error, 0.1);
}

TEST_F(Transfer, SrbfLitSphereMatchesQuadratureWithinTheProjectionError) {
  const Scene scene = sphere_scene();
  const TransferScene ts(scene);
  const DirectTransfer t = direct_transfer(ts, 0, projector());
  // Light: three lobes off the set's centres, sampled on the lattice and projected.
  const Vec3 centres[3] = {normalized(Vec3{0.3, 1, 0.2}), normalized(Vec3{-1, 0.2, 0.4}),
                           normalized(Vec3{0.1, -0.5, 1})};
  const double bandwidths[3] = {20, 80, 5}, weights[3] = {3, 5, 1};
  const std::vector<Vec3>& dirs = projector().directions();
  Eigen::MatrixXf light(1, static_cast<Eigen::Index>(dirs.size()));
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    double sum = 0;
    for (int j = 0; j < 3; ++j) sum += weights[j] * gaussian_srbf(dirs[k], centres[j], bandwidths[j]);
    light(0, static_cast<Eigen::Index>(k)) = static_cast<float>(sum);
  }
  const Eigen::VectorXf l = projector().project(light).row(0).transpose();
  const double light_error = projector().relative_error(light, l.transpose());
  const TriangleMesh& mesh = scene.objects[0].mesh;
  for (std::size_t v = 0; v < mesh.vertex_count(); v += 7) {
    const Vec3 n = normalized(mesh.normal(v));
    double quadrature = 0;  // plain rays: the sphere is convex, nothing occludes
    for (std::size_t k = 0; k < dirs.size(); ++k) quadrature += std::max(0.0, dot(dirs[k], n)) * light(0, k);
    quadrature *= 4 * kPi / dirs.size();
    const double r = response(t.vertices[v], l);
    ASSERT_NEAR(r, quadrature, (t.projection_error + light_error) * quadrature + 1e-3) << v;
  }
}

// A receiver below a plate with a hole (roughhole tile, radius 0.3, one tile over the
// plate, the hole centred above the receiver): light passes exactly through the hole and is
// blocked elsewhere; the same plate without a VOTF blocks everywhere.
TEST_F(Transfer, LightPassesThroughTheHoleOnlyWhereTheVotfIsUncovered) {
  MaterialAsset m = holes_material();
  write_material_asset(dir.path("holes.brt"), m, make_provenance(0, nullptr, {}));
  m.votf.reset();
  write_material_asset(dir.path("solid.brt"), m, make_provenance(0, nullptr, {}));
  write_obj(ground_plane(1, 4), dir.path("plate.obj"), {});
  write_obj(ground_plane(0.2, 1), dir.path("receiver.obj"), {});
  for (const char* asset : {"holes.brt", "solid.brt"}) {
    const Scene scene = parse_scene(std::string(R"({"camera": {"eye": [0, 3, 3], "look_at": [0, 0, 0]},
      "materials": {"plate": {"type": "bi_scale", "asset": ")") +
                                        asset + R"(", "tile_size": 1},
                    "white": {"type": "lambert"}},
      "objects": [{"name": "plate", "mesh": "plate.obj", "material": "plate", "transform": {"translate": [0, 0.5, 0]}},
                  {"name": "receiver", "mesh": "receiver.obj", "material": "white"}]})",
                                    "test.json", dir.path(""));
    const TransferScene ts(scene);
    const bool holes = std::string(asset) == "holes.brt";
    const Vec3 p{0, 1e-4, 0};
    // Straight up and 0.15 off the centre: through the hole; 0.35 and 0.45 off: the plate.
    EXPECT_EQ(ts.escapes(p, {0, 1, 0}), holes);
    EXPECT_EQ(ts.escapes(p, normalized(Vec3{0.15, 0.5, 0})), holes);
    EXPECT_EQ(ts.escapes(p, normalized(Vec3{0, 0.5, -0.15})), holes);
    EXPECT_FALSE(ts.escapes(p, normalized(Vec3{0.35, 0.5, 0})));
    EXPECT_FALSE(ts.escapes(p, normalized(Vec3{0.3, 0.5, 0.3})));
    EXPECT_TRUE(ts.escapes(p, normalized(Vec3{2, 0.5, 0})));  // past the plate's edge
  }
}

// Independent check of the whole direct chain: at vertices of a bi-scale sphere under a
// bi-scale plate with holes, above a Lambert ground, r_p = T_p Gram l against a Monte Carlo
// estimate of the integral of U(w) L(w) V(w) with plain rays (uniform hemisphere samples,
// the lighting evaluated directly, no SRBFs): within 3 sigma plus the projection errors.
TEST_F(Transfer, DirectTransferAgreesWithMonteCarloThroughHoles) {
  write_material_asset(dir.path("holes.brt"), holes_material(), make_provenance(0, nullptr, {}));
  write_obj(uv_sphere(0.5, 32, 16), dir.path("ball.obj"), {});
  write_obj(ground_plane(2, 8), dir.path("plate.obj"), {});
  write_obj(ground_plane(20, 4), dir.path("ground.obj"), {});
  const Scene scene = parse_scene(R"({"camera": {"eye": [0, 3, 3], "look_at": [0, 0, 0]},
      "materials": {"holes": {"type": "bi_scale", "asset": "holes.brt", "tile_size": 0.5},
                    "grey": {"type": "lambert", "albedo": [0.4, 0.4, 0.4]}},
      "objects": [{"name": "ball", "mesh": "ball.obj", "material": "holes"},
                  {"name": "plate", "mesh": "plate.obj", "material": "holes", "transform": {"translate": [0, 0.8, 0]}},
                  {"name": "ground", "mesh": "ground.obj", "material": "grey", "transform": {"translate": [0, -0.6, 0]}}]})",
                                  "test.json", dir.path(""));
  const TransferScene ts(scene);
  const DirectTransfer t = direct_transfer(ts, 0, projector());
  Eigen::VectorXf l;
  const double light_error = project_two_lobes(l);
  const TransferObject& ball = ts.objects()[0];
  const TriangleMesh& mesh = ball.object->mesh;
  const std::size_t rows = ball.light_basis_size();
  int checked = 0;
  for (std::size_t v = 17; v < mesh.vertex_count(); v += 67) {
    const Vec3 p = mesh.position(v), n = normalized(mesh.normal(v));
    const Vec3 tangent{ball.tangents[4 * v], ball.tangents[4 * v + 1], ball.tangents[4 * v + 2]};
    const double handedness = ball.tangents[4 * v + 3];
    const Vec3 b = handedness * cross(n, tangent);
    const Eigen::VectorXd r = t.vertices[v].cast<double>() * projector().gram() * l.cast<double>();
    const int samples = 20000;
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rows)), sum2 = sum;
    std::vector<float> basis(rows);
    for (int s = 0; s < samples; ++s) {
      Sampler rng(7, v, static_cast<std::uint64_t>(s));
      const double z = rng.next(), phi = kTwoPi * rng.next(), sr = std::sqrt(1 - z * z);
      const Vec3 local{sr * std::cos(phi), z, sr * std::sin(phi)};  // tile frame: y is the normal
      const Vec3 w = local.x * tangent + local.y * n + local.z * b;
      if (!ts.escapes(offset_ray_origin(p, n, ts.scale()), w)) continue;
      ball.light_basis(local, basis.data());
      for (std::size_t i = 0; i < rows; ++i) {
        const double x = basis[i] * two_lobes(w) * kTwoPi;  // over the pdf 1 / (2 pi)
        sum[static_cast<Eigen::Index>(i)] += x;
        sum2[static_cast<Eigen::Index>(i)] += x * x;
      }
    }
    for (std::size_t i = 0; i < rows; ++i) {
      const double mean = sum[i] / samples, sigma = std::sqrt(std::max(0.0, sum2[i] / samples - mean * mean) / samples);
      const double allowed = 3 * sigma + (t.projection_error + light_error) * r.cwiseAbs().maxCoeff() + 1e-6;
      ASSERT_NEAR(r[static_cast<Eigen::Index>(i)], mean, allowed) << "vertex " << v << " row " << i;
    }
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

// The same independent check with the first bounce, on the npm bunny (charted as
// `brt-compress mesh` does, holes material) standing on a Lambert ground: per channel,
// r_p = (D_p + B_p) Gram l against a Monte Carlo estimate with plain rays of the direct
// light plus the light the first accepted hit q sends back, q's BTF (its light weights and
// light basis at the hit itself, not interpolated from q's vertices) times the lighting
// arriving at q, sampled on q's hemisphere. Within 3 sigma plus the projection errors and
// the bounce quadrature (a lattice of 4096 directions against the MC's exact integral).
TEST_F(Transfer, DirectAndFirstBounceAgreeWithMonteCarloOnTheBunny) {
  write_material_asset(dir.path("holes.brt"), holes_material(), make_provenance(0, nullptr, {}));
  std::vector<std::uint32_t> welded_of;
  TriangleMesh welded =
      weld_positions(load_mesh(std::string(BRT_SOURCE_DIR) + "/scenes/meshes/bunny.obj").mesh, welded_of);
  compute_vertex_normals(welded);
  write_obj(build_atlas(welded, 40).mesh, dir.path("bunny.obj"), {});
  write_obj(ground_plane(2, 32), dir.path("ground.obj"), {});
  const Scene scene = parse_scene(R"({"camera": {"eye": [0, 3, 3], "look_at": [0, 0, 0]},
      "materials": {"holes": {"type": "bi_scale", "asset": "holes.brt", "tile_size": 0.1},
                    "grey": {"type": "lambert", "albedo": [0.8, 0.5, 0.2]}},
      "objects": [{"name": "bunny", "mesh": "bunny.obj", "material": "holes", "transform": {"scale": 0.1}},
                  {"name": "ground", "mesh": "ground.obj", "material": "grey"}]})",
                                  "test.json", dir.path(""));
  const TransferScene ts(scene);
  double projection_error = 0;
  const TransferOrder direct = direct_order(ts, projector(), &projection_error, nullptr);
  const TransferOrder bounce = bounce_order(ts, direct, 4096, nullptr);
  Eigen::VectorXf lf;
  const double light_error = project_two_lobes(lf);
  const Eigen::VectorXd l = lf.cast<double>();
  // A uniform direction on the hemisphere of `frame` (pdf 1 / (2 pi)), in the tile frame and the world.
  auto hemisphere = [](const TransferObject::VertexFrame& frame, Sampler& rng, Vec3& local) {
    const double z = rng.next(), phi = kTwoPi * rng.next(), sr = std::sqrt(1 - z * z);
    local = {sr * std::cos(phi), z, sr * std::sin(phi)};  // y is the normal
    const Vec3 b = frame.handedness * cross(frame.normal, frame.tangent);
    return local.x * frame.tangent + local.y * frame.normal + local.z * b;
  };
  // q's tile frame at a hit: the interpolated normal, the interpolated tangent made orthogonal.
  auto hit_frame = [&](const TransferScene::Hit& hit) {
    const TransferObject& q = ts.objects()[hit.object];
    TransferObject::VertexFrame f;
    f.normal = q.normal(hit.triangle, hit.b1, hit.b2);
    const double b[3] = {1 - hit.b1 - hit.b2, hit.b1, hit.b2};
    Vec3 tangent = std::fabs(f.normal.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};  // Lambert: any
    for (int j = 0; j < 3 && !q.tangents.empty(); ++j) {
      if (j == 0) tangent = {0, 0, 0};
      const float* t = &q.tangents[4 * q.object->mesh.indices[3 * hit.triangle + j]];
      tangent = tangent + b[j] * Vec3{t[0], t[1], t[2]};
      f.handedness = t[3];
    }
    f.tangent = normalized(tangent - dot(tangent, f.normal) * f.normal);
    f.origin = offset_ray_origin(hit.position, f.normal, ts.scale());
    return f;
  };
  const TransferObject& bunny = ts.objects()[0];
  const std::size_t rows = bunny.light_basis_size();
  const std::size_t n = bunny.object->mesh.vertex_count();
  // Not near where the bunny stands: light from the ground there is its transfer
  // interpolated over triangles (0.06 wide) that the contact shadow crosses, the method's
  // per-vertex approximation, which the MC does not make (at 0.03 above: 50 % off).
  std::vector<std::size_t> candidates;
  for (std::size_t v = 0; v < n; ++v)
    if (bunny.object->mesh.position(v).y > 0.1) candidates.push_back(v);
  int checked = 0;
  double largest_bounce = 0;
  for (std::size_t c = 3; c < candidates.size(); c += candidates.size() / 8) {
    const std::size_t v = candidates[c];
    const TransferObject::VertexFrame p = bunny.vertex_frame(v, ts.scale());
    Eigen::MatrixXd r(static_cast<Eigen::Index>(rows), 3);
    for (int ch = 0; ch < 3; ++ch) {
      // Orders hold lobes x rows (TransferOrder).
      const Eigen::MatrixXd d = direct.objects[0][v][0].transpose().cast<double>(),
                            b = bounce.objects[0][v][ch].transpose().cast<double>();
      r.col(ch) = (d + b) * projector().gram() * l;
      largest_bounce = std::max(largest_bounce, (b * projector().gram() * l).cwiseAbs().maxCoeff());
    }
    const int samples = 10000;
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows), 3), sum2 = sum;
    std::vector<float> u(rows), basis, weights;
    for (int s = 0; s < samples; ++s) {
      Sampler rng(11, v, static_cast<std::uint64_t>(s));
      Vec3 local;
      const Vec3 w = hemisphere(p, rng, local);
      double arriving[3] = {0, 0, 0};
      TransferScene::Hit hit;
      if (!ts.first_hit(p.origin, w, hit)) {
        for (double& a : arriving) a = two_lobes(w);
      } else {
        const TransferObject& q = ts.objects()[hit.object];
        const TransferObject::VertexFrame f = hit_frame(hit);
        Vec3 local_q;
        const Vec3 wq = hemisphere(f, rng, local_q);
        if (dot(f.normal, w) < 0 && ts.escapes(f.origin, wq)) {
          const std::size_t qrows = q.light_basis_size();
          basis.resize(qrows);
          weights.resize(3 * qrows);
          q.light_basis(local_q, basis.data());
          EvaluationScratch scratch;
          q.light_weights(hit.triangle, hit.b1, hit.b2, -1.0 * w, weights.data(), scratch);
          for (int ch = 0; ch < 3; ++ch)
            for (std::size_t j = 0; j < qrows; ++j)
              arriving[ch] += weights[ch * qrows + j] * basis[j] * two_lobes(wq) * kTwoPi;
        }
      }
      bunny.light_basis(local, u.data());
      for (std::size_t i = 0; i < rows; ++i)
        for (int ch = 0; ch < 3; ++ch) {
          const double x = u[i] * arriving[ch] * kTwoPi;
          sum(static_cast<Eigen::Index>(i), ch) += x;
          sum2(static_cast<Eigen::Index>(i), ch) += x * x;
        }
    }
    for (std::size_t i = 0; i < rows; ++i)
      for (int ch = 0; ch < 3; ++ch) {
        const double mean = sum(i, ch) / samples;
        const double sigma = std::sqrt(std::max(0.0, sum2(i, ch) / samples - mean * mean) / samples);
        const double allowed = 3 * sigma + (projection_error + light_error) * r.cwiseAbs().maxCoeff() + 1e-6;
        ASSERT_NEAR(r(i, ch), mean, allowed) << "vertex " << v << " row " << i << " channel " << ch;
      }
    ++checked;
  }
  EXPECT_GE(checked, 8);
  EXPECT_GT(largest_bounce, 0.01);  // the ground and the bunny light each other
}

// Inside a Lambert sphere the form factor from a point to any patch of the sphere is the
// patch's area over 4 pi R^2. With the cap above theta0 removed (a window) and a constant
// sky L: the direct irradiance is E0 = pi L c with c = (1 - cos theta0) / 2 everywhere
// inside, and each bounce multiplies it by albedo (1 - c): the series term by term.
TEST_F(Transfer, OpenSphereInteriorMatchesTheAnalyticBounceSeries) {
  const TriangleMesh sphere = uv_sphere(1, 48, 24);
  TriangleMesh bowl = sphere;
  bowl.indices.clear();
  for (std::size_t t = 0; t < sphere.triangle_count(); ++t) {
    const std::uint32_t* i = &sphere.indices[3 * t];
    bool in_cap = false;
    for (int k = 0; k < 3; ++k) in_cap = in_cap || sphere.positions[3 * i[k] + 1] > std::cos(kPi / 4) + 1e-6;
    if (!in_cap) bowl.indices.insert(bowl.indices.end(), {i[0], i[2], i[1]});  // facing inwards
  }
  for (float& x : bowl.normals) x = -x;
  write_obj(bowl, dir.path("bowl.obj"), {});
  const Scene scene = parse_scene(R"({"camera": {"eye": [0, 0, 0.5], "look_at": [0, 0, 0]},
      "materials": {"grey": {"type": "lambert", "albedo": [0.5, 0.5, 0.5]}},
      "objects": [{"name": "bowl", "mesh": "bowl.obj", "material": "grey"}]})",
                                  "test.json", dir.path(""));
  const TransferScene ts(scene);
  const TransferOrder direct = direct_order(ts, projector(), nullptr, nullptr);
  const TransferOrder one = bounce_order(ts, direct, 1024, nullptr);
  const TransferOrder two = bounce_order(ts, one, 1024, nullptr);
  const Eigen::MatrixXf ones = Eigen::MatrixXf::Ones(1, static_cast<Eigen::Index>(projector().directions().size()));
  const Eigen::VectorXf constant = projector().project(ones).row(0).transpose();
  const double c = (1 - std::cos(kPi / 4)) / 2, e0 = kPi * c, albedo = 0.5;
  const TriangleMesh& mesh = ts.objects()[0].object->mesh;
  double worst[3] = {0, 0, 0};
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    if (mesh.positions[3 * v + 1] > std::cos(kPi / 4) - 1e-6) continue;  // the window's rim
    const double expected[3] = {e0, e0 * albedo * (1 - c), e0 * albedo * albedo * (1 - c) * (1 - c)};
    // Orders hold lobes x rows (TransferOrder).
    const double got[3] = {response(direct.objects[0][v][0].transpose(), constant),
                           response(one.objects[0][v][1].transpose(), constant),
                           response(two.objects[0][v][2].transpose(), constant)};
    for (int b = 0; b < 3; ++b) worst[b] = std::max(worst[b], std::fabs(got[b] / expected[b] - 1));
  }
  // The polyhedral sphere, its window's polygon and the direction samples: a few percent.
  // (Without the albedo a bounce is 100 % off, without (1 - c) 17 %.)
  std::printf("open sphere: worst relative errors %.4f %.4f %.4f\n", worst[0], worst[1], worst[2]);
  EXPECT_LT(worst[0], 0.03);
  EXPECT_LT(worst[1], 0.04);
  EXPECT_LT(worst[2], 0.05);
}

// Bounces in per-object lobe bases W_o (what brt-compress transfer does): light and
// transfer are linear in the lobe coefficients, so the bounce of the reduced order
// D Gram W (W Gram-orthonormal), with light from q reaching p through W_q^T Gram W_p,
// equals the full bounce of the projected order D Gram W W^T, expressed in W_p (times
// Gram W_p). Two objects, so the change of basis matters.
TEST_F(Transfer, BouncesInReducedLobeBasesEqualTheFullBounceProjected) {
  write_obj(uv_sphere(0.5, 12, 6), dir.path("ball.obj"), {});
  write_obj(ground_plane(4, 4), dir.path("ground.obj"), {});
  const Scene scene = parse_scene(R"({"camera": {"eye": [0, 1, 3], "look_at": [0, 0, 0]},
      "materials": {"white": {"type": "lambert", "albedo": [0.7, 0.6, 0.5]}, "grey": {"type": "lambert"}},
      "objects": [{"name": "ball", "mesh": "ball.obj", "material": "white", "transform": {"translate": [0, 0.5, 0]}},
                  {"name": "ground", "mesh": "ground.obj", "material": "grey"}]})",
                                  "test.json", dir.path(""));
  const TransferScene ts(scene);
  const TransferOrder full = direct_order(ts, projector(), nullptr, nullptr);
  std::vector<Eigen::MatrixXf> w;
  const Eigen::MatrixXf gram_f = projector().gram().cast<float>();
  TransferOrder reduced, projected = full;
  for (std::size_t o = 0; o < 2; ++o) {
    Eigen::MatrixXd scatter = Eigen::MatrixXd::Zero(642, 642);
    for (const RgbTransfer& t : full.objects[o]) scatter += (t[0] * t[0].transpose()).cast<double>();  // lobes x rows
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(scatter);
    // Rank 20 of 642, made Gram-orthonormal (Cholesky of its Gram-metric Gram matrix).
    const Eigen::MatrixXd e = solver.eigenvectors().rightCols(20);
    const Eigen::MatrixXd m = e.transpose() * projector().gram() * e;
    w.push_back((e * Eigen::MatrixXd(m.llt().matrixU()).inverse()).cast<float>());
    std::vector<RgbTransfer> vertices;
    for (std::size_t v = 0; v < full.objects[o].size(); ++v) {
      const Eigen::MatrixXf r = full.objects[o][v][0].transpose() * gram_f * w[o], stored = r.transpose();
      vertices.push_back({stored, stored, stored});
      for (int ch = 0; ch < 3; ++ch) projected.objects[o][v][ch] = w[o] * stored;
    }
    reduced.objects.push_back(std::move(vertices));
  }
  for (std::size_t q = 0; q < 2; ++q)
    reduced.change.push_back({w[q].transpose() * gram_f * w[0], w[q].transpose() * gram_f * w[1]});
  const TransferOrder a = bounce_order(ts, reduced, 256, nullptr), b = bounce_order(ts, projected, 256, nullptr);
  double largest = 0, worst = 0;
  for (std::size_t o = 0; o < 2; ++o)
    for (std::size_t v = 0; v < a.objects[o].size(); ++v)
      for (int ch = 0; ch < 3; ++ch) {
        const Eigen::MatrixXf expected = b.objects[o][v][ch].transpose() * gram_f * w[o];
        largest = std::max(largest, double(expected.cwiseAbs().maxCoeff()));
        worst = std::max(worst, double((a.objects[o][v][ch].transpose() - expected).cwiseAbs().maxCoeff()));
      }
  EXPECT_GT(largest, 0.01);  // the ball and the ground light each other
  EXPECT_LT(worst, 1e-4 * largest);
}

// The direct stage's three ways to one vertex's transfer in a lobe basis W, against each
// other: the light basis evaluated at every direction and integrated against every lobe
// (then times W); the light table's lookups integrated against every lobe; the lookups
// against the kernel folded into W. On a ball of holes (bi_scale: the table) over a Lambert
// ground (no table), partly occluding each other; vertices 0 and 16 measure the residual.
TEST_F(Transfer, DirectTransferThroughTheLightTableAndTheFoldedBasisEqualsTheLongWay) {
  write_material_asset(dir.path("holes.brt"), holes_material(), make_provenance(0, nullptr, {}));
  write_obj(uv_sphere(0.5, 12, 6), dir.path("ball.obj"), {});
  write_obj(ground_plane(4, 4), dir.path("ground.obj"), {});
  const Scene scene = parse_scene(R"({"camera": {"eye": [0, 1, 3], "look_at": [0, 0, 0]},
      "materials": {"holes": {"type": "bi_scale", "asset": "holes.brt", "tile_size": 0.5},
                    "grey": {"type": "lambert"}},
      "objects": [{"name": "ball", "mesh": "ball.obj", "material": "holes", "transform": {"translate": [0, 0.5, 0]}},
                  {"name": "ground", "mesh": "ground.obj", "material": "grey"}]})",
                                  "test.json", dir.path(""));
  const TransferScene ts(scene);
  ASSERT_NE(ts.objects()[0].light_table(), nullptr);
  ASSERT_EQ(ts.objects()[1].light_table(), nullptr);
  const Eigen::MatrixXf w = Eigen::MatrixXf::Random(static_cast<Eigen::Index>(projector().lobe_count()), 12);
  const FoldedBasis folded(projector(), w);
  int lit = 0;
  for (std::size_t o = 0; o < 2; ++o)
    for (std::size_t v = 0; v < 25; ++v) {
      const DirectVertex long_way = direct_vertex(ts, o, v, projector(), DirectPath::light_basis),
                         table = direct_vertex(ts, o, v, projector()),
                         fast = direct_vertex(ts, o, v, projector(), folded);
      EXPECT_EQ(table.rays, long_way.rays);
      EXPECT_EQ(fast.rays, long_way.rays);
      const double scale = long_way.inner.norm();
      if (scale == 0) continue;  // nothing escapes (the ball's lowest vertices)
      ++lit;
      EXPECT_LT((table.inner - long_way.inner).norm(), 1e-5 * scale) << "object " << o << " vertex " << v;
      const Eigen::MatrixXf expected = long_way.inner * w;
      EXPECT_LT((fast.inner - expected).norm(), 1e-4 * expected.norm()) << "object " << o << " vertex " << v;
      EXPECT_EQ(fast.residual2 > 0, v % 16 == 0);
      // The fit solves with Gram^-1 (condition number about 8e4): float rounding of the
      // integrals moves the residual by about 1e-4 of itself.
      if (v % 16 == 0) {
        EXPECT_NEAR(table.residual2, long_way.residual2, 1e-3 * long_way.residual2);
      }
    }
  EXPECT_GT(lit, 40);
}

TEST_F(Transfer, OtherMaterialsAreRefusedNamingTheObject) {
  write_obj(uv_sphere(1, 8, 4), dir.path("sphere.obj"), {});
  const Scene scene = parse_scene(R"({"camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0]},
      "materials": {"metal": {"type": "conductor"}},
      "objects": [{"name": "ball", "mesh": "sphere.obj", "material": "metal"}]})",
                                  "scene.json", dir.path(""));
  try {
    const TransferScene ts(scene);
    FAIL() << "accepted a conductor";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json: object 'ball': material 'metal' cannot take part"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace brt
