// brt-compress mesh as a user runs it: Loop subdivision sizes, the automatic atlas on the
// npm bunny (stretch, flips, world scale, tangent frames), kept uvs, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

#include "compressor/mesh/mesh_topology.h"
#include "core/geometry/mesh_io.h"
#include "core/geometry/obj_writer.h"
#include "core/geometry/procedural_meshes.h"
#include "core/math/constants.h"
#include "core/util/atomic_file.h"
#include "tests/support/gltf_files.h"
#include "tests/support/mesh_files.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

test::CommandRun compress(const std::string& arguments) {
  return test::run_command(std::string(BRT_COMPRESS) + " " + arguments);
}

const std::string kBunny = std::string(BRT_SOURCE_DIR) + "/scenes/meshes/bunny.obj";

double number_after(const std::string& text, const std::string& label) {
  std::smatch m;
  const std::regex re(label + " ([0-9.e+-]+)");
  if (!std::regex_search(text, m, re)) return std::nan("");
  return std::stod(m[1]);
}

double signed_uv_area(const TriangleMesh& m, std::size_t t) {
  const std::uint32_t* i = &m.indices[3 * t];
  const float* a = &m.uvs[2 * i[0]];
  const float* b = &m.uvs[2 * i[1]];
  const float* c = &m.uvs[2 * i[2]];
  return 0.5 * ((double(b[0]) - a[0]) * (double(c[1]) - a[1]) - (double(b[1]) - a[1]) * (double(c[0]) - a[0]));
}

class MeshCli : public testing::Test {
 protected:
  test::TempDir dir;
};

