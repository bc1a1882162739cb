// Meso-structure simulation against geometry: a flat Lambert tile, a box bump's shadow at
// a grazing light, a hole's coverage at a grazing view, periodicity, energy conservation,
// and the signed distance's zero crossing.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "compressor/dataset/directions.h"
#include "compressor/meso/signed_distance.h"
#include "compressor/meso/simulate.h"
#include "core/image/image_io.h"
#include "core/math/constants.h"
#include "core/sphere/icosphere.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

// Adds the axis-aligned box [lo, hi] (12 triangles, outward winding) to a mesh.
void add_box(TriangleMesh& m, Vec3 lo, Vec3 hi) {
  const auto base = static_cast<std::uint32_t>(m.vertex_count());
  for (int i = 0; i < 8; ++i)
    m.positions.insert(m.positions.end(),
                       {static_cast<float>(i & 1 ? hi.x : lo.x), static_cast<float>(i & 2 ? hi.y : lo.y),
                        static_cast<float>(i & 4 ? hi.z : lo.z)});
  const std::uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces)
    m.indices.insert(m.indices.end(), {base + f[0], base + f[1], base + f[2], base + f[0], base + f[2], base + f[3]});
}

TriangleMesh plate() {
  TriangleMesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1};
  m.indices = {0, 3, 2, 0, 2, 1};
  return m;
}

// A 0.1 thick plate with a square hole [0.25, 0.75]^2.
TriangleMesh holed_plate() {
  TriangleMesh mesh;
  add_box(mesh, {0, 0, 0}, {0.25, 0.1, 1});
  add_box(mesh, {0.75, 0, 0}, {1, 0.1, 1});
  add_box(mesh, {0.25, 0, 0}, {0.75, 0.1, 0.25});
  add_box(mesh, {0.25, 0, 0.75}, {0.75, 0.1, 1});
  return mesh;
}

MesoTile lambert_tile(TriangleMesh mesh, double albedo) {
  MesoTile t;
  t.mesh = std::move(mesh);
  t.bsdf.albedo = {albedo, albedo, albedo};
  return t;
}

// Seen from above or (its underside) from below, the plate is lit only by the lights on
// the side it is seen from: albedo |cos theta_l| / pi there, 0 from the other side.
TEST(MesoSimulation, FlatLambertTileIsAlbedoCosOverPiOnTheSideItIsSeenFrom) {
  SimulationOptions o;
  o.lights = {direction_from_degrees(0, 0), direction_from_degrees(40, 30), direction_from_degrees(80, 200),
              direction_from_degrees(180, 0), direction_from_degrees(130, 70)};
  o.views = {direction_from_degrees(0, 0), direction_from_degrees(60, 90), direction_from_degrees(85, 10),
             direction_from_degrees(180, 0), direction_from_degrees(110, 250)};
  o.resolution = 8;
  o.spp = 2;
  o.bounces = 3;
  const MesoDataset d = simulate(lambert_tile(plate(), 0.6), o);
  for (std::size_t v = 0; v < o.views.size(); ++v) {
    for (std::size_t l = 0; l < o.lights.size(); ++l) {
      const double c = std::cos(o.lights[l].theta_degrees * kPi / 180) * (o.views[v].vector.y > 0 ? 1 : -1);
      const double expected = 0.6 * std::max(0.0, c) / kPi;
      for (float value : d.image(v, l).rgb) ASSERT_NEAR(value, expected, 1e-6) << "view " << v << " light " << l;
    }
    for (float sd : d.votf[v]) ASSERT_EQ(sd, 8.0f) << "covered everywhere";
  }
}

// A 0.2 high box over [0.25, 0.75]^2 on the plate, light at 60 degrees from +x: the plate
// is in shadow for x in [0.25 - 0.2 tan 60, 0.25), which wraps over the tile's edge at x = 0.
TEST(MesoSimulation, BoxBumpShadowMatchesTheGeometryAcrossTheTileEdge) {
  TriangleMesh mesh = plate();
  add_box(mesh, {0.25, 0, 0.25}, {0.75, 0.2, 0.75});
  SimulationOptions o;
  o.lights = {direction_from_degrees(60, 0)};
  o.views = {direction_from_degrees(0, 0)};
  o.resolution = 40;
  o.spp = 4;
  o.bounces = 0;
  const MesoDataset d = simulate(lambert_tile(mesh, 0.5), o);
  const double lit = 0.5 * 0.5 / kPi, reach = 0.2 * std::tan(60 * kPi / 180);
  int shadowed = 0, checked = 0;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      const double x = (i + 0.5) / 40, z = (j + 0.5) / 40, margin = 1.5 / 40;
      const double before_box = std::fmod(0.25 - x + 1.0, 1.0);  // distance towards +x to the box's face
      const bool z_inside = z > 0.25 + margin && z < 0.75 - margin, z_outside = z < 0.25 - margin || z > 0.75 + margin;
      const bool in_shadow = z_inside && before_box > margin && before_box < reach - margin;
      const bool clearly_lit = z_outside || (z_inside && before_box > reach + margin);
      const double v = d.image(0, 0).at(i, j).r;
      if (in_shadow) {
        EXPECT_EQ(v, 0.0) << i << "," << j;
        ++shadowed;
      } else if (clearly_lit) {
        EXPECT_NEAR(v, lit, 1e-6) << i << "," << j;
      }
      checked += in_shadow || clearly_lit;
    }
  EXPECT_GT(shadowed, 100);
  EXPECT_GT(checked, 900);
}

// A 0.1 thick plate with a square hole [0.25, 0.75]^2: seen at 45 degrees towards -x the
// opening narrows to x in [0.35, 0.75]; the signed distance changes sign there, its linear
// zero crossing within half a texel of the geometric boundary.
TEST(MesoSimulation, HoleCoverageAtAGrazingViewMatchesTheGeometry) {
  const TriangleMesh mesh = holed_plate();
  SimulationOptions o;
  o.lights = {direction_from_degrees(0, 0)};
  o.views = {direction_from_degrees(45, 0), direction_from_degrees(0, 0)};
  o.resolution = 20;
  o.spp = 1;
  const MesoDataset d = simulate(lambert_tile(mesh, 0.5), o);
  const double top = 0.1 + 1e-4;  // the shell's top, where view rays enter
  for (std::size_t v = 0; v < 2; ++v) {
    const double shift = top * std::tan(o.views[v].theta_degrees * kPi / 180);
    const double open_lo = 0.25 + shift, open_hi = 0.75;
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i) {
        const double x = (i + 0.5) / 20, z = (j + 0.5) / 20;
        const bool open = x > open_lo && x < open_hi && z > 0.25 && z < 0.75;
        const float sd = d.votf[v][static_cast<std::size_t>(j) * 20 + i];
        EXPECT_EQ(sd < 0, open) << "view " << v << " texel " << i << "," << j;
        // Zero crossings along the row, in texel units, against the boundaries.
        if (i > 0 && z > 0.3 && z < 0.7) {
          const float prev = d.votf[v][static_cast<std::size_t>(j) * 20 + i - 1];
          if ((prev < 0) != (sd < 0)) {
            const double crossing = (i - 1 + 0.5) + prev / (prev - sd);  // texel units
            const double boundary = (sd < 0 ? open_lo : open_hi) * 20;
            EXPECT_NEAR(crossing, boundary, 0.5) << "view " << v << " row " << j;
          }
        }
      }
  }
  // From below, a texel's ray is the same line as the opposite view's from above: the
  // same coverage, texel for texel.
  o.views = {direction_from_degrees(45, 0), direction_from_degrees(135, 180)};
  const MesoDataset both = simulate(lambert_tile(mesh, 0.5), o);
  EXPECT_EQ(both.votf[0], both.votf[1]);
  EXPECT_LT(*std::min_element(both.votf[1].begin(), both.votf[1].end()), 0) << "the hole is open from below";
}