TEST_F(MeshCli, BunnyAtlasHasLowStretchNoFlipsAndWorldScale) {
  const test::CommandRun r = compress("mesh " + kBunny + " --subdivide 2 -o " + dir.path("bunny.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_LE(number_after(r.output, "95th percentile"), 1.25) << r.output;
  EXPECT_EQ(number_after(r.output, "flipped triangles"), 0) << r.output;
  const TriangleMesh out = load_mesh(dir.path("bunny.obj")).mesh;
  // Loop subdivision of a closed mesh adds one vertex per edge: V' = V + E, E' = 2E + 3F.
  const TriangleMesh in = load_mesh(kBunny).mesh;
  std::vector<std::uint32_t> welded_in, welded_out;
  const TriangleMesh base = weld_positions(in, welded_in);
  const double v0 = base.vertex_count(), f0 = base.triangle_count(), e0 = edge_triangles(base).size();
  const double e1 = 2 * e0 + 3 * f0, v2 = v0 + e0 + e1;
  EXPECT_EQ(weld_positions(out, welded_out).vertex_count(), static_cast<std::size_t>(v2));
  EXPECT_EQ(out.triangle_count(), static_cast<std::size_t>(16 * f0));
  // Independent checks of the written file: every triangle counter-clockwise in uv, uv
  // area equal to surface area (world-length uvs).
  double area3d = 0, area_uv = 0;
  std::size_t clockwise = 0;
  for (std::size_t t = 0; t < out.triangle_count(); ++t) {
    const std::uint32_t* i = &out.indices[3 * t];
    area3d += 0.5 * length(cross(out.position(i[1]) - out.position(i[0]), out.position(i[2]) - out.position(i[0])));
    const double a = signed_uv_area(out, t);
    area_uv += a;
    clockwise += !(a > 0);
  }
  EXPECT_EQ(clockwise, 0u);
  EXPECT_NEAR(area_uv / area3d, 1.0, 1e-3);
  // Tangent frames (recomputed from the uvs as every reader does): orthonormal, and
  // continuous inside charts (neighbouring vertices of one chart turn little).
  const std::vector<float> frames = compute_tangents(out);
  for (std::size_t v = 0; v < out.vertex_count(); ++v) {
    const Vec3 t{frames[4 * v], frames[4 * v + 1], frames[4 * v + 2]};
    ASSERT_NEAR(length(t), 1.0, 1e-5);
    ASSERT_NEAR(dot(t, normalized(out.normal(v))), 0.0, 1e-4);
    ASSERT_EQ(std::fabs(frames[4 * v + 3]), 1.0f);
  }
  std::vector<double> turns;
  for (const auto& [edge, triangles] : edge_triangles(out)) {
    const Vec3 ta{frames[4 * edge.first], frames[4 * edge.first + 1], frames[4 * edge.first + 2]};
    const Vec3 tb{frames[4 * edge.second], frames[4 * edge.second + 1], frames[4 * edge.second + 2]};
    turns.push_back(angle_between(ta, tb) * kDegrees);
    ASSERT_EQ(frames[4 * edge.first + 3], frames[4 * edge.second + 3]) << "handedness changes inside a chart";
  }
  std::sort(turns.begin(), turns.end());
  EXPECT_LT(turns[turns.size() * 99 / 100], 15.0);
  EXPECT_LT(turns.back(), 45.0) << "median " << turns[turns.size() / 2];
}

TEST_F(MeshCli, UvSphereKeepsItsUvsExactly) {
  write_obj(uv_sphere(1, 32, 16), dir.path("sphere.obj"), {});
  const test::CommandRun r = compress("mesh " + dir.path("sphere.obj") + " -o " + dir.path("out.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("uvs: kept"), std::string::npos) << r.output;
  const TriangleMesh in = load_mesh(dir.path("sphere.obj")).mesh, out = load_mesh(dir.path("out.obj")).mesh;
  EXPECT_EQ(in.uvs, out.uvs);
  EXPECT_EQ(in.positions, out.positions);
  EXPECT_EQ(in.indices, out.indices);
}

// A glTF through Open Asset Import: its second uv set kept (--uv-set 1, glTF's t as v = 1 - t),
// its nodes' transforms applied, its materials the output's usemtl groups with their base
// colours in the MTL.
TEST_F(MeshCli, AGltfBecomesAnObjWithItsChosenUvSetAndMaterials) {
  test::write_text(dir.path("two.gltf"), test::two_quads_gltf());
  const test::CommandRun r = compress("mesh " + dir.path("two.gltf") + " --uv-set 1 -o " + dir.path("two.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const LoadedMesh m = load_mesh(dir.path("two.obj"));
  ASSERT_EQ(m.mesh.material_names, (std::vector<std::string>{"cloth", "tile"}));
  EXPECT_NEAR(m.mtl[0].diffuse.g, 0.25, 1e-6);
  ASSERT_EQ(m.mesh.triangle_count(), 4u);
  for (std::size_t t = 0; t < 4; ++t)
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = m.mesh.indices[3 * t + c];
      const bool tile = m.mesh.triangle_materials[t] == 1;
      EXPECT_EQ(m.mesh.position(v).y, tile ? 1.0 : 0.0);
      EXPECT_LE(m.mesh.position(v).x, tile ? 2.0 : 1.0);  // the tile's node scales it by 2
      const float u = m.mesh.uvs[2 * v], w = m.mesh.uvs[2 * v + 1];
      EXPECT_TRUE(u == 0.25f || u == 0.75f) << u;
      EXPECT_TRUE(w == 0.5f || w == 0.0f) << w;
    }
  const test::CommandRun third = compress("mesh " + dir.path("two.gltf") + " --uv-set 2 -o " + dir.path("x.obj"));
  EXPECT_EQ(third.exit_code, 1);
  EXPECT_NE(third.output.find("two.gltf: no uv set 2 (its meshes share 2 uv sets: 0..1)"), std::string::npos)
      << third.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path("x.obj")));
}

// Material regions (usemtl groups) survive the mesh command, subdivided and charted: a
// sphere whose upper half is one MTL material and lower half another comes out with the
// same two names (and the MTL's colours), four times the triangles per level in each, and
// every triangle on its own side of the equator.
TEST_F(MeshCli, MaterialRegionsSurviveSubdivisionAndTheAtlas) {
  TriangleMesh sphere = uv_sphere(1, 16, 8);
  sphere.material_names = {"top", "bottom"};
  std::size_t top = 0;
  for (std::size_t t = 0; t < sphere.triangle_count(); ++t) {
    const std::uint32_t* i = &sphere.indices[3 * t];
    const bool upper = sphere.position(i[0]).y + sphere.position(i[1]).y + sphere.position(i[2]).y > 0;
    sphere.triangle_materials.push_back(upper ? 0 : 1);
    top += upper;
  }
  write_mtl({{"top", {0.9, 0.1, 0.1}, {}}, {"bottom", {0.1, 0.2, 0.9}, {}}}, dir.path("halves.mtl"));
  write_obj(sphere, dir.path("halves.obj"), {}, "halves.mtl");
  for (const std::string charts : {"keep", "auto"}) {
    const std::string out = dir.path(charts + ".obj");
    const test::CommandRun r =
        compress("mesh " + dir.path("halves.obj") + " --subdivide 1 --charts " + charts + " -o " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const LoadedMesh m = load_mesh(out);
    ASSERT_EQ(m.mesh.material_names, (std::vector<std::string>{"top", "bottom"})) << charts;
    EXPECT_NEAR(m.mtl[1].diffuse.b, 0.9, 1e-6);
    ASSERT_EQ(m.mesh.triangle_materials.size(), m.mesh.triangle_count());
    std::size_t top_out = 0;
    for (std::size_t t = 0; t < m.mesh.triangle_count(); ++t) {
      const std::uint32_t* i = &m.mesh.indices[3 * t];
      const double y = m.mesh.position(i[0]).y + m.mesh.position(i[1]).y + m.mesh.position(i[2]).y;
      const bool upper = m.mesh.triangle_materials[t] == 0;
      EXPECT_TRUE(upper ? y > 0 : y < 0) << charts << ", triangle " << t;
      top_out += upper;
    }
    EXPECT_EQ(top_out, 4 * top) << charts;
    EXPECT_EQ(m.mesh.triangle_count() - top_out, 4 * (sphere.triangle_count() - top)) << charts;
  }
  // The output's MTL library never replaces the input's own: an input naming lib.mtl,
  // written to lib.obj, is refused and lib.mtl is left as it was.
  write_mtl({{"top", {0.9, 0.1, 0.1}, {}}, {"bottom", {0.1, 0.2, 0.9}, {}}}, dir.path("lib.mtl"));
  write_obj(sphere, dir.path("uses_lib.obj"), {}, "lib.mtl");
  const std::vector<std::uint8_t> library = read_whole_file(dir.path("lib.mtl"));
  const test::CommandRun clash = compress("mesh " + dir.path("uses_lib.obj") + " -o " + dir.path("lib.obj"));
  EXPECT_NE(clash.exit_code, 0);
  EXPECT_NE(clash.output.find("lib.mtl: is also an input"), std::string::npos) << clash.output;
  EXPECT_EQ(read_whole_file(dir.path("lib.mtl")), library);
  EXPECT_FALSE(std::filesystem::exists(dir.path("lib.obj")));
  // --regions makes the same two regions of a mesh without MTL materials (by the centroids
  // against y = 0); a plane every triangle lies on one side of is refused.
  write_obj(uv_sphere(1, 16, 8), dir.path("plain.obj"), {});
  const test::CommandRun r =
      compress("mesh " + dir.path("plain.obj") + " --regions y 0 bottom top -o " + dir.path("split.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const LoadedMesh split = load_mesh(dir.path("split.obj"));
  ASSERT_EQ(split.mesh.material_names, (std::vector<std::string>{"bottom", "top"}));
  std::size_t split_top = 0;
  for (std::size_t t = 0; t < split.mesh.triangle_count(); ++t) {
    const std::uint32_t* i = &split.mesh.indices[3 * t];
    const double y = split.mesh.position(i[0]).y + split.mesh.position(i[1]).y + split.mesh.position(i[2]).y;
    EXPECT_EQ(split.mesh.triangle_materials[t], y > 0 ? 1u : 0u) << "triangle " << t;
    split_top += split.mesh.triangle_materials[t];
  }
  EXPECT_EQ(split_top, top);
  const test::CommandRun outside =
      compress("mesh " + dir.path("plain.obj") + " --regions y 2 bottom top -o " + dir.path("none.obj"));
  EXPECT_NE(outside.exit_code, 0);
  EXPECT_NE(outside.output.find("--regions y 2: every triangle lies on one side (0 of 224 at or above)"),
            std::string::npos)
      << outside.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path("none.obj")));
}

// The graded ground: its grid lines (read back from the written OBJ) are symmetric, evenly
// spaced across the fine square, grow by 1.3 at most ring to ring beyond it, and end
// exactly at the edge; uvs stay world lengths.
TEST_F(MeshCli, GradedPlaneIsFineInTheMiddleAndCoversTheSquare) {
  const test::CommandRun r =
      compress("mesh --procedural plane --size 100 --fine 2.4 --quads 48 -o " + dir.path("ground.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const TriangleMesh m = load_mesh(dir.path("ground.obj")).mesh;
  std::vector<double> lines;
  for (std::size_t v = 0; v < m.vertex_count(); ++v)
    if (m.positions[3 * v + 2] == m.positions[2]) lines.push_back(m.positions[3 * v]);
  ASSERT_EQ(lines.size() * lines.size(), m.vertex_count());
  ASSERT_LT(m.vertex_count(), 10000u);
  EXPECT_DOUBLE_EQ(lines.front(), -50);
  EXPECT_DOUBLE_EQ(lines.back(), 50);
  std::size_t fine = 0;
  for (std::size_t i = 0; i + 1 < lines.size(); ++i) {
    EXPECT_NEAR(lines[i], -lines[lines.size() - 1 - i], 1e-5);
    const double width = lines[i + 1] - lines[i];
    if (lines[i] > -1.2 - 1e-4 && lines[i + 1] < 1.2 + 1e-4) {
      EXPECT_NEAR(width, 0.05, 1e-5) << "at " << lines[i];
      ++fine;
    } else if (i > 0 && lines[i] > 0) {
      EXPECT_LE(width, 1.3 * (lines[i] - lines[i - 1]) + 1e-4) << "at " << lines[i];
    }
  }
  EXPECT_EQ(fine, 48u);
  for (std::size_t v = 0; v < m.vertex_count(); ++v) EXPECT_NEAR(m.uvs[2 * v], m.positions[3 * v] + 50, 1e-4);
  EXPECT_NE(compress("mesh --procedural plane --size 2 --fine 3 -o " + dir.path("bad.obj"))
                .output.find("--fine 3: expected less than --size 2"),
            std::string::npos);
}

TEST_F(MeshCli, NonManifoldMeshesAndMissingUvsAreRefused) {
  std::ofstream(dir.path("fin.obj")) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
                                        "f 1 2 3\nf 2 1 4\nf 1 2 5\n";
  const test::CommandRun r = compress("mesh " + dir.path("fin.obj") + " -o " + dir.path("fin_out.obj"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("fin.obj: 1 non-manifold edges"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path("fin_out.obj")));
  const test::CommandRun keep = compress("mesh " + kBunny + " --charts keep -o " + dir.path("keep.obj"));
  EXPECT_NE(keep.exit_code, 0);
  EXPECT_NE(keep.output.find("--charts keep needs a mesh with uvs"), std::string::npos) << keep.output;
  const test::CommandRun png = compress("mesh --procedural plane -o " + dir.path("plane.png"));
  EXPECT_NE(png.exit_code, 0);
  EXPECT_NE(png.output.find("--output must be an .obj file"), std::string::npos) << png.output;
  const test::CommandRun nowhere = compress("mesh --procedural plane -o " + dir.path("missing/plane.obj"));
  EXPECT_NE(nowhere.exit_code, 0);
  EXPECT_NE(nowhere.output.find("missing"), std::string::npos) << nowhere.output;
  const test::CommandRun both = compress("mesh " + kBunny + " --procedural cloth -o " + dir.path("both.obj"));
  EXPECT_NE(both.exit_code, 0);
  EXPECT_NE(both.output.find("exactly one of IN"), std::string::npos) << both.output;
}

// Meshes without a surface, numbers that are not finite, sizes beyond what float rays
// resolve and requests beyond the memory limit are refused with a message and exit 1:
// no crash (an all-degenerate or collinear mesh segfaulted), no -inf vertices written, no
// std::bad_alloc after a minute of work.
TEST_F(MeshCli, DegenerateHugeAndNonFiniteRequestsAreRefusedUpFront) {
  std::ofstream(dir.path("line.obj")) << "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n";
  std::ofstream(dir.path("point.obj")) << "v 1 1 1\nv 1 1 1\nv 1 1 1\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";
  std::ofstream(dir.path("nan.obj")) << "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n";
  std::ofstream(dir.path("far.obj")) << "v 0 0 0\nv 1e30 0 0\nv 0 1 0\nf 1 2 3\n";
  struct Case {
    std::string arguments, expected;
  };
  const std::vector<Case> cases = {
      {dir.path("line.obj"), "line.obj: all 2 triangles are degenerate"},
      {dir.path("point.obj") + " --subdivide 1", "point.obj: all 1 triangles are degenerate"},
      {dir.path("nan.obj"), "nan.obj:3: 'nan' in a 'v' line is not a finite number"},
      {dir.path("far.obj"), "far.obj: vertex 1: a coordinate of"},
      {"--procedural plane --size 1e308", "--size: expected a side length in (0, 1e15], got 1e308"},
      {kBunny + " --subdivide 6 --memory-limit 4",
       "(1.5e+07 triangles after 6 levels of subdivision) needs about 9.81 GB of memory, above the limit of 4.00 GB"},
      {"--procedural plane --quads 4096 --memory-limit 2", "3.36e+07 triangles after 0 levels of subdivision"},
  };
  for (const Case& c : cases) {
    const test::CommandRun r = compress("mesh " + c.arguments + " -o " + dir.path("out.obj"));
    EXPECT_TRUE(r.exit_code == 1 || r.exit_code >= 100) << c.arguments << ": " << r.exit_code;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.arguments << ": " << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir.path("out.obj"))) << c.arguments;
  }
}

}  // namespace
}  // namespace brt