// Seen and lit straight from above (or both from below), every ray that hits the holed
// plate sees albedo / pi. So does every texel: one the hole's edge crosses (the hole spans
// texels 4.25 to 12.75) averages only its rays that hit, and one inside the hole, which
// none of its rays hit, holds its neighbours' value. The VOTF alone says where the hole is.
TEST(MesoSimulation, HoledPlateTexelsHoldTheStructuresRadianceAcrossTheHole) {
  SimulationOptions o;
  o.lights = {direction_from_degrees(0, 0), direction_from_degrees(180, 0)};
  o.views = {direction_from_degrees(0, 0), direction_from_degrees(180, 0)};
  o.resolution = 17;
  o.spp = 16;
  o.bounces = 0;
  const MesoDataset d = simulate(lambert_tile(holed_plate(), 0.5), o);
  for (std::size_t side = 0; side < 2; ++side) {
    for (float value : d.image(side, side).rgb) ASSERT_NEAR(value, 0.5 / kPi, 1e-6) << "side " << side;
    const auto open = std::count_if(d.votf[side].begin(), d.votf[side].end(), [](float sd) { return sd < 0; });
    EXPECT_EQ(open, 9 * 9) << "texel centres inside the hole, side " << side;
  }
}

// Shifting the tile's geometry by half a period rolls the BTF images by half their width.
TEST(MesoSimulation, PeriodicTileShiftRollsTheImages) {
  TriangleMesh a = plate(), b = plate();
  add_box(a, {0.25, 0, 0.25}, {0.75, 0.2, 0.75});
  add_box(b, {0.75, 0, 0.25}, {1, 0.2, 0.75});  // the same bump, split by the tile edge
  add_box(b, {0, 0, 0.25}, {0.25, 0.2, 0.75});
  SimulationOptions o;
  o.lights = {direction_from_degrees(50, 20)};
  o.views = {direction_from_degrees(30, 200)};
  o.resolution = 16;
  o.spp = 64;
  o.bounces = 2;
  const MesoDataset da = simulate(lambert_tile(a, 0.7), o), db = simulate(lambert_tile(b, 0.7), o);
  double diff = 0, sum = 0;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) {
      diff += std::fabs(db.image(0, 0).at((i + 8) % 16, j).g - da.image(0, 0).at(i, j).g);
      sum += da.image(0, 0).at(i, j).g;
    }
  EXPECT_LT(diff / sum, 0.05) << "mean relative difference (Monte Carlo noise only)";
  for (std::size_t k = 0; k < da.votf[0].size(); ++k) {
    const std::size_t i = k % 16, j = k / 16;
    EXPECT_EQ(db.votf[0][j * 16 + (i + 8) % 16], da.votf[0][k]);
  }
}

// An albedo-1 structure reflects at most what it receives: the exitant flux per unit tile
// area, integrated over the hemisphere of views, is at most cos(theta_l) (unit irradiance).
TEST(MesoSimulation, WhiteFurnaceNeverReflectsMoreThanItReceives) {
  TriangleMesh mesh = plate();
  add_box(mesh, {0.3, 0, 0.2}, {0.6, 0.5, 0.5});
  SimulationOptions o;
  o.lights = {direction_from_degrees(30, 45)};
  o.views = direction_set("icosa:3", "--views");
  o.resolution = 8;
  o.spp = 8;
  o.bounces = 12;
  const MesoDataset d = simulate(lambert_tile(mesh, 1.0), o);
  const double weight = 4 * kPi / icosphere_size(3);  // solid angle per direction
  double flux = 0;
  for (std::size_t v = 0; v < o.views.size(); ++v) {
    double mean = 0;
    for (float value : d.image(v, 0).rgb) mean += value;
    mean /= static_cast<double>(d.image(v, 0).rgb.size());
    flux += mean * std::cos(o.views[v].theta_degrees * kPi / 180) * weight;
  }
  const double incident = std::cos(30 * kPi / 180);
  EXPECT_LT(flux, incident * 1.03);
  EXPECT_GT(flux, incident * 0.85);
}

// Every generator is a periodic tile: across the tile's edges (last column to first, last
// row to first) the image changes no more than between neighbouring texels inside it.
TEST(MesoSimulation, ProceduralTilesContinueAcrossOppositeEdges) {
  SimulationOptions o;
  o.lights = {direction_from_degrees(30, 40)};
  o.views = {direction_from_degrees(20, 200)};
  o.resolution = 32;
  o.spp = 4;
  o.bounces = 0;
  for (const char* name : {"sponge", "fiber", "wool", "roughhole"}) {
    MesoTile tile;
    tile.mesh = procedural_tile(name, {}, 1.0 / 64);
    const MesoDataset d = simulate(tile, o);
    const Image& im = d.image(0, 0);
    double inner = 0, edge = 0;
    for (int j = 0; j < 32; ++j) {
      for (int i = 0; i + 1 < 32; ++i)
        inner += std::fabs(im.at(i + 1, j).g - im.at(i, j).g) + std::fabs(im.at(j, i + 1).g - im.at(j, i).g);
      edge += std::fabs(im.at(0, j).g - im.at(31, j).g) + std::fabs(im.at(j, 0).g - im.at(j, 31).g);
    }
    inner /= 2 * 31 * 32;
    edge /= 2 * 32;
    EXPECT_LT(edge, 1.5 * inner + 1e-3) << name;
    double mean = 0;
    for (float v : im.rgb) mean += v;
    EXPECT_GT(mean, 0) << name << " reflects light";
  }
}

TEST(MesoSimulation, IdenticalAtAnyThreadCount) {
  TriangleMesh mesh = plate();
  add_box(mesh, {0.1, 0, 0.2}, {0.5, 0.3, 0.6});
  SimulationOptions o;
  o.lights = direction_set("icosa:0", "--lights");
  o.views = direction_set("icosa:0", "--views");
  o.resolution = 8;
  o.spp = 3;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const MesoDataset one = simulate(lambert_tile(mesh, 0.8), o);
  omp_set_num_threads(2);
  const MesoDataset two = simulate(lambert_tile(mesh, 0.8), o);
  omp_set_num_threads(threads);
  for (std::size_t k = 0; k < one.btf.size(); ++k) ASSERT_EQ(one.btf[k].rgb, two.btf[k].rgb) << k;
  EXPECT_EQ(one.votf, two.votf);
}

TEST(SignedDistance, IsPeriodicAndSignedByCoverage) {
  // A covered column x = 2 on a 6 x 3 grid.
  std::vector<bool> mask(18, false);
  for (int y = 0; y < 3; ++y) mask[y * 6 + 2] = true;
  const std::vector<float> sd = periodic_signed_distance(mask, 6, 3, 100);
  EXPECT_FLOAT_EQ(sd[2], 0.5f);
  EXPECT_FLOAT_EQ(sd[3], -0.5f);
  EXPECT_FLOAT_EQ(sd[4], -1.5f);
  EXPECT_FLOAT_EQ(sd[5], -2.5f);  // periodic: x = 5 is 3 from x = 2 either way
  EXPECT_FLOAT_EQ(sd[0], -1.5f);  // through the edge
  EXPECT_EQ(periodic_signed_distance(std::vector<bool>(4, true), 2, 2, 7)[0], 7.0f);
  EXPECT_EQ(periodic_signed_distance(std::vector<bool>(4, false), 2, 2, 7)[0], -7.0f);
}

}  // namespace
}  // namespace brt

namespace brt {
namespace {

// One tile-coordinate convention (core/meso/tile_coordinates.h): texel (i, j) of a height
// field image, counted from the image's top, is BTF texel (i, j) of the simulated tile.
// Seen and lit from straight above, a Lambert height field sends albedo / pi times the
// shading normal's y, averaged over the texel: integrated here over the height field's own
// triangles, independently of the ray tracer. The field is asymmetric, so a flip or a
// transpose of either side fails.
TEST(MesoSimulation, HeightFieldTexelsAreBtfTexels) {
  test::TempDir dir;
  constexpr int kW = 8;
  Image height(kW, kW);
  for (int j = 0; j < kW; ++j)
    for (int i = 0; i < kW; ++i) {
      const double v = (i == 2 && j == 5 ? 1.0 : 0.0) + 0.3 * std::sin(kTwoPi * i / kW) + 0.1 * j / kW;
      height.set(i, j, {v, v, v});
    }
  write_image(height, dir.path("field.exr"));
  const MesoTile tile = lambert_tile(height_field_tile(dir.path("field.exr"), 0.3), 0.7);
  SimulationOptions o;
  o.lights = o.views = {direction_from_degrees(0, 0)};
  o.resolution = kW;
  o.spp = 1024;
  o.bounces = 0;
  const MesoDataset d = simulate(tile, o);
  // Vertex (i, j) of the grid (i, j from -1) is texel (i, j)'s centre.
  auto normal = [&](int i, int j) { return tile.mesh.normal(static_cast<std::size_t>((j + 1) * (kW + 2) + i + 1)); };
  for (int j = 0; j < kW; ++j)
    for (int i = 0; i < kW; ++i) {
      double sum = 0;
      const int n = 32;
      for (int b = 0; b < n; ++b)
        for (int a = 0; a < n; ++a) {
          const double x = i + (a + 0.5) / n - 0.5, z = j + (b + 0.5) / n - 0.5;  // in texel-centre units
          const int i0 = static_cast<int>(std::floor(x)), j0 = static_cast<int>(std::floor(z));
          const double fx = x - i0, fz = z - j0;
          // The triangles height_field_tile builds: (i,j)-(i,j+1)-(i+1,j+1) and (i,j)-(i+1,j+1)-(i+1,j).
          const Vec3 nv =
              fz >= fx ? (1 - fz) * normal(i0, j0) + (fz - fx) * normal(i0, j0 + 1) + fx * normal(i0 + 1, j0 + 1)
                       : (1 - fx) * normal(i0, j0) + fz * normal(i0 + 1, j0 + 1) + (fx - fz) * normal(i0 + 1, j0);
          sum += normalized(nv).y;
        }
      const double expected = 0.7 / kPi * sum / (n * n);
      EXPECT_NEAR(d.image(0, 0).at(i, j).r, expected, 0.01 * expected) << "texel " << i << ", " << j;
    }
}

// icosa-both:N is icosa:N followed by its mirror image below the surface, in the same
// order (as bonn162 is bonn81's), and refuses a level out of range naming the option.
TEST(DirectionSets, IcosaBothIsIcosaAndItsMirrorImage) {
  const std::vector<Direction> above = direction_set("icosa:2", "--lights"),
                               both = direction_set("icosa-both:2", "--lights");
  ASSERT_EQ(both.size(), 2 * above.size());
  for (std::size_t i = 0; i < above.size(); ++i) {
    EXPECT_NEAR(both[i].vector.y, above[i].vector.y, 1e-12);
    EXPECT_NEAR(both[above.size() + i].vector.y, -above[i].vector.y, 1e-12);
    EXPECT_NEAR(both[above.size() + i].vector.x, above[i].vector.x, 1e-12);
    EXPECT_NEAR(both[above.size() + i].theta_degrees, 180 - above[i].theta_degrees, 1e-9);
  }
  try {
    direction_set("icosa-both:7", "--views");
    ADD_FAILURE() << "icosa-both:7 was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("--views icosa-both:7: expected icosa-both:N"), std::string::npos) << e.what();
  }
}

// "+horizon" appends rings at 80 and 88 degrees (12 azimuths, the second staggered by 15)
// to the set above the surface, before a two-sided set's mirror image; the whole spec is
// named when it is refused.
TEST(DirectionSets, HorizonRingsComeBeforeTheMirrorImage) {
  const std::vector<Direction> bonn = direction_set("bonn81", "--lights"),
                               rings = direction_set("bonn81+horizon", "--lights"),
                               both = direction_set("bonn162+horizon", "--lights");
  ASSERT_EQ(rings.size(), 105u);
  for (std::size_t i = 0; i < bonn.size(); ++i) EXPECT_EQ(rings[i].vector.y, bonn[i].vector.y);
  for (int k = 0; k < 24; ++k) {
    const Direction& d = rings[81 + k];
    EXPECT_EQ(d.theta_degrees, k < 12 ? 80 : 88);
    EXPECT_EQ(d.phi_degrees, 30 * (k % 12) + (k < 12 ? 0 : 15));
    EXPECT_NEAR(d.vector.y, std::cos(d.theta_degrees * kPi / 180), 1e-12);
  }
  ASSERT_EQ(both.size(), 210u);
  for (std::size_t i = 0; i < rings.size(); ++i) EXPECT_NEAR(both[105 + i].vector.y, -rings[i].vector.y, 1e-12);
  EXPECT_EQ(direction_set("icosa-both:1+horizon", "--views").size(), 2 * (direction_set("icosa:1", "--views").size() + 24));
  for (const char* bad : {"+horizon", "icosa:9+horizon", "bonn81+horizon+horizon"}) try {
      direction_set(bad, "--views");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--views ") + bad + ":"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace brt
